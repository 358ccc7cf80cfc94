/// \file test_sim_world.cpp
/// \brief World-state effects of timed actions: images, samples, identification,
/// valve inspection and turning, broadcasts; range and capability checks.

#include <gtest/gtest.h>

#include "auv_sim/simulator.h"

using namespace auv_sim;

namespace
{
Mission exampleMission()
{
  return loadMission(std::string(AUV_SIM_CONFIG_DIR) + "/test_mission.yaml");
}

TaskReport runTask(Simulator& sim, std::uint64_t id)
{
  for (int k = 0; k < 400000 && sim.report(id)->status == TaskStatus::Running; ++k)
    sim.step();
  return *sim.report(id);
}

/// Drive `vehicle` to waypoint `wp`; true on arrival.
bool goTo(Simulator& sim, const std::string& vehicle, const std::string& wp)
{
  const Waypoint* w = sim.mission().findWaypoint(wp);
  const auto s = sim.followPath(vehicle, {{w->x, w->y, w->z}}, 1.0);
  return s.accepted && runTask(sim, s.id).status == TaskStatus::Succeeded;
}
}  // namespace

TEST(World, ImageRecordedAtTheWaypoint)
{
  Simulator sim(exampleMission(), SimConfig());
  const auto s = sim.performAction("auv1", {"take-image", "wp0", "", 5.0});  // auv1 starts at wp0
  ASSERT_TRUE(s.accepted) << s.message;
  EXPECT_EQ(sim.mode(0), "acting");
  EXPECT_EQ(sim.activity(0), "take-image wp0");
  EXPECT_TRUE(sim.world().imaged().empty());  // only when the action completes
  const TaskReport r = runTask(sim, s.id);
  EXPECT_EQ(r.status, TaskStatus::Succeeded) << r.message;
  EXPECT_EQ(sim.world().imaged().count("wp0"), 1u);
}

TEST(World, ActionAwayFromTheTargetFails)
{
  Simulator sim(exampleMission(), SimConfig());
  const auto s = sim.performAction("auv1", {"take-image", "wp2", "", 5.0});
  EXPECT_FALSE(s.accepted);
  EXPECT_NE(s.message.find("not at wp2"), std::string::npos) << s.message;
  EXPECT_TRUE(sim.world().imaged().empty());
  EXPECT_FALSE(sim.performAction("auv1", {"take-image", "nowhere", "", 5.0}).accepted);
  EXPECT_FALSE(sim.performAction("auv1", {"dance", "wp0", "", 5.0}).accepted);
}

TEST(World, CapabilityIsRequired)
{
  Simulator sim(exampleMission(), SimConfig());
  const auto s = sim.performAction("auv1", {"take-rock-sample", "wp0", "", 5.0});
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.message, "auv1 lacks the capability take-rock-sample");
}

TEST(World, TurningAValveChangesItsState)
{
  Simulator sim(exampleMission(), SimConfig());
  ASSERT_EQ(*sim.world().valveState("v1"), "closed");
  ASSERT_TRUE(goTo(sim, "auv2", "wp3"));  // beside bop1
  const auto s = sim.performAction("auv2", {"manipulate-valve", "v1", "", 30.0});
  ASSERT_TRUE(s.accepted) << s.message;
  sim.advance(15.0);
  EXPECT_EQ(*sim.world().valveState("v1"), "closed");  // not before the action ends
  const TaskReport r = runTask(sim, s.id);
  ASSERT_EQ(r.status, TaskStatus::Succeeded) << r.message;
  EXPECT_EQ(*sim.world().valveState("v1"), "open");
  EXPECT_EQ(*sim.world().valveState("v2"), "open");  // the other valve untouched
  EXPECT_EQ(sim.world().manipulated().count("v1"), 1u);
  // explicit state
  const auto c = sim.performAction("auv2", {"manipulate-valve", "v2", "closed", 1.0});
  ASSERT_TRUE(c.accepted) << c.message;
  runTask(sim, c.id);
  EXPECT_EQ(*sim.world().valveState("v2"), "closed");
  EXPECT_FALSE(sim.performAction("auv2", {"manipulate-valve", "v2", "ajar", 1.0}).accepted);
  // inspect the whole structure's valves; not the far structure
  const auto i = sim.performAction("auv2", {"inspect-valve", "bop1", "", 2.0});
  ASSERT_TRUE(i.accepted) << i.message;
  runTask(sim, i.id);
  EXPECT_EQ(sim.world().inspected(), (std::set<std::string>{"v1", "v2"}));
  EXPECT_FALSE(sim.performAction("auv2", {"inspect-valve", "v3", "", 2.0}).accepted);
  EXPECT_GT(sim.world().revision(), 0u);
}

TEST(World, IdentifySamplesAndBroadcast)
{
  Simulator sim(exampleMission(), SimConfig());
  ASSERT_TRUE(goTo(sim, "auv1", "wp3"));
  const auto id = sim.performAction("auv1", {"identify-structure", "bop1", "", 3.0});
  ASSERT_TRUE(id.accepted) << id.message;
  runTask(sim, id.id);
  EXPECT_EQ(sim.world().identified().count("bop1"), 1u);

  ASSERT_TRUE(goTo(sim, "auv2", "wp4"));
  const auto rock = sim.performAction("auv2", {"take-rock-sample", "wp4", "", 3.0});
  ASSERT_TRUE(rock.accepted) << rock.message;
  runTask(sim, rock.id);
  EXPECT_EQ(sim.world().rockSampled().count("wp4"), 1u);
  // valve action by waypoint: the BOP beside wp4 is bop2 with valve v3
  const auto insp = sim.performAction("auv2", {"inspect-valve", "wp4", "", 2.0});
  ASSERT_TRUE(insp.accepted) << insp.message;
  runTask(sim, insp.id);
  EXPECT_EQ(sim.world().inspected().count("v3"), 1u);

  EXPECT_FALSE(sim.performAction("auv1", {"broadcast", "", "", 5.0}).accepted);  // not at the surface
  ASSERT_TRUE(goTo(sim, "auv1", "wp6"));
  const auto b = sim.performAction("auv1", {"broadcast", "", "", 5.0});
  ASSERT_TRUE(b.accepted) << b.message;
  runTask(sim, b.id);
  ASSERT_EQ(sim.world().broadcasts().size(), 1u);
  EXPECT_EQ(sim.world().broadcasts()[0], "auv1@sp1");
}
