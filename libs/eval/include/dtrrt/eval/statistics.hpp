#pragma once
// Sample statistics for the benchmark tables (the paper's mean, std. dev., min, max, plus median and p95).
#include <cstddef>
#include <limits>
#include <vector>

namespace dtrrt::eval {

struct Summary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t count = 0;  ///< finite values summarised
  double mean = kNaN;
  double stddev = kNaN;  ///< sample standard deviation (n - 1); 0 for a single value
  double median = kNaN;
  double p95 = kNaN;
  double min = kNaN;
  double max = kNaN;
};

/// Summarises the finite values; NaN and infinities (unsolved runs) are left out, as the paper's tables leave
/// out over-time runs. All fields but count are NaN for an empty sample.
Summary summarize(const std::vector<double>& values);

/// Percentile p in [0, 100] with linear interpolation between closest ranks (NumPy's default). Infinite
/// values take part (so a median over runs where unsolved = +inf is +inf once half the runs failed); NaNs are
/// dropped. NaN for an empty sample.
double percentile(std::vector<double> values, double p);

/// Runs whose plan time is not finite or exceeds the limit (the tables' "over time").
std::size_t countOverTime(const std::vector<double>& planTimes, double limitS);

}  // namespace dtrrt::eval
