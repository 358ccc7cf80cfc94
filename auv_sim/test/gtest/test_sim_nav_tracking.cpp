/// \file test_sim_nav_tracking.cpp
/// \brief Integration of the two halves of auv_sim: the LOS controller tracks the
/// paths the navigation core plans (Dubins arcs at the turning radius, helices)
/// around the example mission within kCurvedTolerance and arrives at every leg.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "auv_sim/navigation.h"
#include "auv_sim/simulator.h"

using namespace auv_sim;

namespace
{
double horizontalDistance(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p)
{
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
  {
    const Eigen::Vector3d a = path[i], d = path[i + 1] - path[i];
    const double L2 = d.head<2>().squaredNorm();
    const double t = L2 > 0 ? std::clamp((p - a).head<2>().dot(d.head<2>()) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * d)).head<2>().norm());
  }
  return best;
}
}  // namespace

TEST(SimNavTracking, TourOfTheExampleMission)
{
  const Mission m = loadMission(std::string(AUV_SIM_CONFIG_DIR) + "/test_mission.yaml");
  nav::NavWorld world;
  world.seabed_z = m.seabed_z;
  world.safety_margin = m.safety_margin;
  for (const auto& s : m.structures)
    world.cylinders.push_back({s.name, s.x, s.y, s.radius, m.seabed_z + s.height});
  nav::NavConfig ncfg;
  ncfg.seed = 3;
  nav::Navigator navigator(world, ncfg);
  Simulator sim(m, SimConfig());
  const VehicleSpec& v = m.vehicles[0];
  const nav::NavVehicle nv{v.name, v.speed, v.turning_radius, v.max_pitch};

  for (const std::string name : {"wp1", "wp2", "wp3", "wp4", "wp6", "wp5"})
  {
    SCOPED_TRACE(name);
    const Vector6& e = sim.vehicle(0).eta;
    const Waypoint* g = m.findWaypoint(name);
    const double yaw = std::atan2(g->y - e(1), g->x - e(0));
    const nav::PlanResult plan = navigator.plan(nv, {e(0), e(1), e(2), e(5)}, {g->x, g->y, g->z, yaw}, 2.0);
    ASSERT_TRUE(plan.ok()) << plan.message;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : nav::Navigator::interpolate(plan.path, 1.0))
      pts.emplace_back(p.x, p.y, p.z);
    const auto start = sim.followPath(v.name, pts);
    ASSERT_TRUE(start.accepted) << start.message;
    double worst = 0.0;
    for (int k = 0; k < 100000 && sim.report(start.id)->status == TaskStatus::Running; ++k)
    {
      sim.step();
      worst = std::max(worst, horizontalDistance(pts, sim.vehicle(0).eta.head<3>()));
      // never inside a structure
      for (const auto& s : m.structures)
        ASSERT_GT(std::hypot(sim.vehicle(0).eta(0) - s.x, sim.vehicle(0).eta(1) - s.y), s.radius);
    }
    const TaskReport& r = *sim.report(start.id);
    ASSERT_EQ(r.status, TaskStatus::Succeeded) << r.message;
    EXPECT_LE(worst, kCurvedTolerance);
    EXPECT_LE((sim.vehicle(0).eta.head<3>() - pts.back()).norm(), sim.config().follower.acceptance_radius + 1e-9);
    EXPECT_NEAR(r.distance_travelled, plan.length, 0.1 * plan.length + 2.0);
  }
}
