#include "core/common/stop_token.h"

#include <thread>

#include "gtest/gtest.h"

namespace sp {
namespace {

TEST(StopToken, CopiesShareTheCancelFlag) {
  StopToken token;
  const StopToken copy = token;
  EXPECT_TRUE(copy.Check().ok());
  token.RequestStop();
  EXPECT_EQ(copy.Check().code(), absl::StatusCode::kCancelled);
}

TEST(StopToken, ExpiredDeadlineReportsDeadlineExceeded) {
  StopToken token;
  token.SetDeadline(StopToken::Clock::now() + std::chrono::hours(1));
  EXPECT_FALSE(token.StopRequested());
  token.SetDeadline(StopToken::Clock::now() - std::chrono::milliseconds(1));
  EXPECT_EQ(token.Check().code(), absl::StatusCode::kDeadlineExceeded);
}

}  // namespace
}  // namespace sp
