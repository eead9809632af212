#include "cablelash/plot/render.hpp"

#include <gtest/gtest.h>

using namespace cablelash::plot;

TEST(Render, Placeholder) { SUCCEED(); }
