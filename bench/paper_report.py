#!/usr/bin/python3
"""Writes docs/results.md from OUT/paper_results.json (bench/paper_bench.py) and the PNGs of
scripts/plot_results.py. Every number on the page comes from the JSON; nothing is typed in
except the paper's own figures (Tables 2-7 of Yang et al. 2015, held in bench/paper_bench.py).

usage: paper_report.py RESULTS_JSON DOCS_MD IMG_REL_DIR
"""
import json
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_bench  # noqa: E402

LABEL = {"paper_aco": "ACO, paper (Table 1)", "paper_iaco": "IACO, paper (Table 1)",
         "default_aco": "ACO, library default", "default_iaco": "IACO, library default"}
ORDER = ["paper_aco", "paper_iaco", "default_aco", "default_iaco"]


def f3(x):
    return "%.3f" % x


def pct(x):
    return "%+.2f %%" % x if abs(x) >= 0.005 else "%+.3f %%" % x


def report_commit():
    """The commit this page is generated at (`git rev-parse --short HEAD`)."""
    try:
        return subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "rev-parse",
                               "--short", "HEAD"], stdout=subprocess.PIPE, text=True).stdout.strip()
    except OSError:
        return "unknown"


COMMIT = report_commit()


def commentary(text):
    """Prose that interprets the numbers rather than being computed from them: marked as such,
    with the commit it was written for, so that a reader can tell when it may have gone stale."""
    return "*Commentary (written for commit %s; not computed from the numbers):* %s" % (COMMIT, text)


def count_text(k, n):
    return "none of %d" % n if k == 0 else "all %d" % n if k == n else "%d of %d" % (k, n)


def improved_after_first(s):
    return sum(1 for h in s["histories_km"] if h[-1] < h[0] - 1e-9)


def scenario_section(scn, img):
    r = scn["runs"]
    p = scn["paper"]
    n = len(r["paper_aco"]["lengths_km"])
    L = []
    L.append("### Scenario %d — %s\n" % (scn["id"], scn["title"]))
    L.append("Map `data/%s`; start index %s, goal index %s (paper: %s -> %s). %s. Main axis %s; "
             "graph: %d live nodes, %d edges. Exact optimum on this lattice: **%.4f km**.\n" % (
                 scn["map"], tuple(scn["start"]), tuple(scn["goal"]), tuple(scn["paper_start"]),
                 tuple(scn["paper_goal"]), scn["placement"][0].upper() + scn["placement"][1:],
                 scn["optimum"]["main_axis"], scn["optimum"]["graph"]["live_nodes"],
                 scn["optimum"]["graph"]["edges"], scn["optimum"]["length_km"]))
    L.append("Path length per colony (km), as the paper's %s (seeds 1..%d):\n" % (p["tables"], n))
    head = "| | " + " | ".join("%d" % (i + 1) for i in range(n)) + " | average | best |"
    L.append(head)
    L.append("|---" * (n + 3) + "|")
    L.append("| **paper's ACO** | " + " | ".join(f3(x) for x in p["aco"]) + " | %.4f | %.4f |" % (
        statistics.mean(p["aco"]), min(p["aco"])))
    L.append("| **paper's IACO** | " + " | ".join(f3(x) for x in p["iaco"]) + " | %.4f | %.4f |" % (
        statistics.mean(p["iaco"]), min(p["iaco"])))
    for k in ORDER:
        s = r[k]
        L.append("| %s | " % LABEL[k] + " | ".join(f3(x) for x in s["lengths_km"]) +
                 " | %.4f | %.4f |" % (s["mean_km"], s["best_km"]))
    L.append("| exact optimum | " + " | ".join("" for _ in range(n)) + " | %.4f | %.4f |\n" % (
        scn["optimum"]["length_km"], scn["optimum"]["length_km"]))
    L.append("Gap to the exact optimum, spread and time per colony (the paper's time is MATLAB's "
             "E_time of the best run, s):\n")
    L.append("| colony | mean gap | best gap | worst gap | std dev [km] | improved after iteration 1 | mean time [ms] | paper's time [s] |")
    L.append("|---|---|---|---|---|---|---|---|")
    for k in ORDER:
        s = r[k]
        pt = ""
        if k == "paper_aco":
            pt = "%.3f" % p["aco_time_s"]
        elif k == "paper_iaco":
            pt = "%.3f" % p["iaco_time_s"]
        L.append("| %s | %s | %s | %s | %.3f | %d / %d runs | %.2f | %s |" % (
            LABEL[k], pct(s["gap_mean_pct"]), pct(s["gap_best_pct"]), pct(s["gap_worst_pct"]),
            s["std_km"], improved_after_first(s), len(s["histories_km"]), 1000 * s["mean_time_s"], pt))
    L.append("")
    L.append("Commands: `%s` (IACO, paper), `%s` (IACO, default), `%s` (optimum).\n" % (
        r["paper_iaco"]["command"], r["default_iaco"]["command"], scn["optimum"]["command"]))
    for kind, cap in (("3d", "terrain in 3D with the best ACO, the best IACO and the optimum (perspective)"),
                      ("top", "top view over depth contours"),
                      ("fitness", "fitness: best length so far per iteration, mean and min-max band over the 8 colonies (a colony stopped at the optimum keeps its length)")):
        L.append("![Scenario %d: %s](%s/results_s%d_%s.png)\n" % (scn["id"], cap, img, scn["id"], kind))
    return "\n".join(L)


def verdict_rows(res):
    rows = []
    for scn in res["scenarios"]:
        r = scn["runs"]
        a, i, d = r["paper_aco"], r["paper_iaco"], r["default_iaco"]
        pa, pi = statistics.mean(scn["paper"]["aco"]), statistics.mean(scn["paper"]["iaco"])
        rows.append({
            "id": scn["id"], "aco": a, "iaco": i, "def": d, "def_aco": r["default_aco"],
            "paper_ratio": pi / pa, "ratio": i["mean_km"] / a["mean_km"],
            "shorter": i["mean_km"] < a["mean_km"], "tighter": i["std_km"] < a["std_km"],
            "def_shorter": d["mean_km"] < a["mean_km"], "def_tighter": d["std_km"] < a["std_km"],
            "def_ratio": d["mean_km"] / r["default_aco"]["mean_km"],
        })
    return rows


def cmp(a, b, tol=0.0005):
    """'yes' when a < b by more than tol [km] (half a metre), 'tie' within it, else 'no'."""
    return "tie" if abs(a - b) <= tol else yes(a < b)


def ablation_verdict(abl, runs, gaps, tol=0.05):
    """The ablation's verdict paragraph, every comparison computed (tol: percentage points that
    count as equal)."""
    base = abl.get("paper IACO (faithful, Table 1)")
    single = [(k, g) for k, g in abl.items() if base and k != "paper IACO (faithful, Table 1)"
              and "+" not in k and not k.startswith(("default", "paper ACO"))]
    moved = sorted(((statistics.mean(base) - statistics.mean(g), k) for k, g in single), reverse=True)
    big = [k for d, k in moved if d > 1.0]
    t = ("The ablation below changes one ambiguous choice at a time (%d seeds). Of the %d single changes "
         "to the faithful IACO (%s), %s lower its mean gap (over the three scenarios) by more than one "
         "percentage point: %s. " % (
             runs, len(single), gaps("paper IACO (faithful, Table 1)"), count_text(len(big), len(single)),
             "; ".join("%s (%s)" % (k, gaps(k)) for k in big) or "none"))
    dflt, a0 = abl.get("default IACO"), abl.get("default, alpha = 0 (pheromone off: heuristic only)")
    if dflt:
        t += "The library default (local update off, q0 = 0.7, w_goal = 10 together) reaches %s. " % gaps("default IACO")
    if "paper ACO (Table 1)" in abl and "default ACO" in abl:
        t += "The same q0 and w_goal take the classic ACO from %s to %s. " % (gaps("paper ACO (Table 1)"), gaps("default ACO"))
    if dflt and a0:
        better = sum(x < y - tol for x, y in zip(a0, dflt))
        worse = sum(x > y + tol for x, y in zip(a0, dflt))
        t += ("The default IACO with its pheromone switched off (α = 0, heuristic and exploitation only) "
              "reaches %s: better than with the pheromone in %s scenarios, worse in %s (equal within "
              "%.2f percentage points otherwise). " % (gaps("default, alpha = 0 (pheromone off: heuristic only)"),
                                                      count_text(better, len(dflt)), count_text(worse, len(dflt)), tol))
        t = ("**%s** " % ("The pheromone exclusion is not what makes the default IACO good." if worse == 0 else
                          "The pheromone exclusion helps the default IACO in %s scenarios." % count_text(worse, len(dflt)))) + t
    return t + "\n"


def yes(b):
    return "yes" if b else "**no**"


def stop_text(V):
    """Issue 23 item 5: how many iterations the default colonies ran before they stopped at the
    exact optimum (the paper preset runs every iteration)."""
    def mean_it(s):
        it = s.get("iterations") or []
        return statistics.mean(it) if it else float("nan")
    return ("The default colonies stop once their best equals the exact optimum, which the request "
            "computes before them (`stop_at_optimum`, issue 23 item 5: within 1e-9 relative; no later "
            "iteration can shorten it, docs/algorithm.md): they ran %s (IACO) and %s "
            "(ACO) iterations of 100 on average in Simulations %s, and their times are those of the "
            "iterations run. The paper preset runs all 100.\n" % (
                " / ".join("%.1f" % mean_it(v["def"]) for v in V),
                " / ".join("%.1f" % mean_it(v["def_aco"]) for v in V),
                "–".join(str(v["id"]) for v in (V[0], V[-1]))))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        res = json.load(f)
    md, img = sys.argv[2], sys.argv[3]
    m = res["machine"]
    V = verdict_rows(res)
    L = []
    L.append("# Results: the paper's simulations on real bathymetry, against the exact optimum\n")
    L.append("<!-- generated by scripts/results.sh (bench/paper_bench.py, scripts/plot_results.py, "
             "bench/paper_report.py); do not edit by hand -->\n")
    L.append("Regenerate everything on this page (tables and pictures) from a clean build with one "
             "command:\n\n```sh\nscripts/results.sh\n```\n")
    load = ""
    if "load_start" in m:
        load = " Load average (1 / 5 / 15 min, `uptime`) at the start %s, at the end %s: %s." % (
            " / ".join("%.1f" % x for x in m["load_start"]),
            " / ".join("%.1f" % x for x in m.get("load_end", [float("nan")] * 3)),
            "the 2 cores were shared with other jobs, so times are inflated and noisy"
            if max(m["load_start"][0], m.get("load_end", [0])[0]) > float(m["nproc"] or 1) else
            "the machine was not oversubscribed")
    L.append("Machine: `nproc` = %s, `lscpu | grep 'Model name'` = %s; benchmark run %s at commit %s, "
             "page generated at commit %s; the whole benchmark took %.0f s.%s Times are wall-clock per "
             "colony (one run of the colony), without the graph build.\n" % (
                 m["nproc"], m["cpu"], m["date"], m["commit"], COMMIT, res.get("bench_time_s", 0), load))
    # ---- verdict
    L.append("## Verdict\n")
    L.append("The paper claims (Tables 2–7) that IACO finds shorter and more stable paths than the "
             "classic ACO: IACO/ACO mean length = 0.845, 0.758, 0.862 in Simulations 1–3.\n")
    L.append("Faithful reading (`--preset paper`, Table 1) — means over seeds 1..8:\n")
    L.append("| scenario | paper's IACO/ACO | our IACO/ACO | IACO shorter? | IACO smaller spread? (std dev) | IACO gap to optimum | ACO gap to optimum |")
    L.append("|---|---|---|---|---|---|---|")
    for v in V:
        L.append("| %d | %.3f | %.3f | %s | %s (%.3f vs %.3f km) | %s | %s |" % (
            v["id"], v["paper_ratio"], v["ratio"], yes(v["shorter"]), yes(v["tighter"]),
            v["iaco"]["std_km"], v["aco"]["std_km"], pct(v["iaco"]["gap_mean_pct"]),
            pct(v["aco"]["gap_mean_pct"])))
    L.append("")
    L.append("Library defaults (both colonies with `local_factor = 0`, `q0 = 0.7`, `w_goal = 10`, "
             "`local_search = 1`, `local_search_rounds = 10`: the exact optimum of the corridor round "
             "each iteration's best path, repeated round its result while shorter, which the paper "
             "does not have):\n")
    L.append("| scenario | IACO/ACO | IACO shorter? | IACO smaller spread? (std dev) | IACO gap to optimum | ACO gap to optimum |")
    L.append("|---|---|---|---|---|---|")
    for v in V:
        d, da = v["def"], v["def_aco"]
        L.append("| %d | %.4f | %s | %s (%.4f vs %.4f km) | %s | %s |" % (
            v["id"], d["mean_km"] / da["mean_km"], cmp(d["mean_km"], da["mean_km"]),
            cmp(d["std_km"], da["std_km"]), d["std_km"], da["std_km"], pct(d["gap_mean_pct"]),
            pct(da["gap_mean_pct"])))
    L.append("")
    L.append(stop_text(V))
    n_short = sum(v["shorter"] for v in V)
    imp_iaco = [improved_after_first(v["iaco"]) for v in V]
    imp_aco = [improved_after_first(v["aco"]) for v in V]
    n_col = len(V[0]["iaco"]["lengths_km"])
    head = ("The faithful reading of the paper does not reproduce its claim" if n_short == 0 else
            "The faithful reading of the paper reproduces its ordering" if n_short == len(V) else
            "The faithful reading of the paper reproduces its claim only in part")
    lock = ("The faithful IACO never improves after its first iteration (%s of its %d colonies per "
            "scenario do; ACO: %s)" if sum(imp_iaco) == 0 else
            "The faithful IACO improves after its first iteration in %s of its %d colonies per "
            "scenario (ACO: %s)") % (" / ".join(map(str, imp_iaco)), n_col, " / ".join(map(str, imp_aco)))
    L.append(
        "**%s.** With Table 1's parameters and eq. 1–15 as printed, IACO's mean path is shorter than "
        "ACO's in %s scenarios; it is %s above the exact optimum where the classic ACO is %s. "
        "%s (column *improved after iteration 1*).\n" % (
            head, count_text(n_short, len(V)), " / ".join(pct(v["iaco"]["gap_mean_pct"]) for v in V),
            " / ".join(pct(v["aco"]["gap_mean_pct"]) for v in V), lock))
    L.append(commentary(
        "why the faithful IACO locks in. Eq. 11 adds Q^k = 100 to the ant's own τ^k = τ0 = 1 on every "
        "node it passes, and eq. 8 weighs a node by (τ^k / Σ_{m≠k} τ^m)^α with α = 5: after one walk "
        "an ant prefers its own nodes by a factor ≈ (101)^5 ≈ 10^10 and avoids every other ant's, so "
        "an ant tends to replay its first path and the colony's result is close to the best of ten "
        "first walks. Because the exclusion is a ratio between ants, no deposit can attract the whole "
        "colony to a good path (deposited on every field it cancels, on one ant's field it repels the "
        "other nine).") + "\n")
    abl = {row["label"]: [x["gap_mean_pct"] for x in row["scenarios"]] for row in res.get("ablation", {}).get("rows", [])}

    def gaps(label):
        return " / ".join(pct(x) for x in abl[label]) if label in abl else "(not run)"

    if abl:
        L.append(ablation_verdict(abl, res.get("ablation", {}).get("runs", 0), gaps))
    # The paper's lengths against the straight line between its own points (1 km planes and nodes,
    # heights in metres): how far above a straight crossing its IACO and its ACO were.
    rows, paper_vs_ours = [], []
    for scn, v in zip(res["scenarios"], V):
        a, b = scn["paper_start"], scn["paper_goal"]
        straight = ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2 + ((b[2] - a[2]) / 1000.0) ** 2) ** 0.5
        rows.append("%d: paper IACO %s, paper ACO %s over the %.2f km straight line; ours (faithful) "
                    "IACO %s, ACO %s over the exact optimum" % (
                        scn["id"], pct(100 * (statistics.mean(scn["paper"]["iaco"]) / straight - 1)),
                        pct(100 * (statistics.mean(scn["paper"]["aco"]) / straight - 1)), straight,
                        pct(v["iaco"]["gap_mean_pct"]), pct(v["aco"]["gap_mean_pct"])))
        paper_vs_ours.append((100 * (statistics.mean(scn["paper"]["aco"]) / straight - 1), v["aco"]["gap_mean_pct"]))
    worse_aco = sum(pa_gap > oa_gap for pa_gap, oa_gap in paper_vs_ours)
    L.append("**The paper's own lengths against the straight line** between its start and goal, beside "
             "ours against the exact optimum (" + "; ".join(rows) + "): the paper's classic ACO is further "
             "above its straight line than our classic ACO is above the optimum in %s scenarios, and a "
             "classic ACO with Table 1's parameters, implemented as eq. 10, 13 and 14 describe, beats the "
             "faithful IACO here in %s scenarios.\n" % (
                 count_text(worse_aco, len(V)), count_text(sum(not v["shorter"] for v in V), len(V))))
    if worse_aco == len(V):
        L.append(commentary("the paper's IACO/ACO ratios of 0.76–0.86 then reflect a weak ACO baseline "
                            "more than a strong IACO (the straight line is a lower bound, not the "
                            "optimum of the paper's terrain, so this is an estimate).") + "\n")
    nd = sum(cmp(v["def"]["mean_km"], v["def_aco"]["mean_km"]) != "**no**" for v in V)
    ns = sum(cmp(v["def"]["std_km"], v["def_aco"]["std_km"]) != "**no**" for v in V)
    margin = sum(v["def_ratio"] > v["paper_ratio"] for v in V)
    txt = ("**With the tuned defaults on both colonies**, IACO's mean is shorter than ACO's (or equal within half a metre) "
           "in %d of %d scenarios and its spread smaller (or equal) in %d of %d: %s" % (
               nd, len(V), ns, len(V),
               "on these three crossings the paper's ordering holds (IACO/ACO %s against the paper's %s)." % (
                   " / ".join("%.4f" % v["def_ratio"] for v in V), " / ".join("%.3f" % v["paper_ratio"] for v in V))
               if nd == len(V) and ns == len(V) else
               "the paper's ordering holds only in part." if nd or ns else "the paper's ordering does not hold."))
    if nd == len(V) and margin == len(V):
        txt += " The margin is smaller than the paper's in every scenario."
    if "validation" in res and res["validation"].get("aco_per_pair"):
        va = res["validation"]
        d = [g for g in va["grid"] if g["q0"] == 0.7 and g["w_goal"] == 10]
        if d:
            aco_mean, iaco_mean = statistics.mean(va["aco_per_pair"]), d[0]["gap_mean_pct"]
            a0 = va.get("alpha0_per_pair", [float("nan")])
            txt += (" On the %d held-out crossings %s: the classic ACO with the same settings averages %s "
                    "to IACO's %s (worst crossing %s against %s), and IACO with its pheromone switched off "
                    "(α = 0) averages %s (worst %s), %.2f percentage points from IACO with it." % (
                        len(va["pairs"]),
                        "the two colonies are level (within 0.01 percentage points)"
                        if abs(aco_mean - iaco_mean) < 0.01 else
                        "the ordering reverses" if aco_mean < iaco_mean else "the ordering holds",
                        pct(aco_mean), pct(iaco_mean), pct(max(va["aco_per_pair"])),
                        pct(d[0]["gap_max_of_means_pct"]), pct(statistics.mean(a0)), pct(max(a0)),
                        abs(statistics.mean(a0) - iaco_mean)))
    L.append(txt + "\n")
    ok = [v["def"]["gap_mean_pct"] <= 2.0 for v in V]
    elsewhere = []
    va = res.get("validation", {})
    dv = [g for g in va.get("grid", []) if g["q0"] == 0.7 and g["w_goal"] == 10]
    if dv:
        elsewhere.append("on the held-out crossings (below) the default IACO's mean is within 2 %% on %d of "
                         "%d (worst %s)" % (dv[0]["pairs_within_2pct"], len(va["pairs"]),
                                           pct(dv[0]["gap_max_of_means_pct"])))
    fine_rows = [r for r in res.get("fine", {}).get("rows", []) if r["spacing"]]
    if fine_rows:
        within = sum(r["default_iaco"]["gap_mean_pct"] <= 2.0 for r in fine_rows)
        elsewhere.append("on the finer lattices on %d of %d (worst %s)" % (
            within, len(fine_rows), pct(max(r["default_iaco"]["gap_mean_pct"] for r in fine_rows))))
    L.append("**Quality target** (default IACO mean within 2 %% of the exact optimum in every "
             "scenario): %s.%s\n" % (
                 "met in all %d scenarios" % len(V) if all(ok) else "missed in scenario(s) %s" % ", ".join(
                     str(v["id"]) for v, o in zip(V, ok) if not o),
                 (" Elsewhere: " + "; ".join(elsewhere) + ".") if elsewhere else ""))
    # ---- configurations
    L.append("## Set-up\n")
    L.append("* Lattice: the paper's Table 1 layout, 21 planes × 21 nodes × 11 depth levels: one plane "
             "per 1 km grid column along x, one node per row, 11 levels from the deepest seabed point of "
             "the map (level 0) to the surface (level 10). The maps are real bathymetry (data/README.txt): "
             "a flat shelf only 40–95 m deep (levels 9.5 m apart) and a continental slope 224–1215 m deep "
             "(levels 121.5 m apart); the paper's area was 21 km × 21 km × 2 km.\n"
             "* Points: the paper gives (plane, node, height above the deepest point); ours are 0-based "
             "indices (i, j, k) with k at the same fraction of the water column (details per scenario).\n"
             "* `--preset paper` (`iaco3d::paperPreset()`): Table 1 — 10 ants, 100 iterations, α = 5, "
             "ρ = 0.5, τ0 = 1, Q^k = 100, ζ = 0.2, K = 100; lengths in km; pure roulette (q0 = 0); "
             "eq. 11 as printed (local_factor = 1); eq. 15 on the best ant's field, iteration-best; "
             "H = D^-1 S Q^-1. Move window ±2 nodes laterally and vertically.\n"
             "* Library default (no flags): the same except `local_factor = 0`, `q0 = 0.7`, "
             "`w_goal = 10` (chosen on held-out crossings, below). The edge check (segments between "
             "nodes tested against the seabed) is on in both; it shapes the graph that every planner and "
             "the optimum share.\n"
             "* Exact optimum: dynamic programming over the same plane graph (`--algorithm optimal`).\n")
    # ---- scenarios
    L.append("## The three simulations\n")
    for scn in res["scenarios"]:
        L.append(scenario_section(scn, img))
    # ---- ablation
    if "ablation" in res:
        ab = res["ablation"]
        L.append("## Ablation over the ambiguous choices\n")
        L.append("One change at a time, %d seeds per cell (mean gap to the optimum; worst in brackets). "
                 "Flags are given after `--preset paper` where the row says so, else on top of the "
                 "defaults.\n" % ab["runs"])
        L.append("| variant | colony | flags | scenario 1 | scenario 2 | scenario 3 | std dev s1/s2/s3 [km] |")
        L.append("|---|---|---|---|---|---|---|")
        for row in ab["rows"]:
            L.append("| %s | %s | `%s` | %s | %s |" % (
                row["label"], row["algorithm"].upper(), row["flags"] or "(defaults)",
                " | ".join("%s (%s)" % (pct(s["gap_mean_pct"]), pct(s["gap_worst_pct"])) for s in row["scenarios"]),
                " / ".join("%.3f" % s["std_km"] for s in row["scenarios"])))
        L.append("")
        L.append("![Ablation: mean gap per variant and scenario](%s/results_ablation.png)\n" % img)
        all_ants = abl.get("default, global deposit to every ant")
        alpha0 = abl.get("default, alpha = 0 (pheromone off: heuristic only)")
        if all_ants and alpha0:
            L.append("In the default configuration, a global deposit on every ant's field gives %s of "
                     "α = 0 (%s against %s)." % (
                         "exactly the result" if all_ants == alpha0 else "a different result from that",
                         gaps("default, global deposit to every ant"),
                         gaps("default, alpha = 0 (pheromone off: heuristic only)")) +
                     (" A deposit common to all fields cancels in the ratio of eq. 8, so the exclusion "
                      "pheromone can only repel, never gather the colony.\n" if all_ants == alpha0 else "\n"))
        L.append(commentary(
            "reading the table, the global-deposit target (best ant or every ant), iteration- versus "
            "global-best and the units of Q^k / f barely move the faithful IACO, because with the local "
            "update on the ants are locked before any global deposit counts; Q^k = 1 or α = 1 weaken the "
            "lock a little; with eq. 11 off, q0 lets the walks exploit the heuristic, and w_goal points "
            "the heuristic at the goal.") + "\n")
    # ---- validation
    if "validation" in res:
        va = res["validation"]
        L.append("## How the defaults were chosen: held-out crossings\n")
        L.append("So that the defaults are not tuned on the three scenarios they are reported on, q0 and "
                 "w_goal were chosen on %d other crossings (random start/goal pairs on opposite edges of "
                 "both maps, along ±x and ±y, random free levels, seed %d; `validation_pairs()` in "
                 "bench/paper_bench.py), %d seeds each, with the local update off:\n" % (
                     len(va["pairs"]), paper_bench.VALIDATION_SEED, va["runs"]))
        L.append("| q0 | w_goal | mean gap over crossings | worst crossing (mean gap) | worst single run | crossings within 2 % | mean time [ms] |")
        L.append("|---|---|---|---|---|---|---|")
        best = min(va["grid"], key=lambda g: g["gap_mean_pct"])
        for g in va["grid"]:
            mark = " **(lowest)**" if g is best else ""
            L.append("| %.1f | %g | %s%s | %s | %s | %d / %d | %.2f |" % (
                g["q0"], g["w_goal"], pct(g["gap_mean_pct"]), mark, pct(g["gap_max_of_means_pct"]),
                pct(g["gap_worst_pct"]), g["pairs_within_2pct"], len(va["pairs"]), 1000 * g["mean_time_s"]))
        L.append("")
        L.append("Crossings: " + "; ".join("%d: %s %s→%s" % (p["id"], p["map"].split("_21")[0], tuple(p["start"]),
                                                              tuple(p["goal"])) for p in va["pairs"]) + ".\n")
        dflt = [g for g in va["grid"] if g["q0"] == 0.7 and g["w_goal"] == 10]
        if dflt:
            d = dflt[0]
            rank_mean = 1 + sum(g["gap_mean_pct"] < d["gap_mean_pct"] for g in va["grid"])
            rank_max = 1 + sum(g["gap_max_of_means_pct"] < d["gap_max_of_means_pct"] for g in va["grid"])
            hard = [p for p, g in zip(va["pairs"], d["per_pair"]) if g > 2]
            aco_better = sum(a < g for a, g in zip(va["aco_per_pair"], d["per_pair"]))
            hard_aco_better = sum(a < g for a, g in zip(va["aco_per_pair"], d["per_pair"]) if g > 2)
            L.append("The defaults q0 = 0.7, w_goal = 10 rank %d of %d by mean gap (%s) and %d of %d by "
                     "the worst crossing (%s). They are within 2 %% on %d of %d crossings; the others: "
                     "%s. The classic ACO with the same q0 and w_goal has mean %s, worst crossing %s, per "
                     "crossing %s: shorter than IACO on %s crossings, and on %s of those where IACO is "
                     "above 2 %%.\n" % (
                         rank_mean, len(va["grid"]), pct(d["gap_mean_pct"]), rank_max, len(va["grid"]),
                         pct(d["gap_max_of_means_pct"]), d["pairs_within_2pct"], len(va["pairs"]),
                         ", ".join("%d (%s)" % (p["id"], pct(g)) for p, g in zip(va["pairs"], d["per_pair"]) if g > 2) or "none",
                         pct(statistics.mean(va["aco_per_pair"])), pct(max(va["aco_per_pair"])),
                         " / ".join("%.2f" % g for g in va["aco_per_pair"]),
                         count_text(aco_better, len(va["pairs"])), count_text(hard_aco_better, len(hard))))
            if hard:
                L.append(commentary("the crossings above 2 % are long diagonal ones, where IACO's pheromone "
                                    "cannot concentrate the colony on the best path (see the verdict).") + "\n")
    # ---- sweep
    if "sweep" in res:
        sw = res["sweep"]
        L.append("## Sweep: ants, iterations, α, ρ\n")
        L.append("IACO with the defaults, one parameter changed at a time, %d seeds per point. Pick a "
                 "budget from the time row; the gap row shows what it buys.\n" % sw["runs"])
        L.append("![Sweep: mean and worst gap, and time, against ants, iterations, alpha, rho](%s/sweep_gap_time.png)\n" % img)
        L.append("| parameter | value | mean gap s1 / s2 / s3 | mean time s1 / s2 / s3 [ms] |")
        L.append("|---|---|---|---|")
        for param, pts in sw["params"].items():
            for pnt in pts:
                L.append("| %s | %g | %s | %s |" % (
                    param, pnt["value"], " / ".join(pct(s["gap_mean_pct"]) for s in pnt["scenarios"]),
                    " / ".join("%.2f" % (1000 * s["mean_time_s"]) for s in pnt["scenarios"])))
        L.append("")
    # ---- fine lattices
    if "fine" in res:
        fi = res["fine"]
        L.append("## Past the paper's scale: finer lattices over the same area\n")
        L.append("The same three crossings (the same world start and goal, snapped to the finer lattice), "
                 "%d seeds per colony, Table 1's budget (10 ants, 100 iterations).\n" % fi["runs"])
        L.append("| scenario | lattice | nodes (shape) | live nodes | graph build [s] | optimum [km] | optimum time [s] | ACO paper | IACO paper | ACO default | IACO default | IACO default time [s] |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for row in fi["rows"]:
            L.append("| %d | %s | %d (%s) | %d | %.2f | %.3f | %.3f | %s | %s | %s | %s | %.3f |" % (
                row["scenario"], row["label"], row["nodes"], "×".join(map(str, row["shape"])),
                row["live_nodes"], row["graph_time_s"], row["default_iaco"]["optimum_km"],
                row.get("optimum_time_s", float("nan")),
                pct(row["paper_aco"]["gap_mean_pct"]), pct(row["paper_iaco"]["gap_mean_pct"]),
                pct(row["default_aco"]["gap_mean_pct"]), pct(row["default_iaco"]["gap_mean_pct"]),
                row["default_iaco"]["mean_time_s"]))
        L.append("")
        L.append("![Quality and time against lattice size](%s/results_fine.png)\n" % img)
        L.append("Example command (largest lattice, scenario 2): `%s`.\n" % [
            r for r in fi["rows"] if r["scenario"] == 2][-1]["default_iaco"]["command"])
        base = {scn["id"]: scn["runs"] for scn in res["scenarios"]}
        finest = [r for r in fi["rows"] if r["spacing"] and r["spacing"][0] == min(
            q["spacing"][0] for q in fi["rows"] if q["spacing"])]
        keys = ["paper_aco", "paper_iaco", "default_aco", "default_iaco"]
        grows = sum(r[k]["gap_mean_pct"] > base[r["scenario"]][k]["gap_mean_pct"] for r in finest for k in keys
                    if r["scenario"] in base)
        opt_faster = sum(r.get("optimum_time_s", float("inf")) < r["default_iaco"]["mean_time_s"] for r in fi["rows"])
        L.append("On the finest lattices (%g m) the mean gap of a colony is larger than on the paper's lattice "
                 "in %s (colony, scenario) cells; the default IACO's mean gap there is %s (scenarios %s), "
                 "within 2 %% in %s. The exact optimum (gap 0 by definition) takes less time than one "
                 "default IACO colony on %s rows (column *optimum time*).\n" % (
                     finest[0]["spacing"][0] if finest else float("nan"),
                     count_text(grows, len(finest) * len(keys)),
                     " / ".join(pct(r["default_iaco"]["gap_mean_pct"]) for r in finest),
                     " / ".join(str(r["scenario"]) for r in finest),
                     count_text(sum(r["default_iaco"]["gap_mean_pct"] <= 2 for r in finest), len(finest)),
                     count_text(opt_faster, len(fi["rows"]))))
        L.append(commentary("on finer lattices a path makes ten times more choices (210 planes instead of "
                            "21), the goal term of the heuristic differs less between neighbouring "
                            "candidates, and 10 ants × 100 iterations explore a far smaller share of the "
                            "paths. The default IACO has a local search the paper does not have "
                            "(`local_search 1`: the exact optimum of the corridor one node wide "
                            "around each iteration's best path, repeated round its result while "
                            "shorter up to `local_search_rounds` = 10 times, `corridorDescent` in "
                            "planners/colony.hpp); the paper preset has it off. The scale series up "
                            "to 1e7 nodes is in [performance.md](performance.md).") + "\n")
    L.append("## Notes\n")
    L.append("* Bit-for-bit: each run is seeded (seeds 1..8, `--seed 1 --runs 8`), so the tables regenerate "
             "identically on the same build; times vary with the machine's load (above), so "
             "compare orders of magnitude.\n"
             "* The regression test `test/test_quality.cpp` checks, on scenarios 1 and 3 with seeds 1..8, "
             "that the default IACO's mean gap stays within the measured value plus a margin.\n"
             "* The paper's lengths (≈ 25–30 km for a 20–21 km crossing) and ours are on different terrain "
             "and heights, so only ratios and gaps compare.\n"
             "* Not reproduced: the paper's MATLAB times (seconds) against ours (milliseconds, C++); its "
             "Figure 5 terrain (a 2 km deep area) — our maps are the bundled real grids, 95 m and 1215 m "
             "deep.\n")
    os.makedirs(os.path.dirname(md), exist_ok=True)
    with open(md + ".tmp", "w") as f:
        f.write("\n".join(L))
    os.replace(md + ".tmp", md)


if __name__ == "__main__":
    main()
