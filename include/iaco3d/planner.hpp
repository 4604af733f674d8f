// iaco3d — the planners' one entry point, by its old name: see iaco3d/planners/plan.hpp
// (Algorithm, PlannerOptions, plan(), snapToLattice).
#pragma once

#include "iaco3d/planners/plan.hpp"
