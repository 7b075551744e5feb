#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "core/common/parallel_for.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// Against the serial selection (a loop over the indices): empty, all, none, sparse and
// dense random sets, grains from 0 (taken as 1) to more than n.
TEST(ParallelSelect, IsTheSerialSelectionInOrder) {
  std::mt19937_64 rng(31);
  for (size_t n : {size_t{0}, size_t{1}, size_t{7}, size_t{1000}, size_t{70000}}) {
    for (double density : {0.0, 0.01, 0.5, 1.0}) {
      std::vector<uint8_t> keep(n);
      std::bernoulli_distribution coin(density);
      for (auto& k : keep) k = coin(rng);
      std::vector<int32_t> want;
      for (size_t i = 0; i < n; ++i) {
        if (keep[i]) want.push_back(static_cast<int32_t>(i));
      }
      for (size_t grain : {size_t{0}, size_t{1}, size_t{3}, size_t{4096}, n + 5}) {
        auto got = ParallelSelect(n, grain, StopToken(), [&](size_t i) { return keep[i] != 0; });
        ASSERT_TRUE(got.ok()) << got.status();
        EXPECT_EQ(*got, want) << "n " << n << ", density " << density << ", grain " << grain;
      }
    }
  }
}

TEST(ParallelSelect, AStoppedTokenIsItsStatus) {
  StopToken stop;
  stop.RequestStop();
  auto got = ParallelSelect(100000, 64, stop, [](size_t) { return true; });
  EXPECT_EQ(got.status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace sp
