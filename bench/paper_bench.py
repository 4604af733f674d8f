#!/usr/bin/python3
"""Reproduces the simulations of Yang et al. 2015 (§4, Tables 1-7) with the iaco3d_plan CLI.

For each scenario it runs 8 classic-ACO and 8 IACO colonies (seeds 1..8) and the exact lattice
optimum, in the paper-faithful configuration (`--preset paper`, Table 1) and with the library
defaults; then an ablation over the ambiguous choices of the paper, a parameter sweep, and the
same comparison on a finer lattice. Every run writes the CLI's JSON; the summary of all of them
goes to OUT/paper_results.json, which scripts/plot_results.py and bench/paper_report.py read.

Benchmarks report, they never assert: see test/test_quality.cpp for the regression bound.

usage: paper_bench.py --plan BUILD/iaco3d_plan --out DIR [--stages scenarios,ablation,sweep,fine]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "data")

# The paper's points are (plane, node, height above the deepest point of a 2 km column), 1-based.
# Ours are 0-based lattice indices (i along x = the paper's planes, j along y = its nodes, k the
# depth level on 11 levels from the deepest seabed point, k = 10 at the surface), with k at the
# same fraction of the water column as the paper's height where that node is water, else the
# first free level above the seabed (noted per scenario).
SCENARIOS = [
    {
        "id": 1,
        "title": "Simulation 1: relatively flat seabed (continental shelf)",
        "map": "a_flat_shelf_21x21.asc",
        "start": [0, 9, 4], "goal": [20, 3, 5],
        "paper_start": [1, 10, 800], "paper_goal": [21, 4, 1000],
        "placement": "paper heights 800/2000 and 1000/2000 of the column -> k = 4 and 5 of 0..10",
        "paper": {
            "aco": [31.1514, 32.2239, 30.9962, 34.4189, 31.8780, 31.7936, 28.3183, 31.9156],
            "iaco": [27.5471, 28.7836, 25.1251, 27.9500, 25.8855, 27.1325, 25.1399, 25.8855],
            "aco_time_s": 1.805105, "iaco_time_s": 2.825599,
            "tables": "Tables 2 and 3",
        },
    },
    {
        "id": 2,
        "title": "Simulation 2: steep seabed (continental slope)",
        "map": "b_steep_slope_21x21.asc",
        "start": [0, 17, 4], "goal": [20, 15, 8],
        "paper_start": [1, 18, 800], "paper_goal": [21, 16, 1200],
        "placement": "start 800/2000 -> k = 4; the paper's goal height 1200/2000 (k = 6) lies "
                     "inside this slope's seabed (-319 m there), so the goal is the first free "
                     "level, k = 8 (76 m above the seabed)",
        "paper": {
            "aco": [27.5298, 28.2408, 41.5395, 29.4466, 43.0707, 30.2734, 27.8154, 27.7280],
            "iaco": [23.5443, 24.3555, 25.1605, 23.9353, 23.5047, 24.7242, 24.7299, 23.9015],
            "aco_time_s": 2.699045, "iaco_time_s": 4.097759,
            "tables": "Tables 4 and 5",
        },
    },
    {
        "id": 3,
        "title": "Simulation 3: diagonal crossing of a complex area (continental slope)",
        "map": "b_steep_slope_21x21.asc",
        "start": [0, 17, 4], "goal": [20, 4, 8],
        "paper_start": [1, 18, 800], "paper_goal": [21, 5, 1500],
        "placement": "start 800/2000 -> k = 4; goal 1500/2000 -> k = 7.5, rounded up to k = 8, "
                     "the first free level there",
        "paper": {
            "aco": [33.3286, 35.6225, 36.0060, 33.0330, 33.1249, 37.3286, 35.2400, 32.2071],
            "iaco": [29.7300, 29.7248, 29.7407, 29.7300, 29.7401, 29.7191, 29.7032, 29.7243],
            "aco_time_s": 4.945559, "iaco_time_s": 1.953487,
            "tables": "Tables 6 and 7",
        },
    },
]

RUNS = 8  # the paper's eight experiments per algorithm
ABLATION_RUNS = 16  # more seeds than the tables, so that small differences are not noise

# Configurations of the comparison. "paper" is Table 1 and the faithful reading of eq. 1-15;
# "default" is whatever the library's defaults are (no flags).
CONFIGS = {
    "paper": ["--preset", "paper"],
    "default": [],
}

# Ablation: one change at a time from the paper's configuration, then from the default. Each entry
# is (label, algorithm, flags); flags come after the preset, so they override it.
ABLATION = [
    ("paper IACO (faithful, Table 1)", "iaco", ["--preset", "paper"]),
    ("global deposit to every ant's field", "iaco", ["--preset", "paper", "--global-deposit", "all_ants"]),
    ("global-best instead of iteration-best", "iaco", ["--preset", "paper", "--best-path", "global_best"]),
    ("Q^k = 1 instead of 100", "iaco", ["--preset", "paper", "--deposit", "1"]),
    ("lengths in metres (Q/f 1000x smaller)", "iaco", ["--preset", "paper", "--cost-unit-m", "1"]),
    ("alpha = 1", "iaco", ["--preset", "paper", "--alpha", "1"]),
    ("local update eq. 11 scaled by 0.01", "iaco", ["--preset", "paper", "--local-factor", "0.01"]),
    ("local update eq. 11 off", "iaco", ["--preset", "paper", "--local-factor", "0"]),
    ("q0 = 0.7 (ACS exploitation)", "iaco", ["--preset", "paper", "--q0", "0.7"]),
    ("w_goal = 10", "iaco", ["--preset", "paper", "--w-goal", "10"]),
    ("w_safety = 0", "iaco", ["--preset", "paper", "--w-safety", "0"]),
    ("nodes only, no edge check (the paper's graph)", "iaco", ["--preset", "paper", "--no-edge-check"]),
    ("local off + q0 = 0.7", "iaco", ["--preset", "paper", "--local-factor", "0", "--q0", "0.7"]),
    ("local off + q0 = 0.7 + w_goal = 10", "iaco",
     ["--preset", "paper", "--local-factor", "0", "--q0", "0.7", "--w-goal", "10"]),
    ("local off + w_goal = 10", "iaco", ["--preset", "paper", "--local-factor", "0", "--w-goal", "10"]),
    ("default IACO", "iaco", []),
    ("default, local update on (eq. 11)", "iaco", ["--local-factor", "1"]),
    ("default, q0 = 0", "iaco", ["--q0", "0"]),
    ("default, q0 = 0.5", "iaco", ["--q0", "0.5"]),
    ("default, q0 = 0.9", "iaco", ["--q0", "0.9"]),
    ("default, w_goal = 1", "iaco", ["--w-goal", "1"]),
    ("default, w_goal = 3", "iaco", ["--w-goal", "3"]),
    ("default, w_goal = 30", "iaco", ["--w-goal", "30"]),
    ("default, global deposit to every ant", "iaco", ["--global-deposit", "all_ants"]),
    ("default, alpha = 1", "iaco", ["--alpha", "1"]),
    ("default, alpha = 0 (pheromone off: heuristic only)", "iaco", ["--alpha", "0"]),
    ("paper ACO (Table 1)", "aco", ["--preset", "paper"]),
    ("paper ACO + q0 = 0.7 + w_goal = 10", "aco", ["--preset", "paper", "--q0", "0.7", "--w-goal", "10"]),
    ("default ACO", "aco", []),
]

# One-at-a-time sweep around the default configuration (IACO).
SWEEP = {
    "ants": [5, 10, 20, 50],
    "iterations": [25, 50, 100, 200, 400],
    "alpha": [1, 2, 3, 5, 8],
    "rho": [0.1, 0.3, 0.5, 0.7, 0.9],
}
SWEEP_RUNS = 8

# Past the paper's scale: the same area on finer lattices (world coordinates of the endpoints are
# those of the scenarios; the CLI snaps them to the nearest node).
# Horizontal spacing [m] and, per map, vertical spacing [m] (the flat shelf is only 95 m deep).
FINE = [
    {"label": "paper lattice (1000 m)", "h": None},
    {"label": "500 m", "h": 500, "v": {"a_flat_shelf_21x21.asc": 20, "b_steep_slope_21x21.asc": 50}},
    {"label": "250 m", "h": 250, "v": {"a_flat_shelf_21x21.asc": 10, "b_steep_slope_21x21.asc": 25}},
    {"label": "100 m", "h": 100, "v": {"a_flat_shelf_21x21.asc": 10, "b_steep_slope_21x21.asc": 25}},
]
FINE_RUNS = 4

# Held-out crossings for choosing the defaults (q0, w_goal), so that the defaults are not tuned
# on the three scenarios they are reported on: random start/goal pairs on opposite edges of
# both maps, along +-x and +-y, at random free depth levels (fixed seed; pairs whose endpoint
# falls into the seabed are drawn again).
VALIDATION_PAIRS = 12
VALIDATION_SEED = 2015
VALIDATION_RUNS = 8
VALIDATION_GRID = {"q0": [0.0, 0.5, 0.7, 0.8, 0.9], "w_goal": [1, 3, 5, 10, 15, 20]}


class Bench:
    def __init__(self, plan, out, quiet=False):
        self.plan = plan
        self.out = out
        self.quiet = quiet
        self.step = 0
        self.total = 0
        self.t0 = time.time()
        os.makedirs(out, exist_ok=True)

    def progress(self, what):
        self.step += 1
        sys.stderr.write("[%3d/%3d %6.1f s] %s\n" % (self.step, self.total, time.time() - self.t0, what))
        sys.stderr.flush()

    def run(self, tag, scn, algorithm, flags, runs, seed=1, spacing=None, world=None):
        """Runs the CLI once (all runs of one colony configuration) and returns its JSON."""
        path = os.path.join(self.out, tag + ".json")
        cmd = [self.plan, "--map", os.path.join(DATA, scn["map"]), "--algorithm", algorithm,
               "--runs", str(runs), "--seed", str(seed), "--json", path]
        if world is None:
            cmd += ["--start-index", ",".join(map(str, scn["start"])),
                    "--goal-index", ",".join(map(str, scn["goal"]))]
        else:
            cmd += ["--start", ",".join("%.3f" % v for v in world[0]),
                    "--goal", ",".join("%.3f" % v for v in world[1])]
        if spacing:
            cmd += ["--spacing", ",".join(str(v) for v in spacing)]
        cmd += flags
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RuntimeError("command failed (%d): %s\n%s%s" % (r.returncode, " ".join(cmd), r.stdout, r.stderr))
        with open(path) as f:
            doc = json.load(f)
        doc["command"] = " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd)
        return doc


def summary(doc):
    """Mean, best, worst, spread of lengths [km] and gaps [%] of one colony configuration."""
    L = [r["length_m"] / 1000 for r in doc["runs"]]
    opt = doc["optimum_length_m"] / 1000
    gaps = [100 * (x / opt - 1) for x in L]
    return {
        "lengths_km": L,
        "times_s": [r["time_s"] for r in doc["runs"]],
        "iterations": [r["iterations"] for r in doc["runs"]],
        "mean_km": statistics.mean(L),
        "best_km": min(L),
        "worst_km": max(L),
        "std_km": statistics.pstdev(L),
        "optimum_km": opt,
        "gap_mean_pct": statistics.mean(gaps),
        "gap_best_pct": min(gaps),
        "gap_worst_pct": max(gaps),
        "mean_time_s": statistics.mean(r["time_s"] for r in doc["runs"]),
        "histories_km": [[h / 1000 for h in r["history"]] for r in doc["runs"]],
        "best_path": min(doc["runs"], key=lambda r: r["length_m"])["path"],
        "command": doc.get("command", ""),
        "options": doc.get("options", {}),
        "lattice": doc.get("lattice", {}),
        "graph": doc.get("graph", {}),
    }


def stage_scenarios(b, res):
    res["scenarios"] = []
    for scn in SCENARIOS:
        entry = {k: v for k, v in scn.items()}
        b.progress("scenario %d: exact optimum" % scn["id"])
        opt = b.run("s%d_optimal" % scn["id"], scn, "optimal", [], 1)
        entry["optimum"] = {"length_km": opt["optimum_length_m"] / 1000,
                            "path": opt["runs"][0]["path"], "time_s": opt["runs"][0]["time_s"],
                            "command": opt["command"], "graph": opt["graph"],
                            "lattice": opt["lattice"], "main_axis": opt["main_axis"]}
        entry["runs"] = {}
        for cfg, flags in CONFIGS.items():
            for alg in ("aco", "iaco"):
                b.progress("scenario %d: %s %s, %d colonies" % (scn["id"], cfg, alg, RUNS))
                doc = b.run("s%d_%s_%s" % (scn["id"], cfg, alg), scn, alg, flags, RUNS)
                entry["runs"]["%s_%s" % (cfg, alg)] = summary(doc)
        res["scenarios"].append(entry)


def stage_ablation(b, res):
    rows = []
    for n, (label, alg, flags) in enumerate(ABLATION):
        row = {"label": label, "algorithm": alg, "flags": " ".join(flags), "scenarios": []}
        for scn in SCENARIOS:
            b.progress("ablation %d/%d, scenario %d: %s" % (n + 1, len(ABLATION), scn["id"], label))
            s = summary(b.run("abl%02d_s%d" % (n, scn["id"]), scn, alg, flags, ABLATION_RUNS))
            row["scenarios"].append({k: s[k] for k in ("gap_mean_pct", "gap_best_pct", "gap_worst_pct",
                                                        "std_km", "mean_time_s")})
        rows.append(row)
    res["ablation"] = {"runs": ABLATION_RUNS, "rows": rows}


def stage_sweep(b, res):
    out = {}
    for param, values in SWEEP.items():
        out[param] = []
        for v in values:
            pt = {"value": v, "scenarios": []}
            for scn in SCENARIOS:
                b.progress("sweep %s = %s, scenario %d" % (param, v, scn["id"]))
                s = summary(b.run("sw_%s_%s_s%d" % (param, v, scn["id"]), scn, "iaco",
                                  ["--" + param, str(v)], SWEEP_RUNS))
                pt["scenarios"].append({k: s[k] for k in ("gap_mean_pct", "gap_worst_pct", "mean_time_s")})
            out[param].append(pt)
    res["sweep"] = {"runs": SWEEP_RUNS, "params": out}


def stage_fine(b, res):
    rows = []
    for scn in SCENARIOS:
        # World coordinates of the scenario's endpoints on the paper lattice.
        opt = b.run("fine_s%d_probe" % scn["id"], scn, "optimal", [], 1)
        world = (opt["runs"][0]["path"][0]["position"], opt["runs"][0]["path"][-1]["position"])
        for fine in FINE:
            spacing = [fine["h"], fine["h"], fine["v"][scn["map"]]] if fine["h"] else None
            label = "%s x %s x %s m" % tuple(spacing) if spacing else fine["label"]
            tag = "fine_s%d_%s" % (scn["id"], "x".join(map(str, spacing)) if spacing else "paper")
            row = {"scenario": scn["id"], "label": label, "spacing": spacing}
            for cfg, alg, flags in (("paper", "aco", CONFIGS["paper"]), ("paper", "iaco", CONFIGS["paper"]),
                                    ("default", "aco", CONFIGS["default"]), ("default", "iaco", CONFIGS["default"])):
                b.progress("fine lattice %s, scenario %d: %s %s, %d colonies" % (fine["label"], scn["id"], cfg, alg, FINE_RUNS))
                doc = b.run(tag + "_%s_%s" % (cfg, alg), scn, alg, flags, FINE_RUNS,
                            spacing=spacing, world=world)
                s = summary(doc)
                row["%s_%s" % (cfg, alg)] = {k: s[k] for k in ("gap_mean_pct", "gap_worst_pct", "std_km",
                                                               "mean_time_s", "optimum_km", "mean_km", "command")}
                shape = doc["lattice"]["shape"]
                row["nodes"] = shape[0] * shape[1] * shape[2]
                row["shape"] = shape
                row["live_nodes"] = doc["graph"]["live_nodes"]
                row["edges"] = doc["graph"]["edges"]
                row["graph_time_s"] = doc["graph"]["build_time_s"]
                row["optimum_time_s"] = doc.get("optimum_time_s", float("nan"))
            rows.append(row)
    res["fine"] = {"runs": FINE_RUNS, "rows": rows}


def validation_pairs():
    import random
    rng = random.Random(VALIDATION_SEED)
    maps = ["a_flat_shelf_21x21.asc", "b_steep_slope_21x21.asc"]
    grids = {}
    for m in maps:
        rows = [l.split() for l in open(os.path.join(DATA, m)).read().splitlines()[6:]]
        z = [[float(v) for v in r] for r in rows][::-1]  # z[j][i], j south -> north
        zmin = min(min(r) for r in z)
        grids[m] = (z, zmin)
    pairs = []
    while len(pairs) < VALIDATION_PAIRS:
        m = maps[len(pairs) % 2]
        z, zmin = grids[m]
        axis, sign = rng.choice([0, 1]), rng.choice([-1, 1])
        a = [0, 0, 0]
        b = [0, 0, 0]
        a[axis], b[axis] = (0, 20) if sign > 0 else (20, 0)
        a[1 - axis], b[1 - axis] = rng.randrange(21), rng.randrange(21)
        ok = True
        for p in (a, b):
            sea = z[p[1]][p[0]]
            lo = int((sea - zmin) / (-zmin / 10)) + 1  # first level above the seabed
            if lo > 10:
                ok = False
                break
            p[2] = rng.randrange(lo, 11)
        if ok:
            pairs.append({"id": len(pairs) + 1, "map": m, "start": a, "goal": b})
    return pairs


def stage_validation(b, res):
    pairs = validation_pairs()
    grid = []
    for q0 in VALIDATION_GRID["q0"]:
        for wg in VALIDATION_GRID["w_goal"]:
            gaps, worst, times = [], [], []
            for pr in pairs:
                b.progress("validation q0 = %s, w_goal = %s, crossing %d" % (q0, wg, pr["id"]))
                s = summary(b.run("val_q%s_w%s_p%d" % (q0, wg, pr["id"]), pr, "iaco",
                                  ["--local-factor", "0", "--q0", str(q0), "--w-goal", str(wg)], VALIDATION_RUNS))
                gaps.append(s["gap_mean_pct"])
                worst.append(s["gap_worst_pct"])
                times.append(s["mean_time_s"])
            grid.append({"q0": q0, "w_goal": wg, "gap_mean_pct": statistics.mean(gaps),
                         "gap_max_of_means_pct": max(gaps), "gap_worst_pct": max(worst),
                         "pairs_within_2pct": sum(g <= 2 for g in gaps), "mean_time_s": statistics.mean(times),
                         "per_pair": gaps})
    alpha0 = []
    for pr in pairs:  # IACO with its pheromone off: what the heuristic and q0 do alone
        b.progress("validation: IACO with alpha = 0 (no pheromone), crossing %d" % pr["id"])
        alpha0.append(summary(b.run("val_a0_p%d" % pr["id"], pr, "iaco",
                                    ["--local-factor", "0", "--q0", "0.7", "--w-goal", "10", "--alpha", "0"],
                                    VALIDATION_RUNS))["gap_mean_pct"])
    aco = []
    for pr in pairs:  # the classic ACO at the chosen defaults, for comparison
        b.progress("validation: ACO with q0 = 0.7, w_goal = 10, crossing %d" % pr["id"])
        aco.append(summary(b.run("val_aco_p%d" % pr["id"], pr, "aco", ["--q0", "0.7", "--w-goal", "10"],
                                 VALIDATION_RUNS))["gap_mean_pct"])
    res["validation"] = {"pairs": pairs, "runs": VALIDATION_RUNS, "grid": grid, "aco_per_pair": aco, "alpha0_per_pair": alpha0,
                         "note": "IACO, local update off, the other options at their defaults"}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plan", required=True, help="path of the iaco3d_plan executable")
    ap.add_argument("--out", required=True, help="directory for the JSON files")
    ap.add_argument("--stages", default="scenarios,ablation,sweep,fine")
    a = ap.parse_args()
    stages = a.stages.split(",")
    b = Bench(os.path.abspath(a.plan), os.path.abspath(a.out))
    n = len(SCENARIOS)
    b.total = (("scenarios" in stages) * n * (1 + 2 * len(CONFIGS)) +
               ("ablation" in stages) * n * len(ABLATION) +
               ("sweep" in stages) * n * sum(len(v) for v in SWEEP.values()) +
               ("fine" in stages) * n * 4 * len(FINE) +
               ("validation" in stages) * VALIDATION_PAIRS * (2 + len(VALIDATION_GRID["q0"]) * len(VALIDATION_GRID["w_goal"])))
    res_path = os.path.join(a.out, "paper_results.json")
    res = {}
    if os.path.exists(res_path):
        with open(res_path) as f:
            res = json.load(f)
    res["machine"] = machine()
    for st in stages:
        {"scenarios": stage_scenarios, "ablation": stage_ablation, "sweep": stage_sweep,
         "fine": stage_fine, "validation": stage_validation}[st](b, res)
    res["bench_time_s"] = time.time() - b.t0
    res["machine"]["load_end"] = list(os.getloadavg())  # 1, 5, 15 min load averages (uptime)
    with open(res_path + ".tmp", "w") as f:
        json.dump(res, f, indent=1)
    os.replace(res_path + ".tmp", res_path)
    sys.stderr.write("wrote %s (%.0f s)\n" % (res_path, time.time() - b.t0))


def machine():
    def sh(c):
        try:
            return subprocess.run(c, shell=True, stdout=subprocess.PIPE, text=True).stdout.strip()
        except OSError:
            return ""
    return {"nproc": sh("nproc"), "cpu": sh("lscpu | grep 'Model name' | sed 's/.*: *//'"),
            "date": time.strftime("%Y-%m-%d %H:%M %Z"), "commit": sh("git -C '%s' rev-parse --short HEAD" % ROOT),
            "load_start": list(os.getloadavg())}


if __name__ == "__main__":
    main()
