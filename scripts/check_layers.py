#!/usr/bin/env python3
"""The layers of include/iaco3d hold: no header includes one of a higher layer (nor ROS).

    core (0) < search (1) < maps (2) < planners, refine (3) < request.hpp, planner.hpp (4)
    < iaco3d.hpp (5, the umbrella)

search is templated on the map concept (IsMap, search/lattice.hpp) and includes no map; maps
build search's Lattice (OctomapMap::lattice, latticeOf), so they sit above it. planners and
refine share a layer (the refined fitness refines ant paths; the refinement plans nothing).

usage: scripts/check_layers.py [include_dir]     exit 1 and one line per back-include when the
                                                 layers do not hold
       scripts/check_layers.py --graph [dir]     the folder-level include graph (mermaid)
"""
import pathlib
import re
import sys

LAYERS = {"core": 0, "search": 1, "maps": 2, "planners": 3, "refine": 3}
TOP = {"request.hpp": 4, "planner.hpp": 4, "iaco3d.hpp": 5}
INCLUDE = re.compile(r'^\s*#\s*include\s+"iaco3d/([^"]+)"', re.M)
# The core is ROS-free: no header includes ROS (roscpp, messages, tf2).
ROS = re.compile(r'^\s*#\s*include\s+[<"]((?:ros|tf2\w*|\w+_msgs)/[^>"]+)[>"]', re.M)


def unit(rel):
    """The layer unit of a header path relative to include/iaco3d: its folder or top-level name."""
    parts = rel.split("/")
    return parts[0] if len(parts) > 1 else parts[0]


def layer(rel):
    u = unit(rel)
    if u in LAYERS:
        return LAYERS[u]
    if u in TOP:
        return TOP[u]
    raise SystemExit(f"check_layers.py: {rel} is in no layer: add its folder to LAYERS or TOP")


def includes(root):
    for h in sorted(root.rglob("*.hpp")):
        rel = h.relative_to(root).as_posix()
        for target in INCLUDE.findall(h.read_text()):
            yield rel, target


def main(argv):
    graph = "--graph" in argv
    args = [a for a in argv if a != "--graph"]
    root = pathlib.Path(args[0] if args else pathlib.Path(__file__).parent.parent / "include") / "iaco3d"
    if graph:
        edges = sorted({(unit(a), unit(b)) for a, b in includes(root) if unit(a) != unit(b)})
        print("graph BT")
        for a, b in edges:
            print(f"  {a.replace('.hpp', '_hpp')}[{a}] --> {b.replace('.hpp', '_hpp')}[{b}]")
        return 0
    bad = [(a, b) for a, b in includes(root) if layer(b) > layer(a)]
    ros = [(h.relative_to(root).as_posix(), r) for h in sorted(root.rglob("*.hpp"))
           for r in ROS.findall(h.read_text())]
    for a, r in ros:
        print(f"ROS in the core: iaco3d/{a} includes {r}")
    for a, b in bad:
        print(f"layer violation: iaco3d/{a} (layer {layer(a)}, {unit(a)}) includes "
              f"iaco3d/{b} (layer {layer(b)}, {unit(b)}), a higher layer")
    if not bad and not ros:
        print(f"layers hold: {sum(1 for _ in includes(root))} includes checked")
    return 1 if bad or ros else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
