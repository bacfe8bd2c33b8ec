#include "pcs/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace panto::pcs {
namespace {

TEST(Statistics, HandComputedValues) {
  // Samples at 1 ms: 100, 200, 0, 0, 0, 300, 0, 200 N.
  const std::vector<double> f = {100, 200, 0, 0, 0, 300, 0, 200};
  const ForceStatistics s = force_statistics(f, 1e-3);
  EXPECT_DOUBLE_EQ(s.mean_N, 100);
  // Population σ: Σ(f − 100)² = 0 + 1e4 + 3·1e4 + 4e4 + 1e4 + 1e4 = 1e5, /8 = 12 500.
  EXPECT_DOUBLE_EQ(s.std_N, std::sqrt(12500.0));
  EXPECT_DOUBLE_EQ(s.max_N, 300);
  EXPECT_DOUBLE_EQ(s.min_N, 0);
  EXPECT_DOUBLE_EQ(s.range_N, 300);
  EXPECT_DOUBLE_EQ(s.stat_max_N, 100 + 3 * std::sqrt(12500.0));
  EXPECT_DOUBLE_EQ(s.stat_min_N, 100 - 3 * std::sqrt(12500.0));
  EXPECT_DOUBLE_EQ(s.loss_of_contact_percent, 50);
  EXPECT_DOUBLE_EQ(s.longest_loss_ms, 3);
}

TEST(Statistics, En50367Checks) {
  ForceStatistics s;
  s.mean_N = 157.3;
  s.std_N = 40;
  s.max_N = 280;
  EXPECT_TRUE(en50367_check(s, 300, 20).pass());
  s.std_N = 50;  // 0.3 · 157.3 = 47.19
  EXPECT_FALSE(en50367_check(s, 300, 20).std_ok);
  s.std_N = 40;
  s.max_N = 351;
  EXPECT_FALSE(en50367_check(s, 300, 20).max_ok);
  s.max_N = 280;
  EXPECT_FALSE(en50367_check(s, 300, 85).amplitude_ok);
  EXPECT_NEAR(en50367_check(s, 450, 20).target_mean_N, 266.425, 1e-9);
}

}  // namespace
}  // namespace panto::pcs
