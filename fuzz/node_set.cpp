// libFuzzer target: the launcher's node-set file (launch::parseNodeSet), then the plan made from it
// (launch::makePlan: substitution, executables looked up, readiness regexes compiled; nothing is started).
#include "node_set.hpp"

#include <cstdint>
#include <string>

#include "fuzz_files.hpp"
#include "launch_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto& dir = dtrrt::fuzz::scratchDir();  // holds no executables: only /bin-style PATH names resolve
  auto set = dtrrt::launch::parseNodeSet(text, dir);
  if (!set) return 0;
  // A set that loaded has no cycle in `after`, which the supervisor's start order depends on.
  if (!dtrrt::launch::findCycle(set->nodes).empty()) __builtin_trap();
  (void)dtrrt::launch::makePlan(*set, dtrrt::launch::Overrides{}, dir);
  return 0;
}
