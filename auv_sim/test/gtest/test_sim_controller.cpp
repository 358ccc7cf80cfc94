/// \file test_sim_controller.cpp
/// \brief The LOS path follower tracks straight, curved (arc, Dubins-like) and
/// depth-changing paths within the stated cross-track tolerance and reports arrival.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "auv_sim/simulator.h"

using namespace auv_sim;

namespace
{
Mission mission(double x, double y, double z, double yaw)
{
  Mission m;
  m.name = "ctrl";
  m.seabed_z = -100.0;
  VehicleSpec v;
  v.name = "auv1";
  v.x = x;
  v.y = y;
  v.z = z;
  v.yaw = yaw;
  v.speed = 1.5;
  v.max_yaw_rate = 0.3;
  v.turning_radius = 8.0;
  v.energy = {1e6, 1e6, 0.1, 0.05};
  m.vehicles.push_back(v);
  m.vehicles.push_back(v);
  m.vehicles.back().name = "auv2";
  m.vehicles.back().x = x - 50;
  return m;
}

/// Horizontal and vertical distance from p to the polyline (independent of the controller).
std::pair<double, double> distanceToPolyline(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p)
{
  double best = std::numeric_limits<double>::infinity(), vert = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
  {
    const Eigen::Vector3d a = path[i], d = path[i + 1] - path[i];
    const double L2 = d.head<2>().squaredNorm();
    const double t = L2 > 0 ? std::clamp((p - a).head<2>().dot(d.head<2>()) / L2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + t * d;
    const double h = (p - q).head<2>().norm();
    if (h < best)
    {
      best = h;
      vert = std::abs(p.z() - q.z());
    }
  }
  return {best, vert};
}

struct FollowRun
{
  TaskReport report;
  double max_cross = 0.0;
  double max_vertical = 0.0;
  Eigen::Vector3d end;
};

/// Follow `path`; track errors once the along-path distance travelled exceeds `settle` m.
FollowRun follow(Simulator& sim, const std::vector<Eigen::Vector3d>& path, double settle)
{
  FollowRun run;
  const auto s = sim.followPath("auv1", path);
  EXPECT_TRUE(s.accepted) << s.message;
  for (int k = 0; k < 200000 && sim.report(s.id)->status == TaskStatus::Running; ++k)
  {
    sim.step();
    if (sim.vehicle(0).odometer > settle)
    {
      const auto [h, v] = distanceToPolyline(path, sim.vehicle(0).eta.head<3>());
      run.max_cross = std::max(run.max_cross, h);
      run.max_vertical = std::max(run.max_vertical, v);
    }
  }
  run.report = *sim.report(s.id);
  run.end = sim.vehicle(0).eta.head<3>();
  std::cout << "  max cross-track " << run.max_cross << " m, max vertical " << run.max_vertical << " m, "
            << run.report.elapsed << " s, end error " << (run.end - path.back()).norm() << " m\n";
  return run;
}

std::vector<Eigen::Vector3d> arc(const Eigen::Vector2d& c, double radius, double a0, double a1, double z,
                                 double step = 1.0)
{
  std::vector<Eigen::Vector3d> pts;
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * radius / step)));
  for (int i = 0; i <= n; ++i)
  {
    const double a = a0 + (a1 - a0) * i / n;
    pts.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a), z);
  }
  return pts;
}
}  // namespace

TEST(Controller, TracksAStraightPathFromAnOffsetStart)
{
  Simulator sim(mission(0, 5, -10, 0.4), SimConfig());  // 5 m left of the path, heading off
  const std::vector<Eigen::Vector3d> path = {{0, 0, -10}, {150, 0, -10}};
  const FollowRun r = follow(sim, path, 40.0);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  EXPECT_EQ(r.report.message, "arrived");
  EXPECT_LE(r.max_cross, kStraightTolerance);
  EXPECT_LE((r.end - path.back()).norm(), sim.config().follower.acceptance_radius + 1e-9);
  EXPECT_DOUBLE_EQ(r.report.progress, 1.0);
  // the other vehicle did not move
  EXPECT_DOUBLE_EQ(sim.vehicle(1).odometer, 0.0);
}

TEST(Controller, TracksAnArcWithinTolerance)
{
  // quarter... three-quarter circle of radius 20 m (> turning radius 8 m) starting at the vehicle
  Simulator sim(mission(20, 0, -20, M_PI / 2), SimConfig());
  const auto path = arc({0, 0}, 20.0, 0.0, 1.5 * M_PI, -20.0);
  const FollowRun r = follow(sim, path, 0.0);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  EXPECT_LE(r.max_cross, kCurvedTolerance);
  EXPECT_LE((r.end - path.back()).norm(), 2.0 + 1e-9);
}

TEST(Controller, TracksADubinsLikePathAtTheTurningRadius)
{
  // straight, left turn at the 8 m turning radius, straight, right turn, straight
  Simulator sim(mission(0, 0, -15, 0), SimConfig());
  std::vector<Eigen::Vector3d> path = {{0, 0, -15}, {40, 0, -15}};
  for (const auto& p : arc({40, 8}, 8.0, -M_PI / 2, 0.0, -15.0))
    path.push_back(p);
  path.emplace_back(48, 50, -15);
  for (const auto& p : arc({56, 50}, 8.0, M_PI, M_PI / 2, -15.0))
    path.push_back(p);
  path.emplace_back(100, 58, -15);
  const FollowRun r = follow(sim, path, 0.0);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  EXPECT_LE(r.max_cross, kCurvedTolerance);
  EXPECT_LE((r.end - path.back()).norm(), 2.0 + 1e-9);
}

TEST(Controller, FollowsADescentWithinTheClimbLimit)
{
  // 20 m down over 100 m: slope 0.2 rad < max_pitch 0.35; depth rate 1.5*0.2 = 0.3 < 0.5
  Simulator sim(mission(0, 0, -10, 0), SimConfig());
  const std::vector<Eigen::Vector3d> path = {{0, 0, -10}, {100, 0, -30}, {160, 0, -30}};
  const FollowRun r = follow(sim, path, 0.0);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  EXPECT_LE(r.max_cross, kStraightTolerance);
  EXPECT_LE(r.max_vertical, 1.0);
  EXPECT_NEAR(r.end.z(), -30.0, 0.5);
}

TEST(Controller, ReachesAPointBehindWithoutOrbiting)
{
  // the goal is 6 m behind the vehicle (inside its turning circles)
  Simulator sim(mission(0, 0, -10, 0), SimConfig());
  const FollowRun r = follow(sim, {{-6, 1, -10}}, 1e9);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  EXPECT_LE((r.end - Eigen::Vector3d(-6, 1, -10)).norm(), 2.0 + 1e-9);
  EXPECT_LT(r.report.elapsed, 120.0);  // sim seconds: it did not circle for ever
}

TEST(Controller, ALegBehindTakesItsLengthOverTheSpeed)
{
  // the leg starts 135 degrees off the heading: the vehicle moves along it at its
  // speed while it turns (no stop to turn on the spot, no loop), so the leg takes
  // its length over the speed, as the heading-free navigation costs say
  Simulator sim(mission(0, 0, -10, 0), SimConfig());
  const Eigen::Vector3d goal(-30, 30, -10);
  const FollowRun r = follow(sim, {{0, 0, -10}, goal}, 1e9);
  ASSERT_EQ(r.report.status, TaskStatus::Succeeded) << r.report.message;
  const double planned = (goal - Eigen::Vector3d(0, 0, -10)).norm() / 1.5;
  EXPECT_LE(r.report.elapsed, planned + 0.1);
  EXPECT_GE(r.report.elapsed, planned - 2.0 / 1.5 - 0.1);  // arrival within acceptance_radius (2 m)
  // it ends facing along the leg
  EXPECT_NEAR(wrapAngle(sim.vehicle(0).eta(5) - 3.0 * M_PI / 4.0), 0.0, 0.06);
  EXPECT_LE(r.max_cross, kStraightTolerance);
}

TEST(Controller, ReportsProgressAndRejectsBadPaths)
{
  Simulator sim(mission(0, 0, -10, 0), SimConfig());
  const auto s = sim.followPath("auv1", {{0, 0, -10}, {100, 0, -10}});
  sim.advance(30.0);
  const TaskReport* r = sim.report(s.id);
  ASSERT_EQ(r->status, TaskStatus::Running);
  EXPECT_GT(r->progress, 0.3);
  EXPECT_LT(r->progress, 0.6);
  EXPECT_NEAR(r->distance_remaining, 100.0 * (1.0 - r->progress), 1e-6);
  EXPECT_EQ(sim.mode(0), "following");
  // a new task preempts the running one
  const auto s2 = sim.followPath("auv1", {{0, 0, -10}});
  EXPECT_EQ(sim.report(s.id)->status, TaskStatus::Preempted);
  EXPECT_TRUE(sim.cancel("auv1"));
  EXPECT_EQ(sim.report(s2.id)->status, TaskStatus::Preempted);
  EXPECT_FALSE(sim.followPath("auv1", {}).accepted);
  EXPECT_FALSE(sim.followPath("auv1", {{0, 0, 5}}).accepted);      // above the surface
  EXPECT_FALSE(sim.followPath("auv1", {{0, 0, -500}}).accepted);   // below the seabed
  EXPECT_FALSE(sim.followPath("nobody", {{0, 0, -10}}).accepted);
}

TEST(Controller, FailedVehicleStopsAndRefusesTasks)
{
  Simulator sim(mission(0, 0, -10, 0), SimConfig());
  const auto s = sim.followPath("auv1", {{0, 0, -10}, {100, 0, -10}});
  sim.advance(10.0);
  const auto out = sim.failVehicle("auv1", "thruster fault");
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(sim.report(s.id)->status, TaskStatus::Failed);
  EXPECT_EQ(sim.report(s.id)->message, "vehicle failed: thruster fault");
  const double x = sim.vehicle(0).eta(0);
  sim.advance(10.0);
  EXPECT_DOUBLE_EQ(sim.vehicle(0).eta(0), x);
  EXPECT_EQ(sim.mode(0), "failed");
  EXPECT_FALSE(sim.followPath("auv1", {{0, 0, -10}}).accepted);
  EXPECT_FALSE(sim.failVehicle("auv1", "again").ok);
  EXPECT_FALSE(sim.failVehicle("nobody", "x").ok);
}
