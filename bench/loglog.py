"""Least-squares fits of log(value) against log(nodes): the growth exponents of the scale reports
(bench/scale_report.py, bench/octoscale_report.py)."""
import math


def fit(rows, key):
    """(intercept, slope) of ln(row[key]) against ln(row["nodes"]) over the rows with row[key] > 0,
    or None with fewer than 2 of them."""
    pts = [(math.log(r["nodes"]), math.log(r[key])) for r in rows if r[key] > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    b = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
    return my - b * mx, b


def slope(rows, key):
    """The growth exponent of row[key] with the nodes (nan with fewer than 2 rows)."""
    f = fit(rows, key)
    return f[1] if f else float("nan")
