/// \file test_nav_core.cpp
/// \brief gtests of the ROS-free navigation core (auv_nav_core): every returned path is
///        checked pose by pose, independently of the planner's own checks.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/util/Console.h>

#include "auv_sim/mission.h"
#include "auv_sim/navigation.h"
#include "auv_sim/navigation_mission.h"

using namespace auv_sim::nav;

namespace
{
constexpr double kRes = 0.5;  // interpolation step of the checked poses, m

double wrap(double a)
{
  return std::atan2(std::sin(a), std::cos(a));
}

NavWorld openWorld()
{
  NavWorld w;
  w.seabed_z = -60.0;
  w.safety_margin = 2.0;
  w.seabed_clearance = 1.0;
  w.surface_clearance = 0.0;
  return w;
}

Cylinder cyl(const std::string& name, double x, double y, double r, double z_top)
{
  Cylinder c;
  c.name = name;
  c.x = x;
  c.y = y;
  c.radius = r;
  c.z_top = z_top;
  return c;
}

NavVehicle auv()
{
  return NavVehicle{ "auv", 1.5, 8.0, 0.35 };
}

/// Independent check of a path's dense poses: endpoints, continuity, heading along the
/// motion, curvature <= 1 / R, climb <= max_pitch, depth bounds, and clearance from
/// every cylinder + margin.  Returns "" when all hold, else the first violation.
std::string checkPath(const NavWorld& w, const NavVehicle& v, const PlanResult& r, const NavPose& start,
                      const NavPose& goal)
{
  const std::vector<PathPose> poses = Navigator::interpolate(r.path, kRes);
  if (poses.empty())
    return "no poses";
  auto near = [](const PathPose& p, const NavPose& q) {
    return std::hypot(p.x - q.x, p.y - q.y) < 1e-3 && std::fabs(p.z - q.z) < 1e-3 &&
           std::fabs(wrap(p.yaw - q.yaw)) < 1e-3;
  };
  if (!near(poses.front(), start))
    return "does not start at the start";
  if (!near(poses.back(), goal))
    return "does not end at the goal";
  if (std::fabs(poses.back().s - r.length) > 1e-6)
    return "length differs from the arc length of the poses";
  const double tan_p = std::tan(v.max_pitch);
  for (std::size_t i = 0; i < poses.size(); ++i)
  {
    const PathPose& p = poses[i];
    if (p.z < w.seabed_z + w.seabed_clearance - 1e-9 || p.z > -w.surface_clearance + 1e-9)
      return "pose " + std::to_string(i) + " outside the depth bounds";
    for (const Cylinder& c : w.cylinders)
      if (p.z < c.z_top + w.safety_margin && std::hypot(p.x - c.x, p.y - c.y) < c.radius + w.safety_margin - 1e-6)
        return "pose " + std::to_string(i) + " inside the margin of " + c.name;
    if (std::fabs(p.climb) > v.max_pitch + 1e-9)
      return "pose " + std::to_string(i) + " climb angle above max_pitch";
    if (i == 0)
      continue;
    const PathPose& q = poses[i - 1];
    const double chord = std::hypot(p.x - q.x, p.y - q.y);
    const double step3 = std::hypot(chord, p.z - q.z);
    if (step3 > kRes + 1e-6)
      return "gap between poses " + std::to_string(i - 1) + " and " + std::to_string(i);
    if (std::fabs(p.z - q.z) > tan_p * chord * 1.001 + 1e-9)  // chord < arc on turns
      return "steeper than max_pitch between poses " + std::to_string(i - 1) + " and " + std::to_string(i);
    // Curvature: heading change over a chord of an arc of radius >= R is <= chord / R (+ tiny chord/arc slack).
    if (std::fabs(wrap(p.yaw - q.yaw)) > chord / v.turning_radius * 1.001 + 1e-9)
      return "turn tighter than the turning radius at pose " + std::to_string(i);
    if (chord > 1e-3)
    {
      const double dir = std::atan2(p.y - q.y, p.x - q.x);
      const double mid = q.yaw + wrap(p.yaw - q.yaw) / 2;
      if (std::cos(wrap(dir - mid)) < 0.999)
        return "heading not along the motion at pose " + std::to_string(i);
    }
  }
  return "";
}

class NavCore : public ::testing::Test
{
protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }
};

}  // namespace

TEST_F(NavCore, PrimitivesAndDubinsEndWhereTheySay)
{
  const NavPose o{ 0, 0, -10, 0 };
  const NavPose l = advance(o, Primitive{ 'L', M_PI / 2 * 8.0, 0.0 }, 8.0, M_PI / 2 * 8.0);
  EXPECT_NEAR(l.x, 8.0, 1e-12);
  EXPECT_NEAR(l.y, 8.0, 1e-12);
  EXPECT_NEAR(l.yaw, M_PI / 2, 1e-12);
  const NavPose rr = advance(o, Primitive{ 'R', M_PI * 8.0, -4.0 }, 8.0, M_PI * 8.0);
  EXPECT_NEAR(rr.x, 0.0, 1e-12);
  EXPECT_NEAR(rr.y, -16.0, 1e-12);
  EXPECT_NEAR(rr.z, -14.0, 1e-12);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50), a(-M_PI, M_PI), z(-50, -5);
  for (int k = 0; k < 200; ++k)
  {
    const NavPose s{ u(rng), u(rng), z(rng), a(rng) }, g{ u(rng), u(rng), z(rng), a(rng) };
    const NavPath p = dubinsPath(s, g, 8.0);
    const NavPose e = p.end();
    EXPECT_NEAR(e.x, g.x, 1e-6);
    EXPECT_NEAR(e.y, g.y, 1e-6);
    EXPECT_NEAR(e.z, g.z, 1e-6);
    EXPECT_NEAR(wrap(e.yaw - g.yaw), 0.0, 1e-6);
    EXPECT_GE(p.horizontalLength(), std::hypot(g.x - s.x, g.y - s.y) - 1e-9);
    EXPECT_LE(p.primitives.size(), 3u);
  }
}

TEST_F(NavCore, DubinsLengthsMatchOmplOnGenericInputs)
{
  ompl::base::DubinsStateSpace space(8.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-80, 80), ang(-M_PI, M_PI);
  auto* s1 = space.allocState()->as<ompl::base::SE2StateSpace::StateType>();
  auto* s2 = space.allocState()->as<ompl::base::SE2StateSpace::StateType>();
  for (int k = 0; k < 300; ++k)
  {
    const NavPose p{ u(rng), u(rng), 0, ang(rng) }, q{ u(rng), u(rng), 0, ang(rng) };
    s1->setXY(p.x, p.y);
    s1->setYaw(p.yaw);
    s2->setXY(q.x, q.y);
    s2->setYaw(q.yaw);
    EXPECT_NEAR(dubinsPath(p, q, 8.0).horizontalLength(), space.distance(s1, s2), 1e-6) << k;
  }
  space.freeState(s1);
  space.freeState(s2);
  // Degenerate inputs our implementation must handle: straight ahead, same point.
  EXPECT_NEAR(dubinsPath(NavPose{ 0, 0, 0, 0 }, NavPose{ 10, 0, 0, 0 }, 8.0).horizontalLength(), 10.0, 1e-9);
  EXPECT_NEAR(dubinsPath(NavPose{ 0, 0, 0, 1 }, NavPose{ 0, 0, 0, 1 }, 8.0).horizontalLength(), 0.0, 1e-9);
  EXPECT_NEAR(dubinsPath(NavPose{ 0, 0, 0, 0 }, NavPose{ 0, 0, 0, M_PI }, 8.0).horizontalLength(),
              8.0 * 7.0 * M_PI / 3.0, 1e-6) << "a U-turn on the spot is a CCC loop of 7 pi R / 3";
}

TEST_F(NavCore, DirectCaseUsesNoSampling)
{
  Navigator nav(openWorld(), NavConfig{});
  const NavVehicle v = auv();
  const NavPose s{ 0, 0, -10, 0 }, g{ 100, 0, -20, 0 };
  const PlanResult r = nav.plan(v, s, g);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.method, PlanMethod::DIRECT);
  EXPECT_NEAR(r.length, std::hypot(100.0, 10.0), 1e-9);
  EXPECT_NEAR(r.duration, r.length / v.speed, 1e-12);
  EXPECT_EQ(checkPath(nav.world(), v, r, s, g), "");

  // A turn with a gentle depth change is still direct.
  const NavPose g2{ 40, 50, -25, M_PI };
  const PlanResult r2 = nav.plan(v, s, g2);
  ASSERT_TRUE(r2.ok()) << r2.message;
  EXPECT_EQ(r2.method, PlanMethod::DIRECT);
  EXPECT_EQ(checkPath(nav.world(), v, r2, s, g2), "");
  EXPECT_EQ(nav.stats().sampler_runs, 0);
}

TEST_F(NavCore, StraightLineBlockedByAStructureFindsADetourOverSeveralSeeds)
{
  NavWorld w = openWorld();
  w.cylinders.push_back(cyl("bop", 50, 0, 5, -10));  // tall: reaches 8 m below the surface with margin
  const NavVehicle v = auv();
  const NavPose s{ 0, 0, -30, 0 }, g{ 100, 0, -30, 0 };
  for (std::uint32_t seed = 1; seed <= 8; ++seed)
  {
    NavConfig cfg;
    cfg.seed = seed;
    cfg.exact_motion_check = seed % 2 == 0;  // half with OMPL-style discrete state checks
    Navigator nav(w, cfg);
    const PlanResult r = nav.plan(v, s, g, 2.0);
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.method, PlanMethod::SAMPLED);
    EXPECT_EQ(nav.stats().sampler_runs, 1);
    EXPECT_GT(r.length, 100.0);
    EXPECT_LT(r.length, 200.0) << "shortcut should leave a reasonable detour";
    EXPECT_EQ(checkPath(w, v, r, s, g), "") << "seed " << seed;
  }
}

TEST_F(NavCore, RandomWorldsPathsAvoidEveryStructureAndRespectLimits)
{
  const NavVehicle v = auv();
  int ok = 0, total = 0, sampled = 0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 200), rad(3, 8), top(-50, -5), a(-M_PI, M_PI), z(-55, -2);
    NavWorld w = openWorld();
    while (w.cylinders.size() < 6)
    {
      const Cylinder c = cyl("bop" + std::to_string(w.cylinders.size()), u(rng), u(rng), rad(rng), top(rng));
      bool apart = true;
      for (const Cylinder& o : w.cylinders)
        apart = apart && std::hypot(c.x - o.x, c.y - o.y) > c.radius + o.radius + 30;
      if (apart)
        w.cylinders.push_back(c);
    }
    NavConfig cfg;
    cfg.seed = seed;
    Navigator nav(w, cfg);
    for (int k = 0; k < 12; ++k)
    {
      NavPose s{ u(rng), u(rng), z(rng), a(rng) }, g{ u(rng), u(rng), z(rng), a(rng) };
      if (!nav.isValid(s.x, s.y, s.z) || !nav.isValid(g.x, g.y, g.z))
        continue;
      ++total;
      const PlanResult r = nav.plan(v, s, g, 1.0);
      if (!r.ok())
      {
        EXPECT_EQ(r.status, NavStatus::NO_PATH) << r.message;
        EXPECT_LT(r.length, 0.0);
        continue;
      }
      ++ok;
      sampled += r.method == PlanMethod::SAMPLED;
      EXPECT_GE(r.length, std::hypot(std::hypot(g.x - s.x, g.y - s.y), g.z - s.z) - 1e-9);
      EXPECT_EQ(checkPath(w, v, r, s, g), "") << "seed " << seed << " query " << k << " " << toString(r.method);
    }
  }
  EXPECT_GT(total, 30);
  EXPECT_GE(ok, total * 9 / 10) << ok << " of " << total;
  EXPECT_GT(sampled, 0) << "the random worlds should exercise the sampler";
}

TEST_F(NavCore, TooSteepForTheDubinsLengthUsesAHelixWithinTheClimbLimit)
{
  Navigator nav(openWorld(), NavConfig{});
  const NavVehicle v = auv();
  const NavPose s{ 0, 0, -5, 0 }, g{ 20, 0, -50, 0 };
  const PlanResult r = nav.plan(v, s, g);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.method, PlanMethod::HELIX);
  EXPECT_GE(r.length, 45.0 / std::sin(v.max_pitch) - 1e-6);
  EXPECT_EQ(checkPath(nav.world(), v, r, s, g), "");
  EXPECT_EQ(nav.stats().sampler_runs, 0);

  // A helix that would hit a structure beside the start is not used; the result,
  // whatever it is, still respects every limit.
  NavWorld w = openWorld();
  w.cylinders.push_back(cyl("left", 0, 10, 3, -5));
  w.cylinders.push_back(cyl("right", 0, -10, 3, -5));
  Navigator nav2(w, NavConfig{});
  const PlanResult r2 = nav2.plan(v, s, g, 2.0);
  if (r2.ok())
  {
    EXPECT_EQ(checkPath(w, v, r2, s, g), "") << toString(r2.method);
  }
  else
  {
    EXPECT_EQ(r2.status, NavStatus::NO_PATH);
  }
}

TEST_F(NavCore, UnreachableEndpointsAreReportedNotStraightLined)
{
  NavWorld w = openWorld();
  w.cylinders.push_back(cyl("bop", 50, 0, 5, -40));
  Navigator nav(w, NavConfig{});
  const NavVehicle v = auv();
  const NavPose s{ 0, 0, -30, 0 };
  const PlanResult inside = nav.plan(v, s, NavPose{ 50, 3, -45, 0 });
  EXPECT_EQ(inside.status, NavStatus::INVALID_GOAL);
  EXPECT_NE(inside.message.find("bop"), std::string::npos) << inside.message;
  EXPECT_LT(inside.length, 0.0);
  EXPECT_LT(inside.duration, 0.0);
  const PlanResult margin = nav.plan(v, s, NavPose{ 50, 6.5, -45, 0 });  // within radius + margin
  EXPECT_EQ(margin.status, NavStatus::INVALID_GOAL);
  EXPECT_TRUE(nav.plan(v, s, NavPose{ 50, 3, -37.5, 0 }).ok()) << "above the top + margin is free";
  EXPECT_EQ(nav.plan(v, s, NavPose{ 100, 0, -59.5, 0 }).status, NavStatus::INVALID_GOAL) << "below seabed clearance";
  EXPECT_EQ(nav.plan(v, s, NavPose{ 100, 0, -70, 0 }).status, NavStatus::INVALID_GOAL) << "below the seabed";
  EXPECT_EQ(nav.plan(v, NavPose{ 0, 0, 1, 0 }, s).status, NavStatus::INVALID_START) << "above the surface";
  EXPECT_EQ(nav.plan(NavVehicle{ "bad", 1.0, 0.0, 0.3 }, s, NavPose{ 10, 0, -30, 0 }).status,
            NavStatus::INVALID_VEHICLE);

  // In a matrix an invalid point makes its row and column unreachable (-1), nothing else.
  const std::vector<NavPoint> pts{ { 0, 0, -30 }, { 100, 0, -30 }, { 50, 0, -45 }, { 0, 100, -70 }, { 100, 100, -20 } };
  const MatrixResult m = nav.distanceMatrix(v, pts);
  ASSERT_EQ(m.n, 5u);
  EXPECT_EQ(m.unreachable, 2 * 4 + 2 * 4 - 2);
  EXPECT_EQ(m.invalid_points.size(), 2u);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j)
    {
      const bool bad = i == 2 || i == 3 || j == 2 || j == 3;
      if (bad)
      {
        EXPECT_EQ(m.lengths[i * 5 + j], -1.0) << i << "," << j;
        EXPECT_EQ(m.durations[i * 5 + j], -1.0) << i << "," << j;
      }
      else
        EXPECT_GE(m.lengths[i * 5 + j], 0.0) << i << "," << j;
    }
}

TEST_F(NavCore, NoPathWithinBudgetIsUnreachable)
{
  // The goal is valid but walled in by a ring of tall structures: the sampler cannot
  // reach it, and the answer is NO_PATH, never a straight line.
  NavWorld w = openWorld();
  for (int k = 0; k < 16; ++k)
  {
    const double a = 2 * M_PI * k / 16;
    w.cylinders.push_back(cyl("ring" + std::to_string(k), 100 + 20 * std::cos(a), 20 * std::sin(a), 4, -2));
  }
  w.surface_clearance = 0.5;  // and the ring reaches above the highest valid depth
  Navigator nav(w, NavConfig{});
  const PlanResult r = nav.plan(auv(), NavPose{ 0, 0, -30, 0 }, NavPose{ 100, 0, -30, 0 }, 0.3);
  EXPECT_EQ(r.status, NavStatus::NO_PATH);
  EXPECT_LT(r.length, 0.0);
  const MatrixResult m = nav.distanceMatrix(auv(), { { 0, 0, -30 }, { 100, 0, -30 } }, 0.3);
  EXPECT_EQ(m.unreachable, 2);
  EXPECT_EQ(m.lengths[1], -1.0);
  EXPECT_EQ(m.lengths[2], -1.0);
}

TEST_F(NavCore, MatrixEntriesAreAtLeastTheStraightLineAndDurationsAreLengthOverSpeed)
{
  NavWorld w = openWorld();
  w.cylinders.push_back(cyl("bop1", 60, 30, 5, -30));
  w.cylinders.push_back(cyl("bop2", 150, 80, 4, -20));
  Navigator nav(w, NavConfig{});
  const NavVehicle v{ "auv2", 1.2, 6.0, 0.3 };
  std::vector<NavPoint> pts{ { 0, 0, -10 },  { 120, 60, -45 }, { 60, 0, -40 },  { 60, 60, -35 },
                             { 200, 100, -5 }, { 150, 60, -50 }, { 10, 5, -50 } };
  const MatrixResult m = nav.distanceMatrix(v, pts);
  const std::size_t n = pts.size();
  EXPECT_EQ(m.unreachable, 0);
  EXPECT_GT(m.sampled, 0) << "points 2 -> 3 are blocked by bop1";
  EXPECT_GT(m.helix, 0) << "points 0 -> 6 are too steep for a straight dive";
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
    {
      const double straight = std::hypot(std::hypot(pts[j].x - pts[i].x, pts[j].y - pts[i].y), pts[j].z - pts[i].z);
      const double l = m.lengths[i * n + j];
      if (i == j)
      {
        EXPECT_EQ(l, 0.0);
        EXPECT_EQ(m.durations[i * n + j], 0.0);
        continue;
      }
      EXPECT_GE(l, straight - 1e-9) << i << "->" << j;
      EXPECT_NEAR(m.durations[i * n + j], l / v.speed, 1e-9) << i << "->" << j;
    }
  EXPECT_GT(m.lengths[2 * n + 3], 60.0 + 1.0) << "the blocked pair detours";
  // Asymmetric where headings matter, consistent with single queries, and cached.
  const MatrixResult again = nav.distanceMatrix(v, pts);
  EXPECT_EQ(again.cache_hits, static_cast<int>(n * (n - 1)));
  EXPECT_EQ(again.lengths, m.lengths);
}

TEST_F(NavCore, SameSeedSamePathAndCacheHits)
{
  NavWorld w = openWorld();
  w.cylinders.push_back(cyl("bop", 50, 0, 5, -10));
  const NavPose s{ 0, 0, -30, 0 }, g{ 100, 5, -35, 0.3 };
  NavConfig cfg;
  cfg.seed = 42;
  Navigator a(w, cfg), b(w, cfg);
  // Plan something else first in `b`: a query's result must not depend on history.
  (void)b.plan(auv(), NavPose{ 0, 50, -20, 0 }, NavPose{ 100, -40, -25, 1.0 });
  const PlanResult ra = a.plan(auv(), s, g, 2.0);
  const PlanResult rb = b.plan(auv(), s, g, 2.0);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << " / " << rb.message;
  EXPECT_EQ(ra.method, PlanMethod::SAMPLED);
  ASSERT_EQ(ra.path.primitives.size(), rb.path.primitives.size());
  for (std::size_t k = 0; k < ra.path.primitives.size(); ++k)
  {
    EXPECT_EQ(ra.path.primitives[k].type, rb.path.primitives[k].type);
    EXPECT_DOUBLE_EQ(ra.path.primitives[k].length_h, rb.path.primitives[k].length_h);
    EXPECT_DOUBLE_EQ(ra.path.primitives[k].dz, rb.path.primitives[k].dz);
  }
  EXPECT_DOUBLE_EQ(ra.length, rb.length);
  EXPECT_FALSE(ra.cached);
  const PlanResult again = a.plan(auv(), s, g, 2.0);
  EXPECT_TRUE(again.cached);
  EXPECT_DOUBLE_EQ(again.length, ra.length);
  a.clearCache();
  const PlanResult fresh = a.plan(auv(), s, g, 2.0);
  EXPECT_FALSE(fresh.cached);
  EXPECT_DOUBLE_EQ(fresh.length, ra.length);
}

TEST_F(NavCore, TestMissionWaypointsFromTheMissionFile)
{
  const auv_sim::Mission mission = auv_sim::loadMission(std::string(AUV_SIM_CONFIG_DIR) + "/test_mission.yaml");
  const NavWorld w = navWorld(mission);
  ASSERT_EQ(w.cylinders.size(), mission.structures.size());
  EXPECT_DOUBLE_EQ(w.cylinders[0].z_top, mission.seabed_z + mission.structures[0].height);
  Navigator nav(w, NavConfig{});
  std::vector<NavPoint> pts;
  for (const auv_sim::Waypoint& p : mission.waypoints)
    pts.push_back(NavPoint{ p.x, p.y, p.z });
  for (const auv_sim::VehicleSpec& spec : mission.vehicles)
  {
    const NavVehicle v = navVehicle(spec);
    const MatrixResult m = nav.distanceMatrix(v, pts);
    EXPECT_EQ(m.unreachable, 0) << spec.name;
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = 0; j < pts.size(); ++j)
        if (i != j)
        {
          const NavPoint &a = pts[i], &b = pts[j];
          EXPECT_GE(m.lengths[i * pts.size() + j], std::hypot(std::hypot(b.x - a.x, b.y - a.y), b.z - a.z) - 1e-9);
          const double yaw = std::atan2(b.y - a.y, b.x - a.x);
          const NavPose s{ a.x, a.y, a.z, yaw }, g{ b.x, b.y, b.z, yaw };
          const PlanResult r = nav.plan(v, s, g);
          ASSERT_TRUE(r.ok()) << spec.name << " " << i << "->" << j << ": " << r.message;
          EXPECT_EQ(checkPath(w, v, r, s, g), "") << spec.name << " " << i << "->" << j;
        }
  }
}

TEST_F(NavCore, DenseWorldMatricesOnlyContainValidPathsOverSeveralSeeds)
{
  // Like navigation_bench --area 300 --structures 25: many blocked and steep pairs.
  const NavVehicle v = auv();
  for (std::uint32_t seed = 1; seed <= 3; ++seed)
  {
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> u(0, 300), rad(3, 8), height(10, 40), z(-57, -1);
    NavWorld w = openWorld();
    for (int tries = 0; w.cylinders.size() < 25 && tries < 100000; ++tries)
    {
      const Cylinder c = cyl("bop" + std::to_string(w.cylinders.size()), u(rng), u(rng), rad(rng), -60 + height(rng));
      bool apart = true;
      for (const Cylinder& o : w.cylinders)
        apart = apart && std::hypot(c.x - o.x, c.y - o.y) > c.radius + o.radius + 4 + 4 * v.turning_radius;
      if (apart)
        w.cylinders.push_back(c);
    }
    NavConfig cfg;
    cfg.seed = seed;
    Navigator nav(w, cfg);
    std::vector<NavPoint> pts;
    while (pts.size() < 20)
    {
      const NavPoint p{ u(rng), u(rng), z(rng) };
      bool clear = true;
      for (const Cylinder& c : w.cylinders)
        clear = clear && (p.z >= c.z_top + w.safety_margin ||
                          std::hypot(p.x - c.x, p.y - c.y) > c.radius + w.safety_margin + v.turning_radius + 2);
      if (clear)
        pts.push_back(p);
    }
    const MatrixResult m = nav.distanceMatrix(v, pts, 0.5);
    EXPECT_LE(m.unreachable, 380 / 50) << "seed " << seed;
    EXPECT_GT(m.sampled + m.helix, 0);
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = 0; j < pts.size(); ++j)
      {
        if (i == j)
          continue;
        const NavPoint &a = pts[i], &b = pts[j];
        const double yaw = std::atan2(b.y - a.y, b.x - a.x);
        const NavPose s{ a.x, a.y, a.z, yaw }, g{ b.x, b.y, b.z, yaw };
        const PlanResult r = nav.plan(v, s, g, 0.5);  // from the cache: the matrix's own path
        ASSERT_TRUE(r.cached);
        EXPECT_EQ(r.ok() ? r.length : -1.0, m.lengths[i * pts.size() + j]);
        if (r.ok())
        {
          EXPECT_EQ(checkPath(w, v, r, s, g), "") << "seed " << seed << " " << i << "->" << j << " "
                                                  << toString(r.method);
        }
      }
  }
}
