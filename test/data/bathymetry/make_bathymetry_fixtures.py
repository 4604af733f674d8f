#!/usr/bin/env python3
"""Writes the small NetCDF bathymetry fixture of test/test_gdal.cpp (issue 23: a geographic
NetCDF, reprojected to UTM, plans starting at the requested point) with ncgen (Debian netcdf-bin)
from CDL text generated here, laid out as GEBCO distributes its grids: CF lat/lon axes in degrees
(lat ascending), an `elevation` variable in metres, positive up, and a CF `crs` grid mapping
(latitude_longitude on WGS 84: without one GDAL states no CRS and the reader refuses the file).

    python3 test/data/bathymetry/make_bathymetry_fixtures.py   # rewrites test/data/bathymetry/*.nc
"""
import math
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# 30 x 24 points, 1 arc minute apart, on the shelf off Vancouver Island (UTM zone 10N).
LON0, LAT0, STEP, NLON, NLAT = -125.98, 48.70, 1.0 / 60, 30, 24
LON = [LON0 + STEP * i for i in range(NLON)]
LAT = [LAT0 + STEP * j for j in range(NLAT)]


def elevation(lon, lat):
    """A shelf deepening to the west (-60 .. -140 m) with a round bank rising to -25 m."""
    shelf = -60 - 80 * (lon - LON[-1]) / (LON[0] - LON[-1])
    d2 = ((lon + 125.74) * math.cos(math.radians(48.9)) / 0.06) ** 2 + ((lat - 48.90) / 0.05) ** 2
    return shelf - (shelf + 25) * math.exp(-d2)


def main():
    rows = []
    for lat in LAT:
        rows.append(", ".join("%.2f" % elevation(lon, lat) for lon in LON))
    cdl = """netcdf lonlat_shelf {
dimensions:
  lat = %d ;
  lon = %d ;
variables:
  double lat(lat) ;
    lat:standard_name = "latitude" ;
    lat:long_name = "latitude" ;
    lat:units = "degrees_north" ;
    lat:axis = "Y" ;
  double lon(lon) ;
    lon:standard_name = "longitude" ;
    lon:long_name = "longitude" ;
    lon:units = "degrees_east" ;
    lon:axis = "X" ;
  float elevation(lat, lon) ;
    elevation:standard_name = "height_above_mean_sea_level" ;
    elevation:long_name = "Elevation relative to sea level" ;
    elevation:units = "m" ;
    elevation:_FillValue = -32767.f ;
    elevation:grid_mapping = "crs" ;
  int crs ;
    crs:grid_mapping_name = "latitude_longitude" ;
    crs:longitude_of_prime_meridian = 0.0 ;
    crs:semi_major_axis = 6378137.0 ;
    crs:inverse_flattening = 298.257223563 ;
    crs:epsg_code = "EPSG:4326" ;
// global attributes:
  :Conventions = "CF-1.6" ;
  :title = "iaco3d test fixture: a lon/lat shelf with a bank, GEBCO layout" ;
data:
 crs = 0 ;
 lat = %s ;
 lon = %s ;
 elevation =
  %s ;
}
""" % (NLAT, NLON, ", ".join("%.10f" % v for v in LAT), ", ".join("%.10f" % v for v in LON),
       ",\n  ".join(rows))
    with tempfile.NamedTemporaryFile("w", suffix=".cdl", delete=False) as f:
        f.write(cdl)
        src = f.name
    try:
        subprocess.run(["ncgen", "-k", "classic", "-o", os.path.join(HERE, "lonlat_shelf.nc"), src],
                       check=True)
    finally:
        os.unlink(src)


if __name__ == "__main__":
    main()
