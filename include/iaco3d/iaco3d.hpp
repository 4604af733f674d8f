// iaco3d — umbrella header of the ROS-free, Eigen-only core (the OctoMap adapter,
// iaco3d/maps/octomap.hpp, is included separately).
#pragma once

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/maps/bathymetry.hpp"
#include "iaco3d/maps/obstacle_map.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/planners/plan.hpp"
#include "iaco3d/planners/presets.hpp"
#include "iaco3d/planners/registry.hpp"
#include "iaco3d/planners/route_planner.hpp"
#include "iaco3d/refine/refine.hpp"
#include "iaco3d/refine/validate.hpp"
#include "iaco3d/request.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/lattice.hpp"
#include "iaco3d/search/safety.hpp"
