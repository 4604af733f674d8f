// iaco3d ROS front end — an octomap_msgs/Octomap message as the map (see octomap_message.hpp).
#include "octomap_message.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "iaco3d/maps/octomap.hpp"

namespace iaco3d::ros1 {

namespace {
/// Walks the node data of a tree without building anything (depth 0 is the root).
class NodeWalk {
 public:
  NodeWalk(const std::vector<std::int8_t>& data, bool binary, const std::string& what)
      : p_(reinterpret_cast<const unsigned char*>(data.data())),
        end_(p_ + data.size()),
        binary_(binary),
        what_(what) {}

  long long run() {
    node(0);
    if (p_ != end_)
      throw fail(detail::str((long long)(end_ - p_)) + " bytes follow the tree's last node");
    return nodes_;
  }

 private:
  MapError fail(const std::string& why) const {
    return MapError(what_ + ": " + why + " (damaged data)");
  }
  const unsigned char* take(std::size_t n) {
    if (std::size_t(end_ - p_) < n) throw fail("truncated node data");
    const unsigned char* q = p_;
    p_ += n;
    return q;
  }
  void count(long long n) {
    nodes_ += n;
    if (nodes_ > kMaxOctomapNodes)
      throw MapError(what_ + ": the tree has more than " + detail::str(kMaxOctomapNodes) +
                     " nodes, more than a map message may hold");
  }
  void node(int depth) {
    count(1);
    unsigned children = 0;  // bit i: child i is a node whose data follows
    if (binary_) {
      const unsigned char* c = take(2);
      for (int i = 0; i < 8; ++i) {
        const unsigned bits = (c[i / 4] >> (2 * (i % 4))) & 3u;
        if (bits == 3)
          children |= 1u << i;
        else if (bits != 0)
          count(1);  // a free or occupied leaf
      }
      if (children && depth + 1 >= OctomapMap::kDepth)
        throw fail("an inner node lies at depth 16, below the finest level");
    } else {
      float value;
      std::memcpy(&value, take(sizeof value), sizeof value);
      if (!std::isfinite(value)) throw fail("a node has a non-finite occupancy value");
      children = *take(1);
      if (children && depth >= OctomapMap::kDepth)
        throw fail("a node lies deeper than the 16 levels of an OcTree");
    }
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) node(depth + 1);
  }

  const unsigned char* p_;
  const unsigned char* end_;
  bool binary_;
  const std::string& what_;
  long long nodes_ = 0;
};
}  // namespace

long long checkOctomapMessage(const octomap_msgs::Octomap& msg, const std::string& what) {
  if (msg.id != "OcTree")
    throw MapError(what + ": holds a tree of type '" + detail::printable(msg.id) +
                   "'; iaco3d reads OcTree (occupancy) trees only");
  if (!(msg.resolution > 0) || !std::isfinite(msg.resolution))
    throw MapError(what + ": resolution " + detail::str(msg.resolution) +
                   " must be a finite number > 0 m");
  if (msg.data.empty())
    throw MapError(what + ": the tree is empty (no data): it holds no free or occupied voxel");
  if (msg.data.size() > kMaxOctomapBytes)
    throw MapError(what + ": " + detail::str((long long)msg.data.size()) +
                   " bytes of data; at most " + detail::str((long long)kMaxOctomapBytes) +
                   " are allowed");
  return NodeWalk(msg.data, msg.binary, what).run();
}

BaseMap octomapMessageToMap(const Config& c, const octomap_msgs::Octomap& msg,
                            const std::string& what) {
  MapSourceOptions o = mapSourceOptions(c, what);
  o.validate();
  if (o.min_depth != 0)
    throw InvalidInput("min_depth = " + detail::str(o.min_depth) +
                       " applies to bathymetry maps only, not to the octree of " + what +
                       " (a tree has no sea surface): allowed 0");
  checkOctomapMessage(msg, what);
  // What octomap_msgs/conversions.h does (binaryMsgToMap, fullMsgToMap), on checked data.
  auto tree = std::make_shared<octomap::OcTree>(msg.resolution);
  {
    std::stringstream data(
        std::string(reinterpret_cast<const char*>(msg.data.data()), msg.data.size()),
        std::ios::in | std::ios::binary);
    if (msg.binary)
      tree->readBinaryData(data);
    else
      tree->readData(data);
  }
  OctomapMap map(std::move(tree), o.octomap(), o.bounds);
  return baseMapOf<OctomapSource>(std::move(map), o, what);
}

}  // namespace iaco3d::ros1
