// The action server's goal rules as ROS 2 clients rely on them (rcl action_server.c, rclcpp_action).
#include <gtest/gtest.h>

#include "goal_table.hpp"

namespace dtrrt::navigator {
namespace {

GoalId id(std::uint8_t n) {
  GoalId g{};
  g[0] = n;
  g[15] = 0xab;
  return g;
}

TEST(GoalTable, AGoalGoesFromAcceptedToExecutingToOneEnd) {
  GoalTable t;
  ASSERT_TRUE(t.accept(id(1), stampOf(5.0)));
  EXPECT_FALSE(t.accept(id(1), stampOf(6.0))) << "a UUID already held";
  EXPECT_EQ(t.state(id(1)), GoalState::kAccepted);
  EXPECT_TRUE(t.execute(id(1)));
  EXPECT_FALSE(t.execute(id(1))) << "executing twice";
  t.finish(id(1), GoalState::kSucceeded, {}, 10.0);
  EXPECT_EQ(t.state(id(1)), GoalState::kSucceeded);
  EXPECT_TRUE(t.finish(id(1), GoalState::kAborted, {9000, "late"}, 11.0).empty());
  EXPECT_EQ(t.state(id(1)), GoalState::kSucceeded) << "an ended goal never changes again";
}

TEST(GoalTable, AResultRequestIsHeldUntilTheGoalEndsThenAnsweredWithTheOutcome) {
  GoalTable t;
  t.accept(id(1), stampOf(1.0));
  t.execute(id(1));
  EXPECT_FALSE(t.result(id(1), 7).has_value());
  EXPECT_FALSE(t.result(id(1), 8).has_value());
  const auto answers = t.finish(id(1), GoalState::kAborted, {9003, "timed out after 30 s"}, 3.0);
  ASSERT_EQ(answers.size(), 2U);
  EXPECT_EQ(answers[0].token, 7U);
  EXPECT_EQ(answers[1].token, 8U);
  EXPECT_EQ(answers[1].state, GoalState::kAborted);
  EXPECT_EQ(answers[1].outcome.error_code, 9003);
  EXPECT_EQ(answers[1].outcome.error_msg, "timed out after 30 s");
  const auto now = t.result(id(1), 9);
  ASSERT_TRUE(now.has_value()) << "an ended goal answers at once";
  EXPECT_EQ(now->state, GoalState::kAborted);
}

TEST(GoalTable, AnUnknownGoalsResultIsStatusUnknown) {
  GoalTable t;
  const auto a = t.result(id(4), 1);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->state, GoalState::kUnknown);
}

TEST(GoalTable, ResultsAreKeptForTheTimeoutThenDropped) {
  GoalTable t(10.0);
  t.accept(id(1), stampOf(0.0));
  t.finish(id(1), GoalState::kSucceeded, {}, 100.0);
  t.expire(109.0);
  EXPECT_EQ(t.state(id(1)), GoalState::kSucceeded);
  EXPECT_EQ(t.statusList().size(), 1U) << "the status list carries ended goals until they expire";
  t.expire(110.5);
  EXPECT_FALSE(t.state(id(1)).has_value());
  EXPECT_TRUE(t.statusList().empty());
}

TEST(GoalTable, CancelOneGoalByItsId) {
  GoalTable t;
  t.accept(id(1), stampOf(1.0));
  t.accept(id(2), stampOf(2.0));
  const CancelReply r = t.cancel(id(2), {});
  EXPECT_EQ(r.code, CancelCode::kNone);
  ASSERT_EQ(r.canceling.size(), 1U);
  EXPECT_EQ(r.canceling[0].id, id(2));
  EXPECT_EQ(r.canceling[0].accepted, stampOf(2.0));
  EXPECT_EQ(t.state(id(2)), GoalState::kCanceling);
  EXPECT_EQ(t.state(id(1)), GoalState::kAccepted);
  t.finish(id(2), GoalState::kCanceled, {}, 3.0);
  EXPECT_EQ(t.state(id(2)), GoalState::kCanceled);
}

TEST(GoalTable, CancelAnswersUnknownAndTerminatedGoalsWithTheirCodes) {
  GoalTable t;
  EXPECT_EQ(t.cancel(id(9), {}).code, CancelCode::kUnknownGoalId);
  t.accept(id(1), stampOf(1.0));
  t.finish(id(1), GoalState::kSucceeded, {}, 2.0);
  EXPECT_EQ(t.cancel(id(1), {}).code, CancelCode::kGoalTerminated);
  EXPECT_EQ(t.cancel(GoalId{}, {}).code, CancelCode::kRejected) << "nothing left to cancel";
}

TEST(GoalTable, AZeroIdAndStampCancelsEveryActiveGoal) {
  GoalTable t;
  t.accept(id(1), stampOf(1.0));
  t.accept(id(2), stampOf(2.0));
  t.accept(id(3), stampOf(3.0));
  t.finish(id(3), GoalState::kAborted, {}, 4.0);
  const CancelReply r = t.cancel(GoalId{}, {});
  EXPECT_EQ(r.code, CancelCode::kNone);
  EXPECT_EQ(r.canceling.size(), 2U);
  EXPECT_EQ(t.state(id(3)), GoalState::kAborted);
}

TEST(GoalTable, AStampCancelsTheGoalsAcceptedAtOrBeforeItAndTheNamedOne) {
  GoalTable t;
  t.accept(id(1), stampOf(1.0));
  t.accept(id(2), stampOf(2.0));
  t.accept(id(3), stampOf(3.0));
  const CancelReply r = t.cancel(id(3), stampOf(1.5));
  EXPECT_EQ(r.canceling.size(), 2U);
  EXPECT_EQ(t.state(id(1)), GoalState::kCanceling);
  EXPECT_EQ(t.state(id(2)), GoalState::kAccepted);
  EXPECT_EQ(t.state(id(3)), GoalState::kCanceling);
}

TEST(GoalTable, TheStatusListIsInAcceptanceOrder) {
  GoalTable t;
  t.accept(id(9), stampOf(1.0));
  t.accept(id(1), stampOf(2.0));
  t.accept(id(5), stampOf(3.0));
  t.execute(id(1));
  const auto list = t.statusList();
  ASSERT_EQ(list.size(), 3U);
  EXPECT_EQ(list[0].first.id, id(9));
  EXPECT_EQ(list[1].first.id, id(1));
  EXPECT_EQ(list[1].second, GoalState::kExecuting);
  EXPECT_EQ(list[2].first.id, id(5));
  EXPECT_EQ(t.active().size(), 3U);
}

TEST(GoalTable, StampsSplitIntoSecondsAndNanoseconds) {
  const Stamp s = stampOf(12.25);
  EXPECT_EQ(s.sec, 12);
  EXPECT_EQ(s.nanosec, 250000000U);
  EXPECT_DOUBLE_EQ(s.seconds(), 12.25);
}

}  // namespace
}  // namespace dtrrt::navigator
