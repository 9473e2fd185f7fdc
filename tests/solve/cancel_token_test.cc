// A cancel token: copies share one flag, Clear lowers it and says whether it was raised,
// and raising it from another thread is seen by the holder.
#include "constraint/search/cancel_token.h"

#include <thread>
#include <utility>

#include <gtest/gtest.h>

namespace constraint {
namespace {

TEST(CancelTokenTest, CopiesShareOneFlag) {
  const CancelToken a;
  const CancelToken b = a;
  const CancelToken other;
  EXPECT_FALSE(a.cancelled());
  b.Cancel();
  EXPECT_TRUE(a.cancelled());
  EXPECT_FALSE(other.cancelled());  // a token of its own
  EXPECT_TRUE(a.Clear());
  EXPECT_FALSE(b.cancelled());
  EXPECT_FALSE(b.Clear());  // already lowered
}

TEST(CancelTokenTest, AMovedTokenStillHasItsFlag) {
  CancelToken a;
  CancelToken b = std::move(a);  // a copy: a keeps the flag
  a.Cancel();
  EXPECT_TRUE(b.cancelled());
}

TEST(CancelTokenTest, ACancelOnAnotherThreadIsSeen) {
  const CancelToken token;
  std::thread other([token] { token.Cancel(); });
  other.join();
  EXPECT_TRUE(token.cancelled());
}

}  // namespace
}  // namespace constraint
