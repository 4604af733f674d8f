#!/usr/bin/env python3
"""Formats bench_octoscale's key=value lines (stdin) as the OctoMap scale section of
docs/performance.md (between its markers; scripts/performance_octomap.sh puts it there).

Every sentence that states a result is computed from the numbers read here."""
import sys

from loglog import slope

rows = [dict(kv.split("=", 1) for kv in line.split()) for line in sys.stdin if line.strip()]
for r in rows:
    for k, v in r.items():
        if k not in ("shape", "status"):
            r[k] = float(v)

print("The harbour OctoMap (bench/harbour_tree.hpp: 100 × 50 × 25 m at 0.5 m, a seabed, a quay wall,")
print("a pier on pillars, a moored hull, a breakwater) cut to about N voxels about its centre (full")
print("depth), the lattice at the tree's resolution (one node per voxel), crossed west edge to east")
print("edge at mid-width, 12.25 m deep, unknown space occupied, every candidate move edge-checked")
print("(bench/bench_octoscale.cpp). Seconds of wall time. \"field\": the distance field, built on")
print("first use; \"graph 1 t / 2 t\": the search graph's edge checks with `threads` 1 / 2 (the field")
print("already built); \"whole request\": a fresh map (field unbuilt), its lattice and `planRequest`")
print("(graph, exact optimum, one default IACO run, refinement; default threads), of which \"graph\"")
print("(field included) and the IACO run and refinement. Gaps: mean over seeds 1 … S against the")
print("exact optimum of the same graph. \"its CPU\": the CPU seconds of all threads during the whole")
print("request, which a loaded machine inflates far less than the wall time (on an idle 2-core")
print("machine the wall time lies between half of it and all of it). RSS: the process's peak.")
print()
print("| nodes | shape | clearance | live | edges | lattice | field | graph 1 t / 2 t | speed-up | whole request | its CPU (all threads) | of it graph | IACO run | refine | IACO gap (worst) | ACO gap | peak RSS |")
print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    print(f"| {r['nodes']:.3g} | {r['shape']} | {r['clearance']:g} m | {r['live']:.3g} | {r['edges']:.3g} "
          f"| {r['lattice']:.3f} | {r['field']:.3f} | {r['graph_1t']:.3f} / {r['graph_2t']:.3f} "
          f"| {r['graph_1t'] / r['graph_2t']:.2f}× | **{r['whole']:.3f}** | {r['whole_cpu']:.3f} | {r['whole_graph']:.3f} "
          f"| {r['iaco']:.3f} | {r['refine']:.3f} "
          f"| {r['iaco_gap']:+.2f} % ({r['iaco_worst']:+.2f} %) | {r['aco_gap']:+.2f} % | {r['rss_mib']:.0f} MiB |")
print()

main = [r for r in rows if r["clearance"] == 1.0]


if len(main) >= 2:
    print("Fitted growth at 1 m clearance (least-squares slope of log time against log nodes): "
          + ", ".join(f"{name} ~ N^{slope(main, key):.2f}" for name, key in
                      [("field", "field"), ("graph (2 t)", "graph_2t"), ("whole request", "whole"),
                       ("peak RSS", "rss_mib")]) + ".")
big = max(main or rows, key=lambda r: r["nodes"])
verdict = "meets" if big["whole"] <= 1.0 else "misses"
print(f"At {big['nodes']:.3g} nodes and {big['clearance']:g} m clearance the whole request took "
      f"{big['whole']:.3f} s of wall time ({big['whole_cpu']:.3f} CPU seconds): it {verdict} the issue's target of 1 s; the graph build with 2 threads was "
      f"{big['graph_1t'] / big['graph_2t']:.2f}× faster than with 1 (a shared machine: see the load above).")
fits = [r for r in main if r["whole"] <= 1.0]
if fits:
    print(f"Largest lattice of the series planned end to end within 1 s: {max(r['nodes'] for r in fits):.3g} nodes.")
