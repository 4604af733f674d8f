#!/usr/bin/env python3
"""Writes the small NetCDF currents fixtures of test/test_currents_netcdf.cpp (issue 21) with ncgen
(Debian netcdf-bin) from CDL text generated here; the values are the formulas the tests check.

    python3 test/data/currents/make_currents_fixtures.py   # rewrites test/data/currents/*.nc
"""
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def values(xs):
    return ", ".join(repr(float(x)) if not isinstance(x, str) else x for x in xs)


def write(name, cdl):
    with tempfile.NamedTemporaryFile("w", suffix=".cdl", delete=False) as f:
        f.write(cdl)
        src = f.name
    try:
        subprocess.run(["ncgen", "-k", "classic", "-o", os.path.join(HERE, name), src], check=True)
    finally:
        os.unlink(src)


# --- projected metres: (time, depth, y, x), y decreasing, depth positive down, v packed in cm/s ---
X = [0.0, 100.0, 200.0, 300.0]
Y = [200.0, 100.0, 0.0]  # decreasing: the reader reverses it
D = [0.0, 50.0]
T = [0.0, 2.0]  # hours since 2024-03-01 06:00:00


def u_proj(x, y, d, t):  # m/s
    return 0.1 + 1e-3 * x - 2e-3 * d + 0.05 * t


def v_proj(x, y, d, t):  # m/s (stored in cm/s, packed: value = raw * 0.5)
    return -0.2 + 1e-3 * y


u = []
v = []
for t in T:
    for d in D:
        for y in Y:
            for x in X:
                u.append(u_proj(x, y, d, t))
                v.append(round(v_proj(x, y, d, t) * 100 / 0.5))
u[5] = "_"  # one fill value: (t 0, depth 0, y 100, x 100)
write("projected_xy.nc", f"""netcdf projected_xy {{
dimensions: time = {len(T)}; depth = {len(D)}; y = {len(Y)}; x = {len(X)};
variables:
  double time(time); time:units = "hours since 2024-03-01 06:00:00"; time:calendar = "standard";
  double depth(depth); depth:units = "m"; depth:positive = "down"; depth:standard_name = "depth";
  double y(y); y:units = "m"; y:standard_name = "projection_y_coordinate";
  double x(x); x:units = "m"; x:standard_name = "projection_x_coordinate";
  int crs; crs:grid_mapping_name = "transverse_mercator"; crs:epsg_code = "EPSG:32610";
  float east(time, depth, y, x); east:standard_name = "eastward_sea_water_velocity";
    east:units = "m s-1"; east:_FillValue = -999.f; east:grid_mapping = "crs";
  short north(time, depth, y, x); north:standard_name = "northward_sea_water_velocity";
    north:units = "cm/s"; north:scale_factor = 0.5; north:_FillValue = -32767s;
data:
  time = {values(T)}; depth = {values(D)}; y = {values(Y)}; x = {values(X)}; crs = 0;
  east = {values(u)};
  north = {", ".join(str(int(a)) for a in v)};
}}
""")

# --- lon/lat (CMEMS names uo/vo), dimensions declared (longitude, latitude): a uniform 0.5 m/s
# eastward current near the Strait of Juan de Fuca ---
LON = [-124.2 + 0.02 * i for i in range(6)]
LAT = [48.2 + 0.02 * j for j in range(5)]
n = len(LON) * len(LAT)
write("lonlat_cmems.nc", f"""netcdf lonlat_cmems {{
dimensions: longitude = {len(LON)}; latitude = {len(LAT)};
variables:
  float longitude(longitude); longitude:units = "degrees_east"; longitude:standard_name = "longitude";
  float latitude(latitude); latitude:units = "degrees_north"; latitude:standard_name = "latitude";
  float uo(longitude, latitude); uo:units = "m s-1";
  float vo(longitude, latitude); vo:units = "m s-1";
data:
  longitude = {values(LON)}; latitude = {values(LAT)};
  uo = {values([0.5] * n)};
  vo = {values([0.0] * n)};
}}
""")

# --- HYCOM names, dimensions in reverse order (x, y, depth, time), an elevation axis positive up,
# time in days; w present ---
HX = [1000.0, 1500.0, 2000.0]
HY = [0.0, 500.0]
HZ = [-40.0, -10.0]  # positive up
HT = [0.0, 0.25]  # days
hu, hv, hw = [], [], []
for x in HX:
    for y in HY:
        for z in HZ:
            for t in HT:
                hu.append(0.3 + 0.01 * z)
                hv.append(0.001 * (x - 1000) + t)
                hw.append(0.001)
write("hycom_reversed.nc", f"""netcdf hycom_reversed {{
dimensions: X = {len(HX)}; Y = {len(HY)}; Depth = {len(HZ)}; MT = {len(HT)};
variables:
  double X(X); X:units = "m"; X:axis = "X";
  double Y(Y); Y:units = "m"; Y:axis = "Y";
  double Depth(Depth); Depth:units = "m"; Depth:positive = "up"; Depth:axis = "Z";
  double MT(MT); MT:units = "days since 2000-01-01"; MT:axis = "T";
  double water_u(X, Y, Depth, MT); water_u:units = "m/s";
  double water_v(X, Y, Depth, MT); water_v:units = "m/s";
  double water_w(X, Y, Depth, MT); water_w:units = "m/s";
data:
  X = {values(HX)}; Y = {values(HY)}; Depth = {values(HZ)}; MT = {values(HT)};
  water_u = {values(hu)}; water_v = {values(hv)}; water_w = {values(hw)};
}}
""")


# --- the named errors: each a minimal 2 x 2 file with one fault ---
def bad(name, header, data, time_units="seconds since 2020-01-01", times="0, 60"):
    write(name, f"""netcdf {name[:-3]} {{
dimensions: y = 2; x = 2; time = 2;
variables:
  double x(x); x:units = "m"; double y(y); y:units = "m";
  double time(time); time:units = "{time_units}";
{header}
data:
  x = 0, 10; y = 0, 10; time = {times};
{data}
}}
""")


good_u = 'float u(time, y, x); u:units = "m/s";'
good_v = 'float v(time, y, x); v:units = "m/s";'
eight = ", ".join(["0.1"] * 8)
bad("bad_no_velocity.nc", 'float temperature(time, y, x); temperature:units = "K";',
    f"temperature = {eight};")
bad("bad_mismatched.nc", good_u + ' float v(time, x, y); v:units = "m/s";',
    f"u = {eight}; v = {eight};")
bad("bad_nan.nc", 'float u(time, y, x); u:units = "m/s"; u:_FillValue = 1e20f;' + good_v,
    f"u = 0.1, NaN, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1; v = {eight};")
bad("bad_units.nc", 'float u(time, y, x); u:units = "knots";' + good_v,
    f"u = {eight}; v = {eight};")
bad("bad_time.nc", good_u + " " + good_v, f"u = {eight}; v = {eight};",
    time_units="months since 2020-01-01")
bad("bad_time_order.nc", good_u + " " + good_v, f"u = {eight}; v = {eight};",
    time_units="hours since 2020-01-01", times="5, 5")

# --- an eastward jet over the bundled shelf grid (data/a_flat_shelf_21x21.asc, metres, no CRS):
# u = 0.8 exp(-((y - 5418000) / 4000)^2) m/s, steady and depth-averaged, for the CLI test ---
import math  # noqa: E402

SX = [270000.0 + 2500.0 * i for i in range(21)]
SY = [5390000.0 + 2500.0 * j for j in range(21)]
su = [0.8 * math.exp(-(((y - 5418000.0) / 4000.0) ** 2)) for y in SY for x in SX]
write("shelf_jet.nc", f"""netcdf shelf_jet {{
dimensions: y = {len(SY)}; x = {len(SX)};
variables:
  double y(y); y:units = "m"; y:standard_name = "projection_y_coordinate";
  double x(x); x:units = "m"; x:standard_name = "projection_x_coordinate";
  float u(y, x); u:units = "m/s"; u:standard_name = "eastward_sea_water_velocity";
  float v(y, x); v:units = "m/s"; v:standard_name = "northward_sea_water_velocity";
data:
  y = {values(SY)}; x = {values(SX)};
  u = {values(su)};
  v = {values([0.0] * len(su))};
}}
""")

# --- a tidal current across the shelf's track (northward), uniform in space: v = 4 sin(2π t / P)
# m/s, P the M2 period 44,712 s: around each peak no lattice edge can be held by a 1.5 m/s vehicle
# (waiting, vehicle.max_wait_s); sampled every 1800 s over a day from 2020-01-01T00:00:00Z ---
TT = [1800.0 * k for k in range(49)]
TX = [270000.0, 320000.0]
TY = [5390000.0, 5440000.0]
tv = [4.0 * math.sin(2 * math.pi * t / 44712.0) for t in TT for y in TY for x in TX]
write("shelf_tide.nc", f"""netcdf shelf_tide {{
dimensions: time = {len(TT)}; y = {len(TY)}; x = {len(TX)};
variables:
  double time(time); time:units = "seconds since 2020-01-01 00:00:00"; time:calendar = "standard";
  double y(y); y:units = "m"; y:standard_name = "projection_y_coordinate";
  double x(x); x:units = "m"; x:standard_name = "projection_x_coordinate";
  float u(time, y, x); u:units = "m/s"; u:standard_name = "eastward_sea_water_velocity";
  float v(time, y, x); v:units = "m/s"; v:standard_name = "northward_sea_water_velocity";
data:
  time = {values(TT)}; y = {values(TY)}; x = {values(TX)};
  u = {values([0.0] * len(tv))};
  v = {values(tv)};
}}
""")
