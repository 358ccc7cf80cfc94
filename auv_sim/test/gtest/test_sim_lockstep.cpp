// The simulator's side of the lock-step handshake (lockstep.h), no ROS.
#include <gtest/gtest.h>

#include <limits>

#include "auv_sim/lockstep.h"

using auv_sim::Lockstep;
using auv_sim::LockstepAck;

namespace
{
LockstepAck ack(const std::string& node, double stamp, double wake = 0.0)
{
  LockstepAck a;
  a.node = node;
  a.session = 1;
  a.stamp = stamp;
  a.wake = wake;
  return a;
}
}  // namespace

TEST(Lockstep, NoNodesMayAdvanceWithoutLimit)
{
  Lockstep l;
  EXPECT_TRUE(l.mayAdvance(0.0));
  EXPECT_EQ(l.limit(0.0), std::numeric_limits<double>::infinity());
}

TEST(Lockstep, ChainOfMessagesHoldsTheClockUntilItEnds)
{
  // simulator -> executor (result) -> dispatcher (feedback) -> executor (dispatch)
  Lockstep l;
  LockstepAck ex = ack("ex", 0.0);
  ex.handled["/a/follow_path/result"] = 0;
  ex.handled["/a/plan_dispatcher/action_dispatch"] = 0;
  LockstepAck di = ack("di", 0.0);
  di.handled["/a/plan_dispatcher/action_feedback"] = 0;
  l.update(ex);
  l.update(di);
  EXPECT_TRUE(l.mayAdvance(10.0));
  l.sent("/a/follow_path/result");
  std::string why;
  EXPECT_FALSE(l.mayAdvance(10.0, &why));
  EXPECT_NE(why.find("follow_path"), std::string::npos);
  ex.sent["/a/plan_dispatcher/action_feedback"] = 1;
  l.update(ex);  // counted before it sent the feedback; result not yet handled
  EXPECT_FALSE(l.mayAdvance(10.0));
  di.stamp = 10.0;
  di.handled["/a/plan_dispatcher/action_feedback"] = 1;
  di.sent["/a/plan_dispatcher/action_dispatch"] = 1;
  l.update(di);
  EXPECT_FALSE(l.mayAdvance(10.0));
  ex.handled["/a/follow_path/result"] = 1;
  l.update(ex);  // the dispatch it got back is still not handled
  EXPECT_FALSE(l.mayAdvance(10.0));
  ex.handled["/a/plan_dispatcher/action_dispatch"] = 1;
  l.update(ex);
  EXPECT_TRUE(l.mayAdvance(10.0));
}

TEST(Lockstep, StopsAtWakeTimesUntilAcknowledged)
{
  Lockstep l;
  l.update(ack("d1", 0.0, 120.0));
  l.update(ack("d2", 0.0, 60.0));
  EXPECT_DOUBLE_EQ(l.limit(0.0), 60.0);
  EXPECT_TRUE(l.mayAdvance(30.0));
  EXPECT_FALSE(l.mayAdvance(60.0));       // d2's time has come, it has not reacted
  l.update(ack("d2", 60.0, 0.0));
  EXPECT_TRUE(l.mayAdvance(60.0));
  EXPECT_DOUBLE_EQ(l.limit(60.0), 120.0);
}

TEST(Lockstep, HoldStopsTheClock)
{
  Lockstep l;
  LockstepAck c = ack("coordinator", 0.0);
  c.hold = true;
  l.update(c);
  std::string why;
  EXPECT_FALSE(l.mayAdvance(0.0, &why));
  EXPECT_NE(why.find("holds"), std::string::npos);
  c.hold = false;
  l.update(c);
  EXPECT_TRUE(l.mayAdvance(0.0));
}

TEST(Lockstep, RestartedNodeIsRebased)
{
  Lockstep l;
  LockstepAck ex = ack("ex", 0.0);
  ex.handled["/a/follow_path/result"] = 0;
  l.update(ex);
  l.sent("/a/follow_path/result");
  EXPECT_FALSE(l.mayAdvance(1.0));
  ex.session = 2;  // it died with the result in flight
  l.update(ex);
  EXPECT_TRUE(l.mayAdvance(1.0));
  l.sent("/a/follow_path/result");
  EXPECT_FALSE(l.mayAdvance(1.0));
  ex.handled["/a/follow_path/result"] = 1;
  l.update(ex);
  EXPECT_TRUE(l.mayAdvance(1.0));
}

TEST(Lockstep, RestartedNodeKeepsTheChannelsItUsedBefore)
{
  // a coordinator answered by a dispatcher exits; the next one declares the channel later
  Lockstep l;
  LockstepAck co = ack("co", 0.0);
  co.handled["/a/dispatch_plan/response"] = 2;
  LockstepAck di = ack("di", 0.0);
  di.sent["/a/dispatch_plan/response"] = 3;  // the last answer's count never got through
  l.update(co);
  l.update(di);
  EXPECT_FALSE(l.mayAdvance(1.0));
  LockstepAck co2 = ack("co", 0.0);
  co2.session = 2;
  l.update(co2);  // no channels yet
  EXPECT_TRUE(l.mayAdvance(1.0));
  co2.handled["/a/dispatch_plan/response"] = 0;
  l.update(co2);
  EXPECT_TRUE(l.mayAdvance(1.0));
  di.sent["/a/dispatch_plan/response"] = 4;
  l.update(di);
  EXPECT_FALSE(l.mayAdvance(1.0));
  co2.handled["/a/dispatch_plan/response"] = 1;
  l.update(co2);
  EXPECT_TRUE(l.mayAdvance(1.0));
}

TEST(Lockstep, SenderTakingNoPartDoesNotStopTheClock)
{
  Lockstep l;
  LockstepAck ex = ack("ex", 0.0);
  ex.handled["/a/plan_dispatcher/action_dispatch"] = 3;  // dispatches published by a test node
  l.update(ex);
  EXPECT_TRUE(l.mayAdvance(1.0));
}

TEST(Lockstep, NamesTheNodesItWaitsForAndWhetherTheyAreAlive)
{
  Lockstep l;
  LockstepAck co = ack("coordinator", 0.0);
  co.handled["/a/plan_dispatcher/dispatch_plan/response"] = 0;
  LockstepAck di = ack("dispatcher", 0.0);
  di.sent["/a/plan_dispatcher/dispatch_plan/response"] = 1;  // an answer the coordinator has not handled
  l.update(co, 100.0);
  l.update(di, 100.0);
  std::vector<std::string> nodes;
  EXPECT_FALSE(l.mayAdvance(1.0, nullptr, &nodes));
  ASSERT_EQ(nodes, std::vector<std::string>{"coordinator"});  // the receiver, not the sender
  EXPECT_TRUE(l.anyAlive(nodes, 104.0, 5.0));   // heard 4 wall s ago: busy
  EXPECT_FALSE(l.anyAlive(nodes, 106.0, 5.0));  // silent for 6 s: lost
  l.update(co, 106.0);                          // its repeated report: alive again
  EXPECT_TRUE(l.anyAlive(nodes, 107.0, 5.0));
  EXPECT_FALSE(l.anyAlive({"nobody"}, 107.0, 5.0));

  LockstepAck h = ack("planner", 0.0);
  h.hold = true;
  l.update(h, 107.0);
  EXPECT_FALSE(l.mayAdvance(1.0, nullptr, &nodes));
  EXPECT_EQ(nodes, std::vector<std::string>{"planner"});
}
