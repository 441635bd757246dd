#include <algorithm>
#include <cmath>
#include <cstdio>

#include "roles.hpp"

namespace dtrrt::bench {

int iterationsFor(const PingConfig& c, std::size_t size) {
  return size <= 65536 ? c.iterations_small : c.iterations_large;
}

namespace {
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::ceil(p * v.size()) - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

void printResult(const SizeResult& r) {
  // Messages per second one way: two messages cross per round trip.
  const double rate = r.elapsed_s > 0 ? 2.0 * r.one_way_us.size() / r.elapsed_s : 0;
  std::printf("RESULT %zu %.2f %.2f %.2f %.1f %d\n", r.size_bytes, percentile(r.one_way_us, 0.50),
              percentile(r.one_way_us, 0.90), percentile(r.one_way_us, 0.99), rate, r.lost);
  std::fflush(stdout);
}

}  // namespace dtrrt::bench
