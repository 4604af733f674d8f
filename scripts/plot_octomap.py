#!/usr/bin/python3
"""Picture of a plan on an OctoMap tree: through the wall's gap and under the overhang.

Reads the tree's leaves (JSON written by iaco3d_make_octomap_examples) and one or more result
files of iaco3d_plan --json; draws a 3D view, a side view (x-z) of the gap's row and a top view
(x-y) of the gap's level. For colony results the shortest run is drawn.

usage: plot_octomap.py LEAVES_JSON OUT_PNG PLAN_JSON [PLAN_JSON ...]
(scripts/make_octomap_examples.sh runs it with the bundled example.)
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = ["black", "tab:red", "tab:blue", "tab:green", "tab:purple"]
STYLES = ["--", "-", "-", "-", "-"]


def load_plan(path):
    with open(path) as f:
        doc = json.load(f)
    runs = doc["runs"]
    best = min(runs, key=lambda r: r["length_m"])
    pts = np.array([p["position"] for p in best["path"]])
    if doc["algorithm"] == "optimal":
        label = "exact lattice optimum, %.2f m" % best["length_m"]
    else:
        label = "%s, best of %d seeds, %d iterations: %.2f m (%+.1f %%)" % (
            doc["algorithm"].upper(), len(runs), doc["options"]["iterations"],
            best["length_m"], 100 * best["gap"])
    return pts, label, doc


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    with open(argv[1]) as f:
        tree = json.load(f)
    leaves = np.array(tree["leaves"], dtype=float)  # x, y, z, size, occupied
    occ = leaves[leaves[:, 4] == 1]
    plans = [load_plan(p) for p in argv[3:]]
    lo = (occ[:, :3] - occ[:, 3:4] / 2).min(axis=0)
    hi = (occ[:, :3] + occ[:, 3:4] / 2).max(axis=0)
    start = plans[0][0][0]
    goal = plans[0][0][-1]

    fig = plt.figure(figsize=(13, 8.2))
    gs = fig.add_gridspec(2, 2, height_ratios=[1.6, 1])
    ax3 = fig.add_subplot(gs[0, :], projection="3d")
    # Obstacles above the seabed as voxels (the seabed layer as a flat floor).
    res = tree["resolution"]
    shape = np.round((hi - lo) / res).astype(int)
    grid = np.zeros(shape, dtype=bool)
    for x, y, z, s, _ in occ:
        i0 = np.round((np.array([x, y, z]) - s / 2 - lo) / res).astype(int)
        n = int(round(s / res))
        grid[i0[0]:i0[0] + n, i0[1]:i0[1] + n, i0[2]:i0[2] + n] = True
    floor = grid[:, :, 0].copy()
    grid[:, :, 0] = False
    xs, ys, zs = np.indices(np.array(shape) + 1).astype(float)
    ax3.voxels(lo[0] + xs * res, lo[1] + ys * res, lo[2] + zs * res, grid,
               facecolors=(0.55, 0.55, 0.6, 0.35), edgecolor=(0.3, 0.3, 0.35, 0.15))
    if floor.all():
        fx, fy = np.meshgrid([lo[0], hi[0]], [lo[1], hi[1]])
        ax3.plot_surface(fx, fy, np.full_like(fx, lo[2] + res), color="sandybrown", alpha=0.5)
    for (pts, label, _), c, ls in zip(plans, COLOURS, STYLES):
        ax3.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=c, ls=ls, lw=2.2, label=label)
    ax3.scatter(*start, color="green", s=40, depthshade=False)
    ax3.scatter(*goal, color="red", s=40, depthshade=False)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_box_aspect((hi - lo) * np.array([1, 1.6, 1.6]), zoom=1.45)
    ax3.view_init(elev=24, azim=-62)
    ax3.legend(loc="upper left", fontsize=8, bbox_to_anchor=(0.0, 1.0))
    ax3.set_title("OctoMap tree (%d leaves, %d occupied, %.3g m voxels): wall with one gap, "
                  "then an overhang" % (len(leaves), len(occ), res))

    # Side view: the slice of the gap's row, y of the gap (where the wall is open).
    wall_x = np.median(occ[(occ[:, 2] > lo[2] + res) & (occ[:, 0] < (lo[0] + hi[0]) / 2), 0])
    wall = occ[np.abs(occ[:, 0] - wall_x) < 1e-9]
    counts = {}
    for x, y, z, s, _ in wall:
        counts.setdefault(round(y, 6), []).append(z)
    gap_y = min(counts, key=lambda y: len(counts[y]))  # the row with the fewest wall voxels
    ax = fig.add_subplot(gs[1, 0])
    for x, y, z, s, _ in occ:
        if abs(y - gap_y) <= s / 2:
            ax.add_patch(Rectangle((x - s / 2, z - s / 2), s, s, color="0.55", lw=0))
    for (pts, label, _), c, ls in zip(plans, COLOURS, STYLES):
        ax.plot(pts[:, 0], pts[:, 2], color=c, ls=ls, lw=2, marker=".", ms=4)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[2], hi[2])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title("side view: obstacles in the gap's row y = %.1f m; paths projected" % gap_y,
                 fontsize=9)

    # Top view: the slice at the gap's level (the wall's level missing in the gap's row).
    levels = set(np.round(wall[:, 2], 6))
    missing = sorted(levels - set(np.round(counts[gap_y], 6)))
    gap_z = missing[0] if missing else float(np.median(wall[:, 2]))
    ax = fig.add_subplot(gs[1, 1])
    for x, y, z, s, _ in occ:
        if abs(z - gap_z) <= s / 2:
            shade = "0.55" if abs(x - wall_x) < 1e-9 else "0.8"
            ax.add_patch(Rectangle((x - s / 2, y - s / 2), s, s, color=shade, lw=0))
    for (pts, label, _), c, ls in zip(plans, COLOURS, STYLES):
        ax.plot(pts[:, 0], pts[:, 1], color=c, ls=ls, lw=2, marker=".", ms=4)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("top view: obstacles at the gap's level z = %.1f m (dark: wall, light: "
                 "overhang); paths projected" % gap_z, fontsize=9)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    print("wrote", argv[2])


if __name__ == "__main__":
    main(sys.argv)
