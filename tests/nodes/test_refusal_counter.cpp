// Refused inputs are counted per input and kind of reason: numbers do not make new kinds, and the counts fit
// the status messages' bound whatever a rogue sends.
#include <gtest/gtest.h>

#include "dtrrt/runtime/refusal_counter.hpp"

namespace dtrrt::runtime {
namespace {

TEST(RefusalCounter, NumbersDoNotMakeNewKinds) {
  EXPECT_EQ(RefusalCounter::kindOf("jump of 100.5 m in 0.02 s"), "jump of # m in # s");
  EXPECT_EQ(RefusalCounter::kindOf("patch [-20,-20 4x4]"), "patch [-#,-# #x#]");  // a sign says something
  RefusalCounter c;
  c.note("odom", "jump of 100.5 m in 0.02 s");
  c.note("odom", "jump of 3 m in 0.1 s");
  c.note("pose", "jump of 3 m in 0.1 s");
  c.note("odom", "NaN in x", "ignored", "writer 01.0f");
  const auto counts = c.counts();
  ASSERT_EQ(counts.size(), 3u);
  EXPECT_EQ(counts[0].input, "odom");
  EXPECT_EQ(counts[0].count, 2u);
  EXPECT_EQ(counts[1].input, "pose");
  EXPECT_EQ(counts[2].reason, "NaN in x");  // the detail is not part of the kind
  EXPECT_EQ(c.total(), 4u);
  EXPECT_EQ(c.last(), "odom: NaN in x (writer 01.0f)");
}

TEST(RefusalCounter, KindsBeyondTheBoundShareOneEntry) {
  RefusalCounter c(31);
  for (int i = 0; i < 100; ++i)
    c.note("input" + std::to_string(i % 50) + "x", "reason " + std::string(1, 'a' + i % 26));
  const auto counts = c.counts();
  EXPECT_EQ(counts.size(), 32u);  // the IDL bound of every status's refusals
  EXPECT_EQ(counts.back().reason, "(other reasons)");
  std::uint64_t sum = 0;
  for (const auto& r : counts) sum += r.count;
  EXPECT_EQ(sum, 100u);
}

}  // namespace
}  // namespace dtrrt::runtime
