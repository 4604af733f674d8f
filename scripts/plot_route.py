"""Draws docs/img/route_planes_fjord.png: the planes of each leg lattice along a bent route.

Usage: /usr/bin/python3 scripts/plot_route.py ROUTE.json OUT.png
ROUTE.json comes from `build/bench/iaco3d_peers_topology --picture ROUTE.json` (the fjord
fixture of test/route_fixtures.hpp); scripts/peers.sh runs both.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

data = json.load(open(sys.argv[1]))
elev = np.array(data["elevation"])  # rows = y (south -> north), columns = x
cell, x0, y0 = data["cell"], data["xll"], data["yll"]
ny, nx = elev.shape
fig, ax = plt.subplots(figsize=(6.4, 6.4))
ax.imshow(np.where(elev >= 0, 1.0, 0.0), origin="lower", cmap="Greys", vmin=0, vmax=2.5,
          extent=[x0, x0 + nx * cell, y0, y0 + ny * cell])
colours = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown"]
step = data["spacing"]
for n, leg in enumerate(data["legs"]):
    a, b = np.array(leg["from"]), np.array(leg["to"])
    chord = b - a
    length = np.linalg.norm(chord)
    if leg["planes"] < 2 or length == 0:
        continue
    along = chord / length
    across = np.array([-along[1], along[0]])
    half = (leg["across"] - 1) / 2 * step
    c = colours[n % len(colours)]
    for p in range(leg["planes"]):
        centre = a + along * length * p / (leg["planes"] - 1)
        e0, e1 = centre - across * half, centre + across * half
        ax.plot([e0[0], e1[0]], [e0[1], e1[1]], color=c, lw=0.6, alpha=0.6)
    ax.plot([a[0], b[0]], [a[1], b[1]], color=c, lw=1.0, ls=":",
            label=f"leg {n + 1}: {leg['planes']} planes x {leg['across']} nodes across")
route = np.array(data["route"])
raw = np.array(data["raw"])
ref = np.array(data["refined"])
L = data["lengths"]
ax.plot(route[:, 0], route[:, 1], color="0.3", lw=1.0, label=f"26-connected A* route {L['route']:.0f} m")
ax.plot(raw[:, 0], raw[:, 1], color="tab:red", lw=1.8, label=f"IACO on the legs {L['raw']:.0f} m")
ax.plot(ref[:, 0], ref[:, 1], color="black", lw=1.2, ls="--", label=f"refined {L['refined']:.0f} m")
for leg in data["legs"]:
    ax.plot(*leg["from"], "ko", ms=4)
ax.plot(*data["legs"][-1]["to"], "ko", ms=4)
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title("Fjord, two arms: a plane lattice per leg (land grey)", fontsize=10)
ax.legend(loc="upper center", fontsize=7, framealpha=0.9)
ax.set_aspect("equal")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
