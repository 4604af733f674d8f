#include <gtest/gtest.h>
#include "iaco3d/iaco3d.hpp"
TEST(Smoke, Builds) { EXPECT_TRUE(true); }
