// libFuzzer harness: the OctoMap reader and its pre-validator (include/iaco3d/maps/octomap.hpp,
// readOcTree / detail::checkOctreeFile), then the map built from the tree it accepts.
// Inputs that start like a binary tree are written as .bt, everything else as .ot.
#include <cstring>

#include "fuzz_common.hpp"
#include "iaco3d/maps/octomap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace iaco3d;
  static const char kBinary[] = "# Octomap OcTree binary file";
  const bool binary =
      size >= sizeof kBinary - 1 && std::memcmp(data, kBinary, sizeof kBinary - 1) == 0;
  const std::string path = fuzz::writeInput(data, size, binary ? ".bt" : ".ot");
  std::shared_ptr<octomap::OcTree> tree;
  if (!fuzz::cleanly([&] { tree = readOcTree(path); })) return 0;
  fuzz::check(tree != nullptr, "readOcTree returned no tree without throwing");
  fuzz::cleanly([&] {
    const OctomapMap map(tree);
    const Box3 b = map.bounds();
    const Vec3 c = 0.5 * (b.min + b.max);
    fuzz::check(map.isFree(c) == map.whyNotFree(c).empty(), "isFree and whyNotFree disagree");
    if (map.isSegmentFree(b.min, b.max))
      fuzz::check(map.isFree(b.min) && map.isFree(b.max), "free segment, blocked end");
    const LatticeGeometry g = map.defaultGeometry(2000);
    g.validate();
    const Lattice lattice = map.lattice(g);
    fuzz::check(lattice.shape().prod() == g.size(), "lattice shape differs from its geometry");
  });
  return 0;
}
