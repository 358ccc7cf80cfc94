#include <gtest/gtest.h>
#include "auv_sim/navigation.h"
TEST(NavCore, Builds) { SUCCEED(); }
