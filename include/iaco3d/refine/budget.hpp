// iaco3d — the time budget of a request (issue 23): time_limit_s bounds the whole request, and a
// share of it is reserved for the refinement of the best path so far, so that a request that
// runs out of time still delivers a refined path (not the lattice path under a refined label).
//
// Core header: standard library only.
#pragma once

#include "iaco3d/core/termination.hpp"

namespace iaco3d {

/// The share of time_limit_s reserved for the refinement: the search stages (graph build,
/// route, colonies) stop at (1 − kRefineShare)·time_limit_s, the refinement at time_limit_s.
constexpr double kRefineShare = 0.2;

/// The termination of the search stages: the request's own, with a deadline no later than
/// (1 − kRefineShare)·timeLimitS from now (inf: none).
inline Termination searchTermination(const Termination& request, double timeLimitS) {
  return request.within((1 - kRefineShare) * timeLimitS);
}

}  // namespace iaco3d
