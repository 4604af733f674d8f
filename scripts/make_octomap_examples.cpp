// Writes the bundled example trees of data/ from the test fixtures (test/octomap_fixtures.hpp),
// so the README's OctoMap example plans on exactly the scene the tests check.
// Usage: iaco3d_make_octomap_examples OUTDIR   (scripts/make_octomap_examples.sh builds and runs
// it)
#include <iostream>
#include <string>

#include "iaco3d/octomap.hpp"
#include "octomap_fixtures.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " OUTDIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const iaco3d::fixtures::Scene scenes[] = {iaco3d::fixtures::gapAndOverhang()};
  for (const auto& s : scenes) {
    auto tree = iaco3d::fixtures::buildTree(s);
    const std::string path = dir + "/octomap_" + s.name + ".bt";
    if (!tree->writeBinary(path)) {
      std::cerr << "cannot write " << path << "\n";
      return 1;
    }
    std::cout << "wrote " << path << ": " << tree->size() << " nodes, " << tree->getNumLeafNodes()
              << " leaves, resolution " << tree->getResolution() << " m\n";
  }
  return 0;
}
