// The AMCL stand-in: ground truth in, a noisy, late, decimated pose estimate out.
//
// Pure and deterministic: time is passed in (steady-clock nanoseconds), the RNG is owned and seeded, so a
// test or a bug report can replay exactly the same outputs from the same inputs and seed.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"
#include "dtrrt/localization/pose_sample.hpp"

namespace dtrrt::localization {

struct NoiseParams {
  double sigma_xy = 0.02;     // m, standard deviation of the Gaussian noise on x and on y
  double sigma_theta = 0.01;  // rad, on theta
  double latency_s = 0.0;     // delay from ground-truth arrival to publication
  double rate_hz = 20.0;      // output rate; 0 passes every ground-truth sample
  std::uint64_t seed = 1;
  std::string frame_id = "map";
};

// Returns an empty string when the parameters are usable, else what is wrong.
Expected<void> validate(const NoiseParams& params);

struct TruthSample {
  std::int64_t stamp_ns = 0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

class PoseEstimator {
 public:
  // params must pass validate(); the node checks before constructing.
  explicit PoseEstimator(NoiseParams params);

  enum class Verdict { kQueued, kDecimated, kNotFinite };
  // Feeds one ground-truth sample that arrived at now_ns.
  Verdict addTruth(const TruthSample& truth, std::int64_t now_ns);

  // The estimates whose latency has elapsed by now_ns, oldest first, with receive_time_ns = now_ns.
  std::vector<PoseSample> popDue(std::int64_t now_ns);
  // When the oldest queued estimate falls due, so the caller can sleep until then.
  std::optional<std::int64_t> nextDue() const;
  std::size_t queued() const { return queue_.size(); }

 private:
  bool keepForRate(std::int64_t now_ns);

  NoiseParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::int64_t period_ns_ = 0;
  std::optional<std::int64_t> next_keep_ns_;
  struct Pending {
    std::int64_t due_ns = 0;
    PoseSample sample;
  };
  std::deque<Pending> queue_;
};

// Wraps an angle into [-pi, pi).
double wrapAngle(double angle);

}  // namespace dtrrt::localization
