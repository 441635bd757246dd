#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dtrrt/localization/map_to_odom.hpp"
#include "dtrrt/localization/pose_estimator.hpp"
#include "dtrrt/localization/replay_schedule.hpp"

namespace dtrrt::localization {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TruthSample truth(int i) {
  return {i * 10 * kMs, 2.0 + 0.01 * i, 3.0, 0.5};
}

// Feeds n ground-truth samples at 100 Hz and collects everything that falls due, stepping time finely.
std::vector<PoseSample> run(const NoiseParams& p, int n) {
  PoseEstimator est(p);
  std::vector<PoseSample> out;
  for (int i = 0; i < n; ++i) {
    const std::int64_t now = i * 10 * kMs;
    est.addTruth(truth(i), now);
    for (auto& s : est.popDue(now)) out.push_back(std::move(s));
  }
  for (auto& s : est.popDue(std::numeric_limits<std::int64_t>::max())) out.push_back(std::move(s));
  return out;
}

TEST(PoseEstimator, SameSeedSameOutputDifferentSeedDifferentOutput) {
  NoiseParams p;
  p.seed = 42;
  const auto a = run(p, 200);
  const auto b = run(p, 200);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  p.seed = 43;
  const auto c = run(p, 200);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a[0].x, c[0].x);
}

TEST(PoseEstimator, NoiseHasTheConfiguredSpreadAndNoBias) {
  NoiseParams p;
  p.rate_hz = 0.0;
  p.sigma_xy = 0.05;
  p.sigma_theta = 0.02;
  PoseEstimator est(p);
  const int n = 20000;
  double sx = 0, sxx = 0, st = 0, stt = 0;
  for (int i = 0; i < n; ++i) {
    est.addTruth({0, 1.0, -1.0, 3.13}, i);
    const auto out = est.popDue(i);
    ASSERT_EQ(out.size(), 1U);
    const double ex = out[0].x - 1.0;
    const double et = std::remainder(out[0].theta - 3.13, 2 * M_PI);
    sx += ex;
    sxx += ex * ex;
    st += et;
    stt += et * et;
    EXPECT_GE(out[0].theta, -M_PI);  // wrapped, although 3.13 + noise often passes pi
    EXPECT_LT(out[0].theta, M_PI);
  }
  EXPECT_NEAR(sx / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sxx / n), 0.05, 0.005);
  EXPECT_NEAR(st / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(stt / n), 0.02, 0.002);
}

TEST(PoseEstimator, CovarianceAndFrameReflectTheModel) {
  NoiseParams p;
  p.sigma_xy = 0.1;
  p.sigma_theta = 0.2;
  p.frame_id = "odom";
  const auto out = run(p, 1);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_DOUBLE_EQ(out[0].covariance[0], 0.01);
  EXPECT_DOUBLE_EQ(out[0].covariance[7], 0.01);
  EXPECT_DOUBLE_EQ(out[0].covariance[35], 0.04);
  EXPECT_EQ(out[0].frame_id, "odom");
}

TEST(PoseEstimator, ZeroNoiseIsExactAndKeepsTheStamp) {
  NoiseParams p;
  p.sigma_xy = 0.0;
  p.sigma_theta = 0.0;
  p.rate_hz = 0.0;
  const auto out = run(p, 10);
  ASSERT_EQ(out.size(), 10U);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(out[i].x, truth(i).x);
    EXPECT_EQ(out[i].stamp_ns, truth(i).stamp_ns);
  }
}

TEST(PoseEstimator, RateDecimatesA100HzStreamTo20Hz) {
  NoiseParams p;
  p.rate_hz = 20.0;
  const auto out = run(p, 1000);  // 10 s of input
  EXPECT_NEAR(static_cast<double>(out.size()), 200.0, 1.0);
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_EQ(out[i].stamp_ns - out[i - 1].stamp_ns, 50 * kMs) << i;
  }
}

TEST(PoseEstimator, LatencyDelaysPublicationButNotTheStamp) {
  NoiseParams p;
  p.latency_s = 0.25;
  p.rate_hz = 0.0;
  PoseEstimator est(p);
  est.addTruth(truth(0), 1000 * kMs);
  EXPECT_TRUE(est.popDue(1000 * kMs).empty());
  EXPECT_TRUE(est.popDue(1249 * kMs).empty());
  ASSERT_TRUE(est.nextDue().has_value());
  EXPECT_EQ(*est.nextDue(), 1250 * kMs);
  const auto out = est.popDue(1250 * kMs);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].receive_time_ns, 1250 * kMs);
  EXPECT_EQ(out[0].stamp_ns, truth(0).stamp_ns);
  EXPECT_FALSE(est.nextDue().has_value());
}

TEST(PoseEstimator, NonFiniteTruthIsDropped) {
  PoseEstimator est(NoiseParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(est.addTruth({0, nan, 0.0, 0.0}, 0), PoseEstimator::Verdict::kNotFinite);
  EXPECT_EQ(est.addTruth({0, 0.0, 0.0, std::numeric_limits<double>::infinity()}, 0),
            PoseEstimator::Verdict::kNotFinite);
  EXPECT_EQ(est.queued(), 0U);
  EXPECT_EQ(est.addTruth({0, 0.0, 0.0, 0.0}, 0), PoseEstimator::Verdict::kQueued);
}

TEST(PoseEstimator, ValidateNamesEveryBadParameter) {
  EXPECT_TRUE(validate(NoiseParams{}).ok());
  NoiseParams p;
  p.sigma_xy = -1.0;
  p.latency_s = std::numeric_limits<double>::quiet_NaN();
  p.rate_hz = -5.0;
  p.frame_id.clear();
  const std::string why = validate(p).error();
  for (const char* key : {"sigma_xy", "latency_s", "rate_hz", "frame_id"}) {
    EXPECT_NE(why.find(key), std::string::npos) << key << " missing in: " << why;
  }
}

TEST(WrapAngle, MapsIntoHalfOpenRange) {
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.1 + 20 * M_PI), 0.1, 1e-9);
}

std::vector<PoseSample> withReceiveTimes(const std::vector<std::int64_t>& times) {
  std::vector<PoseSample> out(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) out[i].receive_time_ns = times[i];
  return out;
}

TEST(ReplaySchedule, ReproducesTheLoggedIntervals) {
  const auto offsets = replayOffsets(withReceiveTimes({1000, 1500, 1500, 4000}), 1.0);
  EXPECT_EQ(offsets, (std::vector<std::int64_t>{0, 500, 500, 3000}));
}

TEST(ReplaySchedule, RateScalesTheIntervals) {
  EXPECT_EQ(replayOffsets(withReceiveTimes({0, 1000, 3000}), 2.0), (std::vector<std::int64_t>{0, 500, 1500}));
  EXPECT_EQ(replayOffsets(withReceiveTimes({0, 1000}), 0.5), (std::vector<std::int64_t>{0, 2000}));
}

TEST(ReplaySchedule, BackwardsStepCountsAsNoGap) {
  EXPECT_EQ(replayOffsets(withReceiveTimes({0, 1000, 400, 900}), 1.0),
            (std::vector<std::int64_t>{0, 1000, 1000, 1500}));
  EXPECT_TRUE(replayOffsets({}, 1.0).empty());
}

TEST(ReplaySchedule, RejectsUnusableRates) {
  EXPECT_TRUE(validateRate(1.0).ok());
  EXPECT_TRUE(validateRate(0.01).ok());
  for (double bad :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e6}) {
    EXPECT_FALSE(validateRate(bad).ok()) << bad;
  }
}

}  // namespace
}  // namespace dtrrt::localization

namespace dtrrt::localization {
namespace {

// map -> odom composed with odom -> base_link gives the estimate: what rviz2 shows as the robot in the map.
TEST(MapToOdom, ComposedWithTheOdometryItIsTheEstimate) {
  const Pose2 inMap{3.0, -1.0, 0.7};
  const Pose2 inOdom{1.2, 0.4, -0.5};
  const Pose2 t = mapToOdom(inMap, inOdom);
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  EXPECT_NEAR(t.x + c * inOdom.x - s * inOdom.y, inMap.x, 1e-12);
  EXPECT_NEAR(t.y + s * inOdom.x + c * inOdom.y, inMap.y, 1e-12);
  EXPECT_NEAR(std::remainder(t.theta + inOdom.theta - inMap.theta, 2 * M_PI), 0.0, 1e-12);
  // Odometry that agrees with the estimate: map and odom coincide.
  const Pose2 same = mapToOdom(inMap, inMap);
  EXPECT_NEAR(same.x, 0.0, 1e-12);
  EXPECT_NEAR(same.y, 0.0, 1e-12);
  EXPECT_NEAR(same.theta, 0.0, 1e-12);
}

TEST(MapToOdom, TheOdometryNearestTheEstimatesTimeIsUsedWithinTheTolerance) {
  OdomHistory h;
  h.add(1'000'000'000, {1.0, 0.0, 0.0});
  h.add(1'020'000'000, {1.02, 0.0, 0.0});
  EXPECT_NEAR(h.at(1'018'000'000, 50'000'000)->x, 1.02, 1e-12);
  EXPECT_FALSE(h.at(1'200'000'000, 50'000'000).has_value());
}

}  // namespace
}  // namespace dtrrt::localization
