#include "cablelash/plot/figures.hpp"

#include <gtest/gtest.h>

using namespace cablelash::plot;

TEST(Figures, Placeholder) { SUCCEED(); }
