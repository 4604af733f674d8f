// iaco3d — umbrella header of the ROS-free, Eigen-only core (the OctoMap adapter,
// iaco3d/octomap.hpp, is included separately).
#pragma once

#include "iaco3d/bathymetry.hpp"
#include "iaco3d/colony.hpp"
#include "iaco3d/graph.hpp"
#include "iaco3d/lattice.hpp"
#include "iaco3d/obstacle_map.hpp"
#include "iaco3d/optimal.hpp"
#include "iaco3d/options.hpp"
#include "iaco3d/planner.hpp"
#include "iaco3d/presets.hpp"
#include "iaco3d/refine.hpp"
#include "iaco3d/result.hpp"
#include "iaco3d/safety.hpp"
#include "iaco3d/types.hpp"
