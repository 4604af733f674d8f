# The planner's current map: latched on ~map_bounds, republished on every map change (start-up,
# ~load_map). Positions in header.frame_id, the local output frame (~frame_id, REP 105).
Header header                 # stamp: when this map came into use
string map_file               # the file it was loaded from
string source                 # "bathymetry" or "octomap" (src/map_sources.hpp)
geometry_msgs/Point min       # lower corner of the box the lattice nodes span, +- half a spacing [m]
geometry_msgs/Point max       # upper corner of that box [m]
uint32[3] shape               # lattice nodes along x, y, z
float64[3] spacing            # lattice spacing along x, y, z [m]
uint64 feasible_nodes         # lattice nodes in free water (before any ~cloud_in obstacle)
