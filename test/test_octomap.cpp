// OctoMap adapter tests (being written).
#include <gtest/gtest.h>
#include "iaco3d/octomap.hpp"
TEST(OctomapPlaceholder, HeaderCompiles) { EXPECT_EQ(iaco3d::OctomapOptions{}.clearance, 0.0); }
