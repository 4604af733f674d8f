#!/usr/bin/env python3
"""Formats bench_scale's key=value lines (stdin) as the scale section of docs/performance.md.

Every sentence that states a result is computed from the numbers read here."""
import math
import sys

from loglog import fit, slope

rows = [dict(kv.split("=", 1) for kv in line.split()) for line in sys.stdin if line.strip()]
for r in rows:
    for k, v in r.items():
        if k not in ("shape", "grid", "request_algorithm"):
            r[k] = float(v)
    # the whole request is the default IACO's (bench_scale timed the classic ACO's until 2026-12-22)
    if r.get("request_2t", 0) > 0 and r.get("request_algorithm") != "iaco":
        sys.exit(f"scale_report: a row's whole request ran {r.get('request_algorithm', 'an unnamed algorithm')}, "
                 "not iaco: rerun bench_scale (it must print request_algorithm=iaco)")
    r.setdefault("grid", "steep")
    r.setdefault("local_search_rounds", 1)
    # the variant of the colonies' local search: off, one pass (the default before issue 22), or
    # the defaults (the row that also runs the whole request)
    r["variant"] = ("off" if r["local_search"] == 0 else
                    "one" if r["local_search_rounds"] == 1 and r.get("request_2t", 0) <= 0 else "default")
all_rows = rows
rows = [r for r in all_rows if r["grid"] == "steep"]
on = [r for r in rows if r["variant"] == "default"]
off = {r["target"]: r for r in rows if r["variant"] == "off"}

print("The steep-slope grid resampled to q × q nodes a level and q / 4 levels (bench/bench_scale.cpp),")
print("crossed west edge to east edge along the paper's diagonal (0,17,4) → (20,4,8) scaled to the")
print("lattice; library defaults (IACO: 10 ants × 100 iterations, local search 1, up to 10 passes). Seconds of wall")
print("time; \"2 t\" with `threads 2`, \"1 t\" with `threads 1` pinned to the faster core, in the same process. Gaps: mean over")
print("seeds 1 … S against the exact optimum of the same graph. RSS: the process's peak (lattice,")
print("graph, optimum and both colonies).")
print()
print("| nodes | shape | live | edges | lattice 1 t / 2 t | graph 1 t / 2 t | speed-up | optimum | IACO run | ACO run | IACO gap (worst) | ACO gap | gap without local search IACO / ACO | peak RSS |")
print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in on:
    o = off.get(r["target"])
    nols = f"{o['iaco_gap']:+.2f} % / {o['aco_gap']:+.2f} %" if o else "–"
    print(f"| {r['nodes']:.3g} | {r['shape']} | {r['live']:.3g} | {r['edges']:.3g} "
          f"| {r['lattice_1t']:.3f} / {r['lattice_2t']:.3f} | {r['graph_1t']:.3f} / {r['graph_2t']:.3f} "
          f"| {r['graph_1t'] / r['graph_2t']:.2f}× | {r['optimum']:.3f} | {r['iaco']:.3f} | {r['aco']:.3f} "
          f"| {r['iaco_gap']:+.2f} % ({r['iaco_worst']:+.2f} %) | {r['aco_gap']:+.2f} % | {nols} "
          f"| {r['rss_mib']:.0f} MiB |")
print()


print("Fitted growth (least-squares slope of log time against log nodes over the series): "
      + ", ".join(f"{name} ~ N^{slope(on, key):.2f}" for name, key in
                  [("graph (2 t)", "graph_2t"), ("optimum", "optimum"), ("IACO", "iaco"),
                   ("ACO", "aco"), ("peak RSS", "rss_mib")]) + ".")
worst = max(on, key=lambda r: abs(r["iaco_gap"]))
print(f"Largest IACO mean gap with the local search: {worst['iaco_gap']:+.2f} % at {worst['nodes']:.3g} nodes; "
      f"speed-up of the graph build with 2 threads: {min(r['graph_1t'] / r['graph_2t'] for r in on):.2f}× "
      f"to {max(r['graph_1t'] / r['graph_2t'] for r in on):.2f}× (a shared machine: see the load above).")

print()
print("### The colonies on three grids")
print()
print("The colonies' gaps to the exact optimum of the same graph on three grids (bench/bench_scale.cpp):")
print("`steep`, the series above; `coast`, the Juan de Fuca coast grid (20 m clearance) resampled by one")
print("factor in x, y and z from its 179 × 106 × 31 lattice, from README's start in the strait out to its")
print("mouth round the cape that blocks the straight line; `canyon_a` and `canyon_b`, the held-out canyon grid")
print("(data/f_juan_de_fuca_canyon_312x291.asc, 100 m cells, never used to choose a default) with")
print("nodes / (312 · 291) levels, crossed diagonally. Mean and worst gap over seeds 1 … S; \"one pass\" is")
print("the default IACO with `local_search_rounds 1` (the default before issue 22), \"no local search\" both")
print("colonies with `local_search 0`. \"refined\" is the delivered path of one default request (seed 1),")
print("beside the straight line between its ends, which the refinement can reach only where it is free.")
print("\"nodes\" counts the graph's: the lattice's planes from the start's to the goal's (on `coast` a part of")
print("the lattice's x extent).")
print()
print("| grid | nodes | shape | optimum | IACO gap mean (worst) | one pass mean (worst) | ACO gap mean (worst) | no local search IACO / ACO | refined | straight line |")
print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|")
order = ["steep", "coast", "canyon_a", "canyon_b"]
by = {}
for r in all_rows:
    by.setdefault((r["grid"], r["target"], r["variant"]), r)
defaults = sorted((r for r in all_rows if r["variant"] == "default"),
                  key=lambda r: (order.index(r["grid"]) if r["grid"] in order else 99, r["target"]))


def pair(r, key):
    """Mean gap (worst gap) of one colony, as a table cell."""
    if key + "_worst" not in r:
        return f"{r[key + '_gap']:+.2f} %"
    return f"{r[key + '_gap']:+.2f} % ({r[key + '_worst']:+.2f} %)"


for r in defaults:
    one = by.get((r["grid"], r["target"], "one"))
    o = by.get((r["grid"], r["target"], "off"))
    refined = f"{r['request_length']:.0f} m" if r.get("request_length", 0) > 0 else "–"
    straight = (f"{r['straight_length']:.0f} m ({'free' if r['straight_free'] else 'blocked'})"
                if "straight_length" in r else "–")
    nols = f"{o['iaco_gap']:+.2f} % / {o['aco_gap']:+.2f} %" if o else "–"
    print(f"| {r['grid']} | {r['nodes']:.3g} | {r['shape']} | {r.get('optimum_length', 0):.0f} m "
          f"| {pair(r, 'iaco')} | {pair(one, 'iaco') if one else '–'} | {pair(r, 'aco')} | {nols} "
          f"| {refined} | {straight} |")
print()
for target in (1e6, 1e7):
    at = [r for r in defaults if abs(math.log(r["target"] / target)) < 0.2]
    if not at:
        continue
    met = all(r["iaco_gap"] <= 1 and r.get("iaco_worst", r["iaco_gap"]) <= 2 for r in at)
    print(f"- Target of issue 22 at {target:.0e} nodes (default IACO mean gap ≤ 1 % and worst ≤ 2 % over "
          f"{int(at[0]['seeds'])} seeds on every grid): " + ", ".join(
              f"{r['grid']} {r['iaco_gap']:+.2f} % ({r.get('iaco_worst', r['iaco_gap']):+.2f} %)" for r in at)
          + (": met." if met else ": not met."))

print()
print("### The whole request")
print()
print("One request through `planRequest` (request.hpp, the pipeline of the CLI and the ROS node):")
print("graph, exact optimum, one default IACO run (it stops once its best equals the optimum: issue 23")
print("item 5: \"IACO\" then gives its iterations) and its refinement, in a fresh graph, with")
print("`threads 1` (pinned to the faster core) and `threads 2` alternating in the same process (5 times each up to 2e6 nodes, 3")
print("times up to 2e7, once beyond; the repetition of median time stands for each); the stages are")
print("those of the 2-thread request (\"optimum\": its forward sweep with the corridors' backward sweep beside")
print("it; \"refinement\": the corridors, then the run's and the corridors' refinements side by side).")
print("\"end to end\" adds the lattice (2 t): map to refined path. \"CPU 1 t\" is the CPU time")
print("of the 1-thread request (user + system): on a busy machine it stays near the idle wall time of")
print("one thread, which the wall times do not. \"attainable\" is what a second thread can gain at")
print("most over the faster core alone at the time: 1 + (the faster core's time / the slower core's) on a fixed")
print("compute loop pinned to each core before and after the requests (bench_scale's coreLoopTimes); on")
print("this VM one core at times runs the loop tens of percent slower than the other.")
print()
print("| nodes | lattice | graph | optimum | IACO | refinement | request 1 t / 2 t | speed-up | attainable | CPU 1 t / 2 t | end to end | refined length |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")


def attainable(r):
    """1 + fast / slow core loop time, or None when the cores were not measured."""
    if r.get("core_fast_s", -1) <= 0 or r.get("core_slow_s", -1) <= 0:
        return None
    return 1 + r["core_fast_s"] / r["core_slow_s"]


def attainable_text(r):
    a = attainable(r)
    return f"{a:.2f}×" if a else "–"


def iterations_text(r):
    """The request colony's iterations when it stopped at the optimum (issue 23 item 5)."""
    if not r.get("request_stopped_at_optimum"):
        return ""
    return f" ({int(r['request_iterations'])} it.)"


req = [r for r in on if r.get("request_2t", 0) > 0]
for r in req:
    r["e2e"] = r["lattice_2t"] + r["request_2t"]
    print(f"| {r['nodes']:.3g} | {r['lattice_2t']:.3f} | {r['request_graph']:.3f} | {r['request_optimum']:.3f} "
          f"| {r['request_colony']:.3f}{iterations_text(r)} | {r['request_refine']:.3f} "
          f"| {r['request_1t']:.3f} / {r['request_2t']:.3f} | {r['request_1t'] / r['request_2t']:.2f}× "
          f"| {attainable_text(r)} "
          f"| {r['request_cpu_1t']:.3f} / {r['request_cpu_2t']:.3f} | {r['e2e']:.3f} | {r['request_length']:.0f} m |")
print()


def near(target):
    rows = [r for r in req if abs(math.log(r["target"] / target)) < 0.2]
    return rows[0] if rows else None


verdicts = []
for target, bound, rss in [(1e6, 0.5, None), (1e7, 5.0, 1024.0)]:
    r = near(target)
    if not r:
        continue
    met = r["request_2t"] <= bound and (rss is None or r["rss_mib"] <= rss)
    text = (f"{r['nodes']:.3g} nodes: whole request {r['request_2t']:.3f} s with 2 threads "
            f"(target ≤ {bound:g} s")
    if rss is not None:
        text += f"; peak RSS {r['rss_mib']:.0f} MiB, target ≤ 1 GiB"
    else:
        text += (f"; IACO gap {r['iaco_gap']:+.2f} %, target ≤ 3 %; speed-up "
                 f"{r['request_1t'] / r['request_2t']:.2f}× against 1 thread, target ≥ 1.7×")
        a = attainable(r)
        if a:
            text += (f"; the cores ran the fixed loop in {r['core_fast_s']:.3f} s and "
                     f"{r['core_slow_s']:.3f} s, so a second thread could gain at most {a:.2f}×")
        if r.get("memory_stream_gain", -1) > 0:
            text += (f"; memory-bound loops gained {r['memory_stream_gain']:.2f}× (streaming) and "
                     f"{r['memory_random_gain']:.2f}× (dependent random reads) from the second core "
                     f"after the requests")
        met = met and r["iaco_gap"] <= 3 and r["request_1t"] / r["request_2t"] >= 1.7
    verdicts.append(text + ("): met" if met else "): not met"))
if verdicts:
    for v in verdicts:
        print(f"- Target of issue 12 at {v}.")
r = near(1e6)
if r:  # issue 22: the whole request at 1e6 nodes, on a quiet machine
    sp = r["request_1t"] / r["request_2t"]
    a = attainable(r)
    met = r["request_2t"] <= 0.25 and sp >= 1.8
    print(f"- Target of issue 22 at {r['nodes']:.3g} nodes: whole request {r['request_2t']:.3f} s with "
          f"2 threads (target ≤ 0.25 s) and a 2-thread speed-up of {sp:.2f}× (target ≥ 1.8×"
          + (f"; attainable {a:.2f}×" if a else "") + f"; CPU time {r['request_cpu_1t']:.3f} s with 1 thread, "
          f"{r['request_cpu_2t']:.3f} s with 2): " + ("met" if met else "not met") + ".")
if req:
    print(f"- Speed-up of the whole request with 2 threads: "
          f"{min(r['request_1t'] / r['request_2t'] for r in req):.2f}× to "
          f"{max(r['request_1t'] / r['request_2t'] for r in req):.2f}× (medians of up to 5 "
          f"alternating 1- and 2-thread requests in one process).")
faulted = [r for r in req if "request_faults_1t" in r]
if faulted:
    print("- Page faults of the median request, 1 / 2 threads (fresh pages faulted in; the programs keep "
          "freed memory for the next request, core/memory.hpp keepFreedMemoryForReuse): "
          + ", ".join(f"{r['nodes']:.3g} nodes {r['request_faults_1t']:.0f} / {r['request_faults_2t']:.0f}"
                      for r in faulted) + ".")
big = [r for r in req if r["nodes"] >= 5e4]
f = fit(big, "e2e")
for limit in (1.0, 10.0):
    inside = [r for r in req if r["e2e"] <= limit]
    measured = (f"{max(inside, key=lambda r: r['nodes'])['nodes']:.3g} nodes measured"
                if inside else "no measured size")
    fitted = ""
    if f and f[1] > 0:
        n = math.exp((math.log(limit) - f[0]) / f[1])
        beyond = n > max(r["nodes"] for r in req)
        fitted = (f", ~{n:.2g} nodes from the fitted growth (end to end ~ N^{f[1]:.2f} over the rows "
                  f"from 5e4 nodes{'; an extrapolation beyond the largest row' if beyond else ''})")
    print(f"- Largest lattice planned end to end (map to refined path, 2 threads) in {limit:g} s: "
          f"{measured}{fitted}.")
