#!/usr/bin/env python3
"""Independent reference for issue 21 (shares no code with the planner: NumPy only).

The continuous time-optimal travel time between two points in a steady 2-D current, by shooting
on Zermelo's navigation formula: with the vehicle's heading theta through the water at speed V,

    x' = u + V cos(theta),   y' = v + V sin(theta),
    theta' = sin^2(theta) v_x + sin(theta) cos(theta) (u_x - v_y) - cos^2(theta) u_y,

integrated by classical RK4 at a fixed step dt. Every initial heading of a 721-heading scan is
integrated until the trajectory's first closest approach to the goal; the last step ends exactly
there (Newton on the step length), so the time is RK4-accurate. Where the signed miss (the goal's
side of the track) changes sign between neighbouring headings, the Illinois method closes the
bracket; an extremal is accepted when it misses the goal by less than 1e-6 of the straight
distance, and the reference is the fastest accepted one. Its convergence is shown by halving dt.

Fields (docs/currents.md): Rankine vortex centre (700, 300) m, R = 150 m, peak 0.7 m/s, counter-
clockwise, start (0, 300), goal (1400, 300); steady double gyre (Shadden et al. 2005) L = 600 m,
U = 0.5 m/s on [0, 1200] x [0, 600], start (100, 300), goal (1100, 300). V = 1 m/s.

Usage: currents_reference.py OUT.json
"""
import json
import math
import sys

import numpy as np

V = 1.0


def vortex(p):
    """(u, v, u_x, u_y, v_x, v_y) of the Rankine vortex at p (arrays)."""
    U, R = 0.7, 150.0
    x, y = p[0] - 700.0, p[1] - 300.0
    r2 = x * x + y * y
    inside = r2 <= R * R
    r2s = np.where(r2 == 0, 1.0, r2)
    k = U * R / r2s
    u = np.where(inside, -U * y / R, -k * y)
    v = np.where(inside, U * x / R, k * x)
    r4 = r2s * r2s
    ux = np.where(inside, 0.0, U * R * 2 * x * y / r4)
    uy = np.where(inside, -U / R, -U * R * (x * x - y * y) / r4)
    vx = np.where(inside, U / R, U * R * (y * y - x * x) / r4)
    vy = -ux
    return u, v, ux, uy, vx, vy


def gyre(p):
    """The steady double gyre: u = -U sin(pi x/L) cos(pi y/L), v = U cos(pi x/L) sin(pi y/L)."""
    U, L = 0.5, 600.0
    a, b = math.pi * p[0] / L, math.pi * p[1] / L
    sa, ca, sb, cb = np.sin(a), np.cos(a), np.sin(b), np.cos(b)
    k = U * math.pi / L
    return -U * sa * cb, U * ca * sb, -k * ca * cb, k * sa * sb, -k * sa * sb, k * ca * cb


def rhs(field, s):
    u, v, ux, uy, vx, vy = field(s[:2])
    th = s[2]
    st, ct = np.sin(th), np.cos(th)
    return np.array([u + V * ct, v + V * st, st * st * vx + st * ct * (ux - vy) - ct * ct * uy])


def rk4(field, s, h):
    k1 = rhs(field, s)
    k2 = rhs(field, s + 0.5 * h * k1)
    k3 = rhs(field, s + 0.5 * h * k2)
    k4 = rhs(field, s + h * k3)
    return s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def shoot(field, start, goal, theta0, dt, tmax):
    """Integrates the headings theta0 (array) together up to each trajectory's first closest
    approach to the goal; returns its signed miss (the goal's side of the track: + left) and time.
    The approach lies within the two steps around the first step whose distance stops falling;
    the last step there is solved for by Newton on (p(h) - g) . p'(h) = 0."""
    n = theta0.size
    s = np.vstack([np.full(n, start[0]), np.full(n, start[1]), theta0.astype(float)])
    g = np.array(goal, float)[:, None]
    sp = s.copy()  # the state one step before
    tp = np.zeros(n)
    alive = np.ones(n, bool)
    t = 0.0
    d = np.hypot(*(s[:2] - g))
    while t < tmax and alive.any():
        s1 = rk4(field, s, dt)
        d1 = np.hypot(*(s1[:2] - g))
        turn = alive & (d1 >= d)
        alive &= ~turn
        keep = alive[None, :]
        sp = np.where(keep, s, sp)
        tp = np.where(alive, t, tp)
        s = np.where(keep, s1, s)
        d = np.where(alive, d1, d)
        t += dt
    # Newton from the state before the turning step, h in [0, 2 dt]
    h = np.full(n, dt)
    for _ in range(40):
        sh = rk4(field, sp, h)
        f = rhs(field, sh)
        rel = sh[:2] - g
        gval = (rel * f[:2]).sum(0)
        step = -gval / (f[:2] ** 2).sum(0)
        h = np.clip(h + step, 0.0, 2 * dt)
        if np.all(np.abs(step) < 1e-12 * dt):
            break
    sh = rk4(field, sp, h)
    f = rhs(field, sh)
    rel = sh[:2] - g
    signed = (f[0] * rel[1] - f[1] * rel[0]) / np.hypot(f[0], f[1])
    T = tp + h
    bad = alive | (T <= 0)
    signed[bad] = np.nan
    return signed, T


def trajectory(field, start, theta0, dt, T):
    s = np.array([start[0], start[1], theta0], float)[:, None]
    pts = [s[:2, 0].copy()]
    t = 0.0
    while t + dt < T:
        s = rk4(field, s, dt)
        t += dt
        pts.append(s[:2, 0].copy())
    s = rk4(field, s, T - t)
    pts.append(s[:2, 0].copy())
    return np.array(pts)


def reference(field, start, goal, dt, tmax, scan=721):
    """Every extremal from start through goal: brackets of the signed miss over a heading scan,
    each closed by the Illinois method (all together); returns (time, theta0, |miss|) by time."""
    dist = math.dist(start, goal)
    th = np.linspace(-math.pi, math.pi, scan)
    m, _ = shoot(field, start, goal, th, dt, tmax)
    ok = np.isfinite(m[:-1]) & np.isfinite(m[1:]) & (np.sign(m[:-1]) != np.sign(m[1:]))
    ok &= np.maximum(abs(m[:-1]), abs(m[1:])) < 0.2 * dist  # not a jump between branches
    i = np.nonzero(ok)[0]
    a, b, fa, fb = th[i], th[i + 1], m[i], m[i + 1]
    side = np.zeros(i.size)
    for _ in range(100):
        c = (a * fb - b * fa) / (fb - fa)
        fc, _ = shoot(field, start, goal, c, dt, tmax)
        left = np.sign(fc) == np.sign(fa)
        a, fa, b, fb = np.where(left, c, a), np.where(left, fc, fa), \
            np.where(left, b, c), np.where(left, fb, fc)
        fb = np.where(left & (side == 1), fb / 2, fb)  # Illinois: halve the stale end
        fa = np.where(~left & (side == -1), fa / 2, fa)
        side = np.where(left, 1, -1)
        if np.all(np.abs(fc) < 1e-9 * dist):
            break
    fc, T = shoot(field, start, goal, c, dt, tmax)
    found = [(float(T[k]), float(c[k]), float(abs(fc[k]))) for k in range(c.size)
             if abs(fc[k]) < 1e-6 * dist]
    found.sort()
    return found


def main():
    out = {}
    cases = {
        "vortex": (vortex, (0.0, 300.0), (1400.0, 300.0)),
        "gyre": (gyre, (100.0, 300.0), (1100.0, 300.0)),
    }
    for name, (field, start, goal) in cases.items():
        tmax = 3 * math.dist(start, goal) / V
        rows = []
        for dt in (8.0, 4.0, 2.0, 1.0, 0.5):
            ext = reference(field, start, goal, dt, tmax)
            rows.append({"dt_s": dt, "time_s": ext[0][0], "theta0_rad": ext[0][1],
                         "miss_m": ext[0][2], "extremals": len(ext),
                         "others_s": [e[0] for e in ext[1:]]})
            print(name, rows[-1], file=sys.stderr)
        best = rows[-1]
        path = trajectory(field, start, best["theta0_rad"], best["dt_s"], best["time_s"])
        dx = np.diff(path[:, 0])
        slope = np.abs(np.diff(path[:, 1]) / np.where(dx == 0, np.nan, dx))
        out[name] = {"start": start, "goal": goal, "speed_mps": V, "convergence": rows,
                     "path": path[:: max(1, len(path) // 400)].tolist() + [path[-1].tolist()],
                     "x_monotone": bool((dx > 0).all()),
                     "max_abs_slope": float(np.nanmax(slope))}
    with open(sys.argv[1], "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
