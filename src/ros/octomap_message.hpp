// iaco3d ROS front end — an octomap_msgs/Octomap message as the node's map (~octomap): checked,
// read the way octomap_msgs/conversions.h reads it, and built like a tree from ~map_file.
// Built only when both OctoMap and octomap_msgs are found (cmake/ros.cmake).
#pragma once

#include <octomap_msgs/Octomap.h>

#include <cstddef>
#include <string>

#include "map_loading.hpp"

namespace iaco3d::ros1 {

/// Largest message data accepted [bytes]: a binary tree takes 2 bytes per inner node, a full one
/// 5 per node; 64 MiB is 32 million inner nodes of a binary tree, several GB in memory at most.
constexpr std::size_t kMaxOctomapBytes = std::size_t(64) << 20;
/// Largest tree accepted [nodes], counted in the data before OctoMap allocates any.
constexpr long long kMaxOctomapNodes = 20000000;

/// Checks the message's node data before OctoMap parses it (OctoMap trusts its input and
/// recurses without a depth limit): id "OcTree", a finite resolution > 0, data within
/// kMaxOctomapBytes, no node below depth 16, no truncation, no trailing bytes, finite occupancies
/// (full), at most kMaxOctomapNodes nodes. Returns the node count.
/// @throw MapError naming `what` and the fault.
long long checkOctomapMessage(const octomap_msgs::Octomap& msg, const std::string& what);

/// The message as a map with its lattice, like loadBaseMap of a .bt/.ot file with the node's map
/// parameters: binary -> OcTree::readBinaryData, full -> OcTree::readData of the data (what
/// octomap_msgs/conversions.h does). `what` names it (file of the result, messages).
/// @throw InvalidInput / MapError naming the problem (the caller's map is untouched).
BaseMap octomapMessageToMap(const Config& c, const octomap_msgs::Octomap& msg,
                            const std::string& what);

}  // namespace iaco3d::ros1
