# GeoTIFF / NetCDF reading through GDAL (only when GDAL was found).
if(GDAL_FOUND)
  iaco3d_add_test(iaco3d_gdal_tests SOURCES test_gdal.cpp LIBS iaco3d_io GDAL::GDAL)
endif()
