// Writes the bundled example trees of data/ from the test fixtures (test/octomap_fixtures.hpp),
// so the README's OctoMap example plans on exactly a scene the tests check. Beside each .bt it
// writes the tree's leaves as JSON (centre, size, occupied) for scripts/plot_octomap.py.
// Usage: iaco3d_make_octomap_examples OUTDIR   (scripts/make_octomap_examples.sh runs it)
#include <cstdio>
#include <iostream>
#include <string>

#include "iaco3d/maps/octomap.hpp"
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
    const std::string leaves = dir + "/octomap_" + s.name + ".leaves.json";
    std::FILE* f = std::fopen(leaves.c_str(), "w");
    if (!f) {
      std::cerr << "cannot write " << leaves << "\n";
      return 1;
    }
    std::fprintf(f, "{\"resolution\": %g, \"leaves\": [\n", tree->getResolution());
    bool first = true;
    for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
      std::fprintf(f, "%s[%g, %g, %g, %g, %d]", first ? "" : ",\n", it.getX(), it.getY(), it.getZ(),
                   it.getSize(), tree->isNodeOccupied(*it) ? 1 : 0);
      first = false;
    }
    std::fprintf(f, "\n]}\n");
    std::fclose(f);
    std::cout << "wrote " << path << " (" << tree->size() << " nodes, " << tree->getNumLeafNodes()
              << " leaves, resolution " << tree->getResolution() << " m) and " << leaves << "\n";
  }
  return 0;
}
