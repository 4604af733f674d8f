#!/usr/bin/env python3
"""docs/img/terrain_following.png: a terrain-following path (issue 23 item 2's picture).

Plans one crossing of the steep-slope grid twice with the CLI (build/iaco3d_plan): once with the
vehicle's envelope max_altitude_m (never higher above the seabed than that, the clearance the
band's floor) and once without it, and draws both delivered (refined) paths as a profile over the
seabed under them, with the band shaded.

usage: /usr/bin/python3 scripts/plot_terrain_following.py [IACO3D_PLAN] [OUT.png]
"""
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "iaco3d_plan")
OUT = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "docs", "img", "terrain_following.png")
GRID = os.path.join(ROOT, "data", "b_steep_slope_21x21.asc")
CLEARANCE, MAX_ALTITUDE = 20.0, 120.0


def read_asc(path):
    head, rows = {}, []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) == 2 and not parts[0].lstrip("-").replace(".", "").isdigit():
                head[parts[0].lower()] = float(parts[1])
            elif parts:
                rows.append([float(v) for v in parts])
    z = np.array(rows)[::-1].T  # (ncols, nrows): x, then y from the south
    return head["xllcorner"], head["yllcorner"], head["cellsize"], z


XLL, YLL, CELL, Z = read_asc(GRID)


def seabed(x, y):
    """The map's bilinear seabed between cell centres (BathymetryGrid::seabed)."""
    nx, ny = Z.shape
    fx = np.clip((x - XLL) / CELL - 0.5, 0, nx - 1)
    fy = np.clip((y - YLL) / CELL - 0.5, 0, ny - 1)
    i0 = np.minimum(fx.astype(int), nx - 2)
    j0 = np.minimum(fy.astype(int), ny - 2)
    tx, ty = fx - i0, fy - j0
    a, b, c, d = Z[i0, j0], Z[i0 + 1, j0], Z[i0, j0 + 1], Z[i0 + 1, j0 + 1]
    return (1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * c + tx * d)


def cell_centre(i, j, above):
    x, y = XLL + (i + 0.5) * CELL, YLL + (j + 0.5) * CELL
    return x, y, float(seabed(np.array(x), np.array(y))) + above


def plan(extra, tmp):
    s, g = cell_centre(0, 14, 60), cell_centre(20, 6, 60)
    out = os.path.join(tmp, "p.json")
    cmd = [EXE, "--map", GRID, "--clearance", str(CLEARANCE), "--levels", "41",
           "--start", "%.3f,%.3f,%.3f" % s, "--goal", "%.3f,%.3f,%.3f" % g,
           "--densify-spacing-m", "100", "--json", out] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        doc = json.load(f)
    run = doc["runs"][0]
    return np.array([p["position"] for p in run["refined_path"]]), " ".join(cmd[1:])


def profile(p):
    """Distance along the path [km], the path's z and the seabed under it, sampled every 20 m."""
    pts, dist = [p[0]], [0.0]
    for a, b in zip(p[:-1], p[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b[:2] - a[:2]) / 20)))
        for t in np.arange(1, n + 1) / n:
            q = a + t * (b - a)
            dist.append(dist[-1] + np.linalg.norm(q[:2] - pts[-1][:2]))
            pts.append(q)
    pts = np.array(pts)
    return np.array(dist) / 1000, pts[:, 2], seabed(pts[:, 0], pts[:, 1])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        band, cmd_band = plan(["--max-altitude-m", str(MAX_ALTITUDE)], tmp)
        free, _ = plan([], tmp)
    fig, ax = plt.subplots(figsize=(9, 4.2), dpi=120)
    d, z, h = profile(band)
    ax.fill_between(d, h + CLEARANCE, h + MAX_ALTITUDE, color="tab:green", alpha=0.18,
                    label="band: %g m to %g m above the seabed" % (CLEARANCE, MAX_ALTITUDE))
    ax.fill_between(d, h.min() - 100, h, color="0.55", label="seabed under the banded path")
    ax.plot(d, z, color="tab:green", lw=2,
            label="max_altitude_m %g: %.2f km" % (MAX_ALTITUDE, np.sum(np.linalg.norm(np.diff(band, axis=0), axis=1)) / 1000))
    df, zf, _ = profile(free)
    ax.plot(df, zf, color="tab:blue", lw=1.5, ls="--",
            label="no altitude bound: %.2f km" % (np.sum(np.linalg.norm(np.diff(free, axis=0), axis=1)) / 1000))
    alt = z - h
    ax.set_xlabel("distance along the path [km]")
    ax.set_ylabel("elevation [m]")
    ax.set_title("Terrain following on the steep-slope grid: height above the seabed %.0f – %.0f m"
                 % (alt.min(), alt.max()), fontsize=10)
    ax.set_ylim(h.min() - 100, 0)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT)
    print("wrote %s (%s)" % (OUT, cmd_band))
    print("height above the seabed along the banded path: %.1f .. %.1f m" % (alt.min(), alt.max()))


if __name__ == "__main__":
    main()
