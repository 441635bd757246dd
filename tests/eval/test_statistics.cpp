// Sample statistics on samples whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "dtrrt/eval/statistics.hpp"

using namespace dtrrt::eval;

TEST(Statistics, KnownSample) {
  const Summary s = summarize({5, 1, 4, 2, 3});
  EXPECT_EQ(s.count, 5U);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.stddev, std::sqrt(2.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.p95, 4.8, 1e-12);  // rank 0.95 * 4 = 3.8 between 4 and 5
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
}

TEST(Statistics, EvenCountMedianAndSingleValue) {
  EXPECT_DOUBLE_EQ(summarize({1, 2, 3, 10}).median, 2.5);
  const Summary one = summarize({7});
  EXPECT_DOUBLE_EQ(one.stddev, 0.0);
  EXPECT_DOUBLE_EQ(one.p95, 7.0);
}

TEST(Statistics, UnsolvedRunsAreLeftOutOfTheSummary) {
  const Summary s = summarize({1, NAN, INFINITY, 3});
  EXPECT_EQ(s.count, 2U);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  const Summary none = summarize({NAN, INFINITY});
  EXPECT_EQ(none.count, 0U);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.median));
}

TEST(Statistics, PercentileCountsInfinityAsAFailure) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, INFINITY}, 50), 2.0);
  EXPECT_TRUE(std::isinf(percentile({1, INFINITY, INFINITY}, 50)));
  EXPECT_TRUE(std::isinf(percentile({1, 2, 3, INFINITY}, 95)));
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
  EXPECT_DOUBLE_EQ(percentile({4, NAN, 2}, 0), 2.0);
  EXPECT_DOUBLE_EQ(percentile({4, 2}, 100), 4.0);
}

TEST(Statistics, OverTimeCountsUnsolvedAndLateRuns) {
  EXPECT_EQ(countOverTime({0.5, NAN, INFINITY, 11.0, 10.0}, 10.0), 3U);
  EXPECT_EQ(countOverTime({}, 10.0), 0U);
}
