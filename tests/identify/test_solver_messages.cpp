#include "cablelash/identify/solver_messages.hpp"

#include <glog/logging.h>
#include <gtest/gtest.h>

namespace cablelash {
namespace {

// glog output (as Ceres writes it) is kept for the tool's own messages, never on stderr.
TEST(SolverMessages, GlogWarningsAreKeptNotPrinted) {
  route_solver_messages();
  route_solver_messages();  // once is enough; twice is harmless
  (void)take_solver_messages();
  testing::internal::CaptureStderr();
  LOG(WARNING) << "trust region step failed";
  LOG(INFO) << "iteration 3";
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
  const auto kept = take_solver_messages();
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0], "ceres: trust region step failed");
  EXPECT_TRUE(take_solver_messages().empty());
}

}  // namespace
}  // namespace cablelash
