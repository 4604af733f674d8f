// iaco3d — the flags the OMPL comparison benchmarks share (peers_ompl, peers_topology,
// peers_sides): --seeds N and --budget S, each with its own extra flags.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace iaco3d::bench {

/// Reads --seeds N and --budget S from the FLAG VALUE pairs of argv; any other flag goes to
/// `extra(flag, value)`, which returns false for a flag it does not know. Returns false then.
template <class Extra>
bool parsePeerFlags(int argc, char** argv, int& seeds, double& budget, Extra&& extra) {
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--seeds")
      seeds = std::atoi(argv[a + 1]);
    else if (k == "--budget")
      budget = std::atof(argv[a + 1]);
    else if (!extra(k, argv[a + 1]))
      return false;
  }
  return true;
}

/// False (and a message naming `program`) when seeds < 1 or the budget is not positive.
inline bool peerFlagsValid(const char* program, int seeds, double budget) {
  if (seeds >= 1 && budget > 0) return true;
  std::fprintf(stderr, "%s: --seeds must be >= 1 and --budget > 0\n", program);
  return false;
}

}  // namespace iaco3d::bench
