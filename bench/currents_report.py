#!/usr/bin/env python3
"""Tables and pictures of issue 21's current benchmarks (report, never assert).

Usage: currents_report.py REF.json BENCH.json IMG_DIR > section.md
REF.json from bench/currents_reference.py, BENCH.json from build/bench/bench_currents; writes
IMG_DIR/currents_*.png and prints the markdown section scripts/currents.sh puts into
docs/currents.md.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ref = json.load(open(sys.argv[1]))
bench = json.load(open(sys.argv[2]))
img = sys.argv[3]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
out = []


def p(s=""):
    out.append(s)


def draw(name, case, title, extra=None, km=False):
    f = 1e-3 if km else 1.0
    fig, ax = plt.subplots(figsize=(8, 4.6))
    if extra:
        extra(ax)
    q = np.array(case["quiver"])
    if len(q):
        ax.quiver(q[:, 0] * f, q[:, 1] * f, q[:, 2], q[:, 3], color="tab:green" if km else "0.6",
                  width=0.002)
    s = np.array(case["shortest_path"])
    t = np.array(case["fastest_path"])
    ax.plot(s[:, 0] * f, s[:, 1] * f, "-", color="tab:blue", lw=2,
            label="shortest lattice path: %.1f s" % case["shortest_s"])
    ax.plot(t[:, 0] * f, t[:, 1] * f, "-", color="tab:red", lw=2,
            label="fastest lattice path: %.1f s" % case["fastest_s"])
    d = np.array(case.get("delivered_path", []))
    if len(d):
        ax.plot(d[:, 0] * f, d[:, 1] * f, "-", color="tab:orange", lw=1.5,
                label="delivered (refined on time): %.1f s" % case["delivered_s"])
    ax.plot([s[0, 0] * f], [s[0, 1] * f], "ko")
    ax.plot([s[-1, 0] * f], [s[-1, 1] * f], "k*", ms=12)
    ax.set_aspect("equal")
    ax.set_xlabel("x [km]" if km else "x [m]")
    ax.set_ylabel("y [km]" if km else "y [m]")
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "currents_%s.png" % name), dpi=110)
    plt.close(fig)


# 1. the reference's convergence and the lattice's gap
for name, label in (("vortex", "Rankine vortex"), ("gyre", "steady double gyre")):
    r = ref[name]
    conv = r["convergence"]
    T = conv[-1]["time_s"]
    p("**%s**, start (%g, %g) m, goal (%g, %g) m, V = %g m/s. The reference's step halving "
      "(RK4 on the heading ODE; the fastest of %d extremals found from a 721-heading scan):"
      % (label, *r["start"], *r["goal"], r["speed_mps"], conv[-1]["extremals"]))
    p()
    p("| dt [s] | continuous optimum [s] | change from the previous dt [s] |")
    p("|---|---|---|")
    for k, c in enumerate(conv):
        ch = "" if k == 0 else "%.2e" % (c["time_s"] - conv[k - 1]["time_s"])
        p("| %g | %.6f | %s |" % (c["dt_s"], c["time_s"], ch))
    p()
    p("Its path is monotone in x: %s; its steepest |dy/dx| is %.2f (the lattices below allow 2)."
      % ("yes" if r["x_monotone"] else "no", r["max_abs_slope"]))
    p()
    p("| plane spacing dx [m] | lateral spacing dy [m] | window_lateral | headings | lattice "
      "optimum [s] | gap to the reference | delivered path [s] | its gap | shortest lattice "
      "path [s] |")
    p("|---|---|---|---|---|---|---|---|---|")
    rows = bench[name]["resolutions"]
    for row in rows:
        p("| %g | %.3g | %d | %d | %.3f | %+.2f %% | %.3f | %+.3f %% | %.1f |" % (
            row["dx_m"], row["dy_m"], row["window_lateral"], 2 * row["window_lateral"] + 1,
            row["fastest_s"], 100 * (row["fastest_s"] / T - 1), row["delivered_s"],
            100 * (row["delivered_s"] / T - 1), row["shortest_s"]))
    p()
    worst = max(r["delivered_s"] / T - 1 for r in rows)
    p("The delivered path (the request's refinement on the travel time, `refineOnCost`, of the "
      "lattice optimum) is within **%+.3f %%** of the reference on every lattice above (the "
      "issue asks 1 %%); never slower than its lattice path: %s."
      % (100 * worst, "yes" if all(r["delivered_s"] <= r["fastest_s"] for r in rows) else "NO"))
    p()

# 2. the uniform current
u = bench["uniform"]
worst = max(abs(r["lattice_s"] / r["zermelo_s"] - 1) for r in u)
straight = sum(r["straight"] for r in u)
p("**Uniform current**: %d cases (current at 0°, 36°, ..., 324° to the track, 0.2 .. 0.9 × V, "
  "V = 1 m/s, a 2 km crossing along a lattice row, window_lateral 2). The lattice optimum is "
  "the straight track in %d of %d cases, and its travel time is within **%.1e** relative of "
  "Zermelo's closed form (the issue asks 0.1 %%; the slowest case, 0.9 V dead against, takes "
  "%.0f s)." % (len(u), straight, len(u), worst, max(r["zermelo_s"] for r in u)))
p()
p("| current / V | " + " | ".join("%g°" % (36 * k) for k in range(10)) + " |")
p("|---|" + "---|" * 10)
for ratio in sorted({r["ratio"] for r in u}):
    rows = [r for r in u if abs(r["ratio"] - ratio) < 1e-9]
    rows.sort(key=lambda r: r["angle_deg"])
    p("| %.1f | " % ratio + " | ".join("%.1f" % r["lattice_s"] for r in rows) + " |")
p()
p("(lattice-optimum travel time [s]; each equals Zermelo's T to the last digit shown)")
p()
worstd = max(abs(r["delivered_s"] / r["zermelo_s"] - 1) for r in u)
p("The delivered path (refined on the travel time) is within **%.1e** relative of Zermelo's T "
  "in all %d cases." % (worstd, len(u)))
p()

# 3. the tidal strait
t = bench["tidal"]
c = t["curve"]
worst = max(x["fastest_s"] for x in c)
gain = [1 - x["fastest_s"] / x["shortest_s"] for x in c]
p("**Tidal strait** (Juan de Fuca, `data/e_juan_de_fuca_coast_179x106.asc`, clearance 20 m, "
  "31 levels, window 2 × 2): lattice nodes (%d, %d, %d) -> (%d, %d, %d), the shortest lattice "
  "path %.1f km; a current uniform in space along the start–goal line (axis (%.3f, %.3f)), "
  "amplitude 1.5 m/s, M2 period 44,712 s, mean 0; V = %g m/s. %d departures over one period: "
  "the best departure, %.0f s, takes **%.0f s** (%.2f h); the worst, %.0f s (%.2f h). The "
  "fastest path saves %.1f .. %.1f %% against the length-only plan's time at the same "
  "departure." % (*t["start"], *t["goal"], t["shortest_length_m"] / 1e3, *t["axis"],
                  t["speed_mps"], len(c), t["best_depart_s"], t["best_s"], t["best_s"] / 3600,
                  worst, worst / 3600, 100 * min(gain), 100 * max(gain)))
p()
fig, ax = plt.subplots(figsize=(8, 4))
d = np.array([x["depart_s"] for x in c]) / 3600
ax.plot(d, [x["fastest_s"] / 3600 for x in c], "o-", color="tab:red", ms=3,
        label="fastest lattice path (exact, per departure)")
ax.plot(d, [x["shortest_s"] / 3600 for x in c], "s-", color="tab:blue", ms=3,
        label="length-only plan (shortest lattice path)")
tt = np.linspace(0, 44712, 400)
ax2 = ax.twinx()
ax2.plot(tt / 3600, 1.5 * np.sin(2 * np.pi * tt / 44712), ":", color="0.5")
ax2.set_ylabel("tidal current along the track at departure [m/s]", color="0.4")
ax.set_xlabel("departure [h after the tide's zero crossing]")
ax.set_ylabel("travel time [h]")
ax.set_title("Juan de Fuca strait, %.0f km, V = %g m/s, tide 1.5 m/s (M2)"
             % (t["shortest_length_m"] / 1e3, t["speed_mps"]))
ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(img, "currents_departure.png"), dpi=110)
plt.close(fig)
p("![departure](img/currents_departure.png)")
p()

# 4. time saved
names = [("uniform", "uniform 0.5 V (-0.3, 0.4) m/s, oblique 2.0 × 0.67 km crossing, dx 25 m, "
          "dy 8.3 m, w 6"),
         ("vortex", "Rankine vortex (above), dx 25 m, dy 8.3 m, w 6"),
         ("gyre_steady", "steady double gyre (above), dx 25 m, dy 8.3 m, w 6"),
         ("gyre_unsteady", "unsteady double gyre (ε 0.25, period 3770 s), departure 0 s, "
          "dx 25 m, dy 8.3 m, w 6"),
         ("shelf_jet", "shelf jet, analytic (the CLI example's u = 0.8 exp(-((y - 5418 km) / "
          "4 km)²) m/s on a_flat_shelf, 11 levels), V 1.5 m/s"),
         ("tidal_strait", "tidal strait (above), the best departure")]
p("**Time saved** by the fastest lattice path against the shortest lattice path's travel time "
  "on the same lattice:")
p()
p("| fixture | shortest path [s] | fastest lattice path [s] | saved | delivered path [s] | "
  "saved | lengths shortest / fastest / delivered [m] |")
p("|---|---|---|---|---|---|---|")
for key, label in names:
    s = bench["saved"][key]
    p("| %s | %.1f | %.1f | %.1f %% | %.1f | %.1f %% | %.0f / %.0f / %.0f |" % (
        label, s["shortest_s"], s["fastest_s"], 100 * (1 - s["fastest_s"] / s["shortest_s"]),
        s["delivered_s"], 100 * (1 - s["delivered_s"] / s["shortest_s"]),
        s["shortest_length_m"], s["fastest_length_m"], s["delivered_length_m"]))
p()
rt = bench.get("route")
if rt and "delivered_s" in rt:
    p("**The route on the objective** (`bench_currents --route`; issue 21 item 3, test "
      "`RouteOnCost.TheRouteRidesTheVortexAndTheRequestDeliversItOverThePlaneLattice`): the flat "
      "shelf (%d nodes), a counter-clockwise Rankine vortex (R = 3 km, 1.2 m/s), V 1.5 m/s from "
      "4 km north of its centre to 4 km east of it. The plane lattice's exact time optimum "
      "%.1f s, refined on the time %.1f s; the 26-connected route on the time %.1f s (%d nodes "
      "expanded), refined %.1f s; the request delivers the %s's, %.1f s, %.1f %% under the plane "
      "lattice's refined optimum; it goes %.0f m back against the main axis (the shortest "
      "lattice path: %.1f s)." % (
          rt["nodes"], rt["lattice_optimum_s"], rt["lattice_refined_s"], rt["route_s"],
          rt["route_expanded"], rt["route_refined_s"], rt["planned_on"], rt["delivered_s"],
          100 * (1 - rt["delivered_s"] / rt["lattice_refined_s"]), rt["retreat_m"],
          rt["shortest_s"]))
    p()
sp = bench["speed"]
runs = "; ".join(
    "%d thread%s: %.2f s by length and %.2f s through the current, **%.2f ×** wall, %.2f × CPU "
    "(user + system)" % (r["threads"], "" if r["threads"] == 1 else "s", r["length_request_s"],
                         r["currents_request_s"], r["ratio"], r["cpu_ratio"])
    for r in sp["runs"])
r0 = sp["runs"][0]
p("**Speed** (`bench_currents --speed`, each request 3 times, the median): a request (algorithm "
  "optimal: the exact optimum and its refinement, and the route on the objective) on a %d-node "
  "lattice (a flat seabed, 1000 × 1000 nodes of 100 m, one level, %d edges) by length and "
  "through a steady current (the double gyre L = 50 km, U = 0.5 m/s in a GridCurrents sampled "
  "every 500 m): %s (the issue asks at most 2 ×: %s; the load average beside the command above "
  "says whether the machine was quiet). Through the current the exact optimum priced %d of the "
  "%d edges (%.1f %%) and the route's A\\* expanded %d nodes." % (
      sp["nodes"], r0["edges"], runs,
      "met" if all(r["ratio"] <= 2 for r in sp["runs"]) else "not met",
      r0["edges_priced"], r0["edges"], 100.0 * r0["edges_priced"] / r0["edges"],
      r0["route_expanded"]))
p()

# 5. pictures
def refpath(name):
    def f(ax):
        r = np.array(ref[name]["path"])
        ax.plot(r[:, 0], r[:, 1], "--", color="k", lw=1.2,
                label="continuous optimum (reference): %.1f s"
                % ref[name]["convergence"][-1]["time_s"])
    return f


sv = bench["saved"]
draw("uniform", sv["uniform"], "uniform current (-0.3, 0.4) m/s, V = 1 m/s")
draw("vortex", sv["vortex"], "Rankine vortex R 150 m, 0.7 m/s, V = 1 m/s", refpath("vortex"))
draw("gyre_steady", sv["gyre_steady"], "steady double gyre L 600 m, U 0.5 m/s, V = 1 m/s",
     refpath("gyre"))
draw("gyre_unsteady", sv["gyre_unsteady"],
     "unsteady double gyre (arrows at t = 0), departure 0 s, V = 1 m/s")
draw("shelf_jet", sv["shelf_jet"], "shelf jet 0.8 m/s, V = 1.5 m/s", km=True)


def strait(ax):
    path = os.path.join(root, "data", "e_juan_de_fuca_coast_179x106.asc")
    hdr = {}
    with open(path) as fh:
        for _ in range(6):
            k, v = fh.readline().split()
            hdr[k.lower()] = float(v)
    z = np.loadtxt(path, skiprows=6)[::-1]  # south first
    cell = hdr["cellsize"]
    x = (hdr["xllcorner"] + cell * (np.arange(z.shape[1]) + 0.5)) / 1e3
    y = (hdr["yllcorner"] + cell * (np.arange(z.shape[0]) + 0.5)) / 1e3
    land = np.where(z == hdr["nodata_value"], 0.5, np.where(z > 0, 1.0, 0.0))
    ax.pcolormesh(x, y, land, cmap="Greys", vmin=0, vmax=1.6, shading="auto")
    ax.set_xlim(x[100], x[-1])
    ax.set_ylim(y[0], y[45])


tc = dict(sv["tidal_strait"])
ax_ = np.array(bench["tidal"]["axis"])
tq = []
for i in range(0, 179, 8):
    for j in range(0, 46, 5):
        tq.append([(276700 + 1000 * (i + 0.5)), (5331800 + 1000 * (j + 0.5)), *(1.5 * ax_)])
tc["quiver"] = tq
draw("tidal_strait", tc, "Juan de Fuca, best departure %.0f s (arrows: peak flood; grey land, "
     "light grey no data)" % bench["tidal"]["best_depart_s"], strait, km=True)
p("Fastest (red) against shortest (blue) lattice path over the current (arrows), the delivered "
  "path (orange: the fastest lattice path refined on the travel time), with the continuous "
  "optimum (dashed) where the reference has one:")
p()
for n in ("uniform", "vortex", "gyre_steady", "gyre_unsteady", "shelf_jet", "tidal_strait"):
    p("![%s](img/currents_%s.png)" % (n, n))
    p()
print("\n".join(out))
