#!/usr/bin/python3
"""Pictures of docs/results.md, from the JSON that bench/paper_bench.py writes.

Per scenario (as the paper's Figures 6-14): the terrain in 3D with the best paths (perspective),
a top view over depth contours, and the fitness curve (best length so far per iteration, mean
and min-max band over the seeded colonies). Then the parameter sweep, the ablation and the fine
lattices.

usage: plot_results.py RESULTS_JSON OUT_DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (key in the scenario's runs, legend, colour, line style)
SERIES = [
    ("paper_aco", "ACO (paper, Table 1)", "tab:orange", "-"),
    ("paper_iaco", "IACO (paper, Table 1)", "tab:red", "-"),
    ("default_iaco", "IACO (library default)", "tab:blue", "-"),
]
OPT_STYLE = ("exact optimum", "black", "--")
DPI = 110


def read_asc(path):
    """ESRI ASCII grid -> (x centres [m], y centres [m], z[j, i] [m])."""
    hdr = {}
    with open(path) as f:
        for _ in range(6):
            k, v = f.readline().split()
            hdr[k.lower()] = float(v)
    z = np.loadtxt(path, skiprows=6)[::-1]  # rows south -> north
    c = hdr["cellsize"]
    x = hdr["xllcorner"] + c * (np.arange(int(hdr["ncols"])) + 0.5)
    y = hdr["yllcorner"] + c * (np.arange(int(hdr["nrows"])) + 0.5)
    return x, y, z


def path_xyz(path, x0, y0):
    p = np.array([q["position"] for q in path])
    return (p[:, 0] - x0) / 1000, (p[:, 1] - y0) / 1000, p[:, 2]


def paths_of(scn):
    out = []
    for key, label, colour, ls in SERIES:
        s = scn["runs"].get(key)
        if s:
            out.append((s["best_path"], "%s best %.3f km" % (label, s["best_km"]), colour, ls, 2.0))
    o = scn["optimum"]
    out.append((o["path"], "%s %.3f km" % (OPT_STYLE[0], o["length_km"]), OPT_STYLE[1], OPT_STYLE[2], 2.4))
    return out


def plot_3d(scn, out):
    x, y, z = read_asc(os.path.join(ROOT, "data", scn["map"]))
    x0, y0 = x[0] - 500, y[0] - 500
    X, Y = np.meshgrid((x - x0) / 1000, (y - y0) / 1000)
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(projection="3d")
    ax.set_proj_type("persp", focal_length=0.35)
    ax.plot_surface(X, Y, z, cmap="gist_earth", vmin=z.min() - 0.1 * (z.max() - z.min()),
                    vmax=z.max() + 0.9 * (z.max() - z.min()), alpha=0.45, linewidth=0.2,
                    edgecolor=(0.3, 0.3, 0.3, 0.25), antialiased=True, rstride=1, cstride=1)
    for path, label, colour, ls, lw in paths_of(scn):
        px, py, pz = path_xyz(path, x0, y0)
        ax.plot(px, py, pz, color=colour, ls=ls, lw=lw, label=label, marker="o", ms=2.5)
    sx, sy, sz = path_xyz(scn["optimum"]["path"], x0, y0)
    ax.scatter([sx[0]], [sy[0]], [sz[0]], color="green", s=60, marker="^", depthshade=False, label="start")
    ax.scatter([sx[-1]], [sy[-1]], [sz[-1]], color="purple", s=60, marker="*", depthshade=False, label="goal")
    ax.set_xlabel("x (east) [km]")
    ax.set_ylabel("y (north) [km]")
    ax.set_zlabel("elevation [m]")
    ax.set_zlim(min(z.min(), 1.05 * z.min()), 0)
    ax.set_box_aspect((1, 1, 0.45))
    # Look from the side of the map the paths run on, so that the terrain does not hide them.
    north = np.mean(sy) > 0.6 * (Y.max() + Y.min())
    ax.view_init(elev=30, azim=110 if north else -70)
    ax.set_title("Scenario %d: %s\nterrain and best paths (perspective; vertical exaggerated)" % (scn["id"], scn["map"]), fontsize=11)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_top(scn, out):
    x, y, z = read_asc(os.path.join(ROOT, "data", scn["map"]))
    x0, y0 = x[0] - 500, y[0] - 500
    fig, ax = plt.subplots(figsize=(8, 7))
    cf = ax.contourf((x - x0) / 1000, (y - y0) / 1000, z, levels=20, cmap="Blues_r")
    cs = ax.contour((x - x0) / 1000, (y - y0) / 1000, z, levels=10, colors="k", linewidths=0.4, alpha=0.6)
    ax.clabel(cs, fontsize=7, fmt="%.0f")
    fig.colorbar(cf, ax=ax, label="seabed elevation [m]")
    for path, label, colour, ls, lw in paths_of(scn):
        px, py, _ = path_xyz(path, x0, y0)
        ax.plot(px, py, color=colour, ls=ls, lw=lw, label=label, marker="o", ms=3)
    sx, sy, _ = path_xyz(scn["optimum"]["path"], x0, y0)
    ax.plot(sx[0], sy[0], "^", color="green", ms=10, label="start")
    ax.plot(sx[-1], sy[-1], "*", color="purple", ms=13, label="goal")
    ax.set_aspect("equal")
    ax.set_xlim(0, 21)
    ax.set_ylim(0, 21)
    ax.set_xlabel("x (east) [km]")
    ax.set_ylabel("y (north) [km]")
    ax.set_title("Scenario %d: top view over depth contours" % scn["id"])
    ax.legend(loc="best", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_fitness(scn, out):
    fig, ax = plt.subplots(figsize=(8, 5))
    for key, label, colour, _ in SERIES + [("default_aco", "ACO (library default)", "goldenrod", "-")]:
        s = scn["runs"].get(key)
        if not s:
            continue
        H = s["histories_km"]
        # a colony stopped at the exact optimum (issue 23 item 5) keeps its best: its history
        # continues at that length to the longest run's last iteration
        n = max(len(h) for h in H)
        A = np.array([h + [h[-1]] * (n - len(h)) for h in H])
        it = np.arange(1, n + 1)
        ax.fill_between(it, A.min(axis=0), A.max(axis=0), color=colour, alpha=0.18, lw=0)
        ax.plot(it, A.mean(axis=0), color=colour, lw=2, label="%s: mean of %d, band min-max" % (label, len(H)))
    ax.axhline(scn["optimum"]["length_km"], color="black", ls="--", lw=1.5,
               label="exact optimum %.3f km" % scn["optimum"]["length_km"])
    ax.set_xlabel("iteration")
    ax.set_ylabel("best path length so far [km]")
    ax.set_title("Scenario %d: fitness (best length per iteration)" % scn["id"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_sweep(res, out):
    sw = res["sweep"]["params"]
    names = list(sw)
    fig, axes = plt.subplots(2, len(names), figsize=(4.2 * len(names), 7), sharey="row")
    colours = ["tab:green", "tab:purple", "tab:brown"]
    for c, param in enumerate(names):
        pts = sw[param]
        v = [p["value"] for p in pts]
        for s in range(len(pts[0]["scenarios"])):
            g = [p["scenarios"][s]["gap_mean_pct"] for p in pts]
            w = [p["scenarios"][s]["gap_worst_pct"] for p in pts]
            t = [1000 * p["scenarios"][s]["mean_time_s"] for p in pts]
            axes[0, c].plot(v, g, "o-", color=colours[s], label="scenario %d mean" % (s + 1))
            axes[0, c].plot(v, w, "x:", color=colours[s], alpha=0.7, label="scenario %d worst" % (s + 1))
            axes[1, c].plot(v, t, "o-", color=colours[s], label="scenario %d" % (s + 1))
        axes[0, c].axhline(2, color="red", lw=1, ls="--", label="2 % target")
        for r in (0, 1):
            axes[r, c].grid(alpha=0.3)
            if param in ("ants", "iterations"):
                axes[r, c].set_xscale("log")
                axes[r, c].set_xticks(v)
                axes[r, c].set_xticklabels([str(x) for x in v])
        axes[1, c].set_xlabel(param)
        axes[0, c].set_title("IACO (default) vs %s" % param)
    axes[0, 0].set_ylabel("gap to optimum [%]")
    axes[1, 0].set_ylabel("mean time per colony [ms]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Sweep around the default configuration, %d seeds per point, all other options at their defaults" % res["sweep"]["runs"])
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_ablation(res, out):
    rows = res["ablation"]["rows"]
    fig, ax = plt.subplots(figsize=(10, 0.36 * len(rows) + 1.5))
    y = np.arange(len(rows))
    h = 0.26
    colours = ["tab:green", "tab:purple", "tab:brown"]
    for s in range(3):
        g = [max(r["scenarios"][s]["gap_mean_pct"], 1e-3) for r in rows]
        ax.barh(y + (s - 1) * h, g, height=h, color=colours[s], label="scenario %d" % (s + 1))
    ax.axvline(2, color="red", ls="--", lw=1, label="2 % target")
    ax.set_yticks(y)
    ax.set_yticklabels(["%s [%s]" % (r["label"], r["algorithm"].upper()) for r in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("mean gap to the exact optimum over %d seeds [%%] (log scale)" % res["ablation"]["runs"])
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.06), ncol=4)
    ax.set_title("Ablation over the paper's ambiguous choices")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_fine(res, out):
    rows = res["fine"]["rows"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.8))
    styles = [("paper_aco", "ACO (paper)", "tab:orange"), ("paper_iaco", "IACO (paper)", "tab:red"),
              ("default_aco", "ACO (default)", "gold"), ("default_iaco", "IACO (default)", "tab:blue")]
    markers = ["o", "s", "^"]
    for s in sorted({r["scenario"] for r in rows}):
        rr = [r for r in rows if r["scenario"] == s]
        n = [r["live_nodes"] for r in rr]
        for key, label, colour in styles:
            a1.plot(n, [max(r[key]["gap_mean_pct"], 1e-3) for r in rr], marker=markers[s - 1], color=colour,
                    label="%s, scenario %d" % (label, s))
            a2.plot(n, [r[key]["mean_time_s"] for r in rr], marker=markers[s - 1], color=colour,
                    label="%s, scenario %d" % (label, s))
        a2.plot(n, [r["graph_time_s"] for r in rr], marker=markers[s - 1], color="gray", ls=":",
                label="graph build, scenario %d" % s)
        if all("optimum_time_s" in r for r in rr):
            a2.plot(n, [max(r["optimum_time_s"], 1e-5) for r in rr], marker=markers[s - 1], color="black",
                    ls="--", label="exact optimum (DP), scenario %d" % s)
    for a in (a1, a2):
        a.set_xscale("log")
        a.set_yscale("log")
        a.grid(alpha=0.3, which="both")
        a.set_xlabel("live lattice nodes (on some start-goal path)")
    a1.axhline(2, color="red", ls="--", lw=1)
    a1.set_ylabel("mean gap to the optimum [%] (log)")
    a2.set_ylabel("time per colony / graph build [s] (log)")
    a1.set_title("quality vs lattice size")
    a2.set_title("time vs lattice size")
    a1.legend(fontsize=6, ncol=2)
    a2.legend(fontsize=6, ncol=2, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        res = json.load(f)
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    for scn in res.get("scenarios", []):
        plot_3d(scn, os.path.join(out, "results_s%d_3d.png" % scn["id"]))
        plot_top(scn, os.path.join(out, "results_s%d_top.png" % scn["id"]))
        plot_fitness(scn, os.path.join(out, "results_s%d_fitness.png" % scn["id"]))
    if "sweep" in res:
        plot_sweep(res, os.path.join(out, "sweep_gap_time.png"))
    if "ablation" in res:
        plot_ablation(res, os.path.join(out, "results_ablation.png"))
    if "fine" in res:
        plot_fine(res, os.path.join(out, "results_fine.png"))


if __name__ == "__main__":
    main()
