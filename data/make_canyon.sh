#!/usr/bin/env bash
# Cuts the held-out canyon grid f_juan_de_fuca_canyon_312x291.asc (issue 22) out of matplotlib's
# topobathy.npz with make_coast.py: the continental shelf off the mouth of the Strait of Juan de
# Fuca and the head of the Juan de Fuca canyon, lon -125.32 .. -124.9102, lat 48.12 .. 48.3895,
# 100 m cells (312 x 291). Needs Debian's python3-matplotlib, python3-scipy, python3-pyproj.
# usage: data/make_canyon.sh [OUT.asc]
set -euo pipefail
cd "$(dirname "$0")"
/usr/bin/python3 make_coast.py "${1:-f_juan_de_fuca_canyon_312x291.asc}" -125.32 48.12 -124.9102 48.3895 100
