#!/usr/bin/env python3
"""Formats bench_scale's key=value lines (stdin) as the scale section of docs/performance.md.

Every sentence that states a result is computed from the numbers read here."""
import math
import sys

rows = [dict(kv.split("=", 1) for kv in line.split()) for line in sys.stdin if line.strip()]
for r in rows:
    for k, v in r.items():
        if k != "shape":
            r[k] = float(v)
on = [r for r in rows if r["local_search"] > 0]
off = {r["target"]: r for r in rows if r["local_search"] == 0}

print("The steep-slope grid resampled to q × q nodes a level and q / 4 levels (bench/bench_scale.cpp),")
print("crossed west edge to east edge along the paper's diagonal (0,17,4) → (20,4,8) scaled to the")
print("lattice; library defaults (IACO: 10 ants × 100 iterations, local search 1). Seconds of wall")
print("time; \"2 t\" with `threads 2`, \"1 t\" with `threads 1`, in the same process. Gaps: mean over")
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


def slope(key):
    pts = [(math.log(r["nodes"]), math.log(r[key])) for r in on if r[key] > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


print("Fitted growth (least-squares slope of log time against log nodes over the series): "
      + ", ".join(f"{name} ~ N^{slope(key):.2f}" for name, key in
                  [("graph (2 t)", "graph_2t"), ("optimum", "optimum"), ("IACO", "iaco"),
                   ("ACO", "aco"), ("peak RSS", "rss_mib")]) + ".")
worst = max(on, key=lambda r: abs(r["iaco_gap"]))
print(f"Largest IACO mean gap with the local search: {worst['iaco_gap']:+.2f} % at {worst['nodes']:.3g} nodes; "
      f"speed-up of the graph build with 2 threads: {min(r['graph_1t'] / r['graph_2t'] for r in on):.2f}× "
      f"to {max(r['graph_1t'] / r['graph_2t'] for r in on):.2f}× (a shared machine: see the load above).")
