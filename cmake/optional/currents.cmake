# Ocean-current files (issue 21): CF NetCDF through libnetcdf (Debian libnetcdf-dev), lon/lat grids
# put into a metric CRS through GDAL when it is found. Without libnetcdf the reader says so.
find_package(netCDF QUIET CONFIG)
add_library(iaco3d_currents STATIC src/currents_netcdf.cpp)
target_link_libraries(iaco3d_currents PUBLIC iaco3d_core)
target_include_directories(iaco3d_currents PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
set_target_properties(iaco3d_currents PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(iaco3d_currents PRIVATE -Wall -Wextra)
if(netCDF_FOUND AND TARGET netCDF::netcdf)
  set(IACO3D_HAVE_NETCDF ON)
  target_compile_definitions(iaco3d_currents PRIVATE IACO3D_HAVE_NETCDF)
  target_link_libraries(iaco3d_currents PRIVATE netCDF::netcdf)
  message(STATUS "iaco3d: netCDF ${netCDF_VERSION} found: NetCDF currents enabled")
else()
  set(IACO3D_HAVE_NETCDF OFF)
  message(STATUS "iaco3d: netCDF not found: NetCDF currents disabled")
endif()
if(GDAL_FOUND)
  target_compile_definitions(iaco3d_currents PRIVATE IACO3D_HAVE_GDAL)
  target_link_libraries(iaco3d_currents PRIVATE GDAL::GDAL)
endif()
# The CLI's --currents (src/currents_cli.hpp).
target_link_libraries(iaco3d_plan PRIVATE iaco3d_currents nlohmann_json::nlohmann_json)
