/// \file test_sim_energy.cpp
/// \brief Energy bookkeeping: per metre, per action second, recharge to capacity,
/// an empty battery stops the vehicle and is reported, the level is never negative.

#include <gtest/gtest.h>

#include "auv_sim/energy.h"
#include "auv_sim/simulator.h"

using namespace auv_sim;

namespace
{
Mission oneVehicle(double capacity, double initial, double per_metre, double per_action_second)
{
  Mission m;
  m.name = "energy";
  m.seabed_z = -100.0;
  VehicleSpec v;
  v.name = "auv1";
  v.capabilities = {"take-image"};
  v.x = 0;
  v.y = 0;
  v.z = -10;
  v.speed = 1.0;
  v.energy = {capacity, initial, per_metre, per_action_second};
  m.vehicles.push_back(v);
  m.waypoints.push_back({"wp0", 0, 0, -10});
  m.waypoints.push_back({"wp1", 200, 0, -10});
  m.docks.push_back({"dock1", "wp0", 5.0});
  return m;
}

/// Steps until task `id` ends (bounded); returns its report.
TaskReport runTask(Simulator& sim, std::uint64_t id, double max_seconds = 5000.0)
{
  const int n = static_cast<int>(max_seconds / sim.dt());
  for (int k = 0; k < n && sim.report(id)->status == TaskStatus::Running; ++k)
    sim.step();
  return *sim.report(id);
}
}  // namespace

TEST(Battery, Bookkeeping)
{
  Battery b(EnergySpec{100.0, 50.0, 0.5, 2.0});
  EXPECT_DOUBLE_EQ(b.drawDistance(10.0), 5.0);
  EXPECT_DOUBLE_EQ(b.level(), 45.0);
  EXPECT_DOUBLE_EQ(b.drawAction(5.0), 10.0);
  EXPECT_DOUBLE_EQ(b.level(), 35.0);
  EXPECT_DOUBLE_EQ(b.charge(10.0, 100.0), 65.0);  // capped at capacity
  EXPECT_TRUE(b.full());
  EXPECT_DOUBLE_EQ(b.drawDistance(1000.0), 100.0);  // only what is there
  EXPECT_DOUBLE_EQ(b.level(), 0.0);
  EXPECT_TRUE(b.empty());
  EXPECT_DOUBLE_EQ(b.draw(5.0), 0.0);
  EXPECT_GE(b.level(), 0.0);
}

TEST(SimEnergy, PerMetreWhileFollowing)
{
  Simulator sim(oneVehicle(1000, 1000, 0.1, 0.05), SimConfig());
  const auto start = sim.followPath("auv1", {{0, 0, -10}, {100, 0, -10}});
  ASSERT_TRUE(start.accepted) << start.message;
  const TaskReport r = runTask(sim, start.id);
  ASSERT_EQ(r.status, TaskStatus::Succeeded) << r.message;
  const double travelled = sim.vehicle(0).odometer;
  EXPECT_NEAR(travelled, 98.0, 1.0);  // stops inside the 2 m acceptance radius
  EXPECT_NEAR(sim.battery(0), 1000.0 - 0.1 * travelled, 1e-6);
  EXPECT_NEAR(r.energy_delta, -0.1 * travelled, 1e-6);
  EXPECT_NEAR(r.distance_travelled, travelled, 1e-9);
}

TEST(SimEnergy, PerActionSecond)
{
  Simulator sim(oneVehicle(1000, 1000, 0.1, 0.05), SimConfig());
  const auto start = sim.performAction("auv1", {"take-image", "wp0", "", 20.0});
  ASSERT_TRUE(start.accepted) << start.message;
  const TaskReport r = runTask(sim, start.id);
  ASSERT_EQ(r.status, TaskStatus::Succeeded) << r.message;
  EXPECT_NEAR(sim.battery(0), 1000.0 - 0.05 * 20.0, 1e-9);
  EXPECT_NEAR(r.elapsed, 20.0, sim.dt() + 1e-9);
  EXPECT_DOUBLE_EQ(sim.vehicle(0).odometer, 0.0);  // held its pose
}

TEST(SimEnergy, RechargeToCapacityAtADock)
{
  Simulator sim(oneVehicle(1000, 400, 0.1, 0.05), SimConfig());
  const auto start = sim.performAction("auv1", {"recharge", "dock1", "", 0.0});  // until full
  ASSERT_TRUE(start.accepted) << start.message;
  const TaskReport r = runTask(sim, start.id);
  ASSERT_EQ(r.status, TaskStatus::Succeeded) << r.message;
  EXPECT_DOUBLE_EQ(sim.battery(0), 1000.0);
  EXPECT_NEAR(r.elapsed, 600.0 / 5.0, sim.dt() + 1e-9);  // at the dock rate
  // a timed recharge adds rate * duration
  Simulator sim2(oneVehicle(1000, 400, 0.1, 0.05), SimConfig());
  const auto s2 = sim2.performAction("auv1", {"recharge", "", "", 10.0});
  ASSERT_TRUE(s2.accepted) << s2.message;
  runTask(sim2, s2.id);
  EXPECT_NEAR(sim2.battery(0), 450.0, 1e-6);
}

TEST(SimEnergy, RechargeFailsAwayFromADock)
{
  Simulator sim(oneVehicle(1000, 400, 0.1, 0.05), SimConfig());
  const auto go = sim.followPath("auv1", {{50, 0, -10}});
  runTask(sim, go.id);
  const auto r = sim.performAction("auv1", {"recharge", "", "", 0.0});
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.message, "not at a dock");
  EXPECT_FALSE(sim.performAction("auv1", {"recharge", "dock1", "", 0.0}).accepted);
}

TEST(SimEnergy, EmptyBatteryStopsTheVehicleAndIsReported)
{
  // 5 energy units at 0.1 per metre: 50 m, not enough for the 200 m leg.
  Simulator sim(oneVehicle(1000, 5, 0.1, 0.05), SimConfig());
  const auto start = sim.followPath("auv1", {{0, 0, -10}, {200, 0, -10}});
  ASSERT_TRUE(start.accepted);
  const TaskReport r = runTask(sim, start.id);
  EXPECT_EQ(r.status, TaskStatus::Failed);
  EXPECT_EQ(r.message, "battery empty");
  EXPECT_DOUBLE_EQ(sim.battery(0), 0.0);
  EXPECT_NEAR(sim.vehicle(0).odometer, 50.0, 1e-6);  // exactly what the energy paid for
  EXPECT_EQ(sim.mode(0), "battery-empty");
  const double x = sim.vehicle(0).eta(0);
  sim.advance(100.0);
  EXPECT_DOUBLE_EQ(sim.vehicle(0).eta(0), x);  // stopped
  const auto again = sim.followPath("auv1", {{100, 0, -10}});
  EXPECT_FALSE(again.accepted);
  EXPECT_EQ(again.message, "battery empty");
  EXPECT_FALSE(sim.performAction("auv1", {"take-image", "wp0", "", 1.0}).accepted);
  EXPECT_GE(sim.battery(0), 0.0);
}

TEST(SimEnergy, EmptyDuringAnActionFailsIt)
{
  Simulator sim(oneVehicle(1000, 0.5, 0.1, 0.05), SimConfig());  // 10 s of action
  const auto start = sim.performAction("auv1", {"take-image", "wp0", "", 30.0});
  ASSERT_TRUE(start.accepted);
  const TaskReport r = runTask(sim, start.id);
  EXPECT_EQ(r.status, TaskStatus::Failed);
  EXPECT_EQ(r.message, "battery empty");
  EXPECT_NEAR(r.elapsed, 10.0, sim.dt() + 1e-9);
  EXPECT_DOUBLE_EQ(sim.battery(0), 0.0);
  EXPECT_TRUE(sim.world().imaged().empty());  // no effect recorded
  // an empty vehicle at a dock may recharge and then move again
  const auto rc = sim.performAction("auv1", {"recharge", "dock1", "", 10.0});
  ASSERT_TRUE(rc.accepted) << rc.message;
  runTask(sim, rc.id);
  EXPECT_NEAR(sim.battery(0), 50.0, 1e-6);
  EXPECT_EQ(sim.mode(0), "idle");
  EXPECT_TRUE(sim.followPath("auv1", {{20, 0, -10}}).accepted);
}

TEST(SimEnergy, TwoHourMissionBookkeepingHoldsForEveryVehicle)
{
  // The example mission's three vehicles shuttle between waypoints and take images
  // for two sim hours (144 000 steps); at every step level = initial - per_metre *
  // odometer - per_action_second * action time, within [0, capacity].
  const Mission m = loadMission(std::string(AUV_SIM_CONFIG_DIR) + "/test_mission.yaml");
  Simulator sim(m, SimConfig());
  const std::vector<std::vector<std::string>> legs = {{"wp1", "wp2"}, {"wp4", "wp0"}, {"wp6", "wp5"}};
  std::vector<std::size_t> next(3, 0);
  std::vector<std::uint64_t> task(3, 0);
  std::vector<double> action_time(3, 0.0);
  std::vector<bool> acting(3, false);
  while (sim.time() < 7200.0)
  {
    for (std::size_t i = 0; i < 3; ++i)
    {
      const TaskReport* r = task[i] ? sim.report(task[i]) : nullptr;
      if (r && r->status == TaskStatus::Running)
        continue;
      if (r && acting[i])
        action_time[i] += r->elapsed;
      if (sim.vehicle(i).battery_empty)
        continue;
      const std::string name = sim.vehicle(i).spec.name;
      const bool can_image = name != "auv2";
      if (r && !acting[i] && can_image && r->status == TaskStatus::Succeeded)
      {
        // arrived: image the waypoint just reached
        task[i] = sim.performAction(name, {"take-image", legs[i][(next[i] + 1) % 2], "", 20.0}).id;
        acting[i] = true;
        ASSERT_NE(task[i], 0u);
        continue;
      }
      const Waypoint* w = m.findWaypoint(legs[i][next[i]]);
      next[i] = (next[i] + 1) % 2;
      task[i] = sim.followPath(name, {{w->x, w->y, w->z}}).id;
      acting[i] = false;
      ASSERT_NE(task[i], 0u);
    }
    sim.step();
    for (std::size_t i = 0; i < 3; ++i)
    {
      const VehicleSpec& s = m.vehicles[i];
      ASSERT_GE(sim.battery(i), 0.0);
      ASSERT_LE(sim.battery(i), s.energy.capacity);
    }
  }
  for (std::size_t i = 0; i < 3; ++i)
  {
    const VehicleSpec& s = m.vehicles[i];
    const TaskReport* r = sim.report(task[i]);
    const double running_action = (acting[i] && r->status == TaskStatus::Running) ? r->elapsed : 0.0;
    const double expected = s.energy.initial - s.energy.per_metre * sim.vehicle(i).odometer -
                            s.energy.per_action_second * (action_time[i] + running_action);
    EXPECT_NEAR(sim.battery(i), std::max(0.0, expected), 1e-6) << s.name;
    EXPECT_GT(sim.vehicle(i).odometer, 100.0) << s.name;
  }
  EXPECT_EQ(sim.world().imaged().count("wp1") + sim.world().imaged().count("wp2"), 2u);
}
