/// \file test_allocation_core.cpp
/// \brief gtests of the DHRTA allocation core (Carreno et al., ICAPS 2020):
/// the paper's Fig. 3 example, capability filtering, the Hungarian assignment
/// against brute force, k-means edge cases, incremental GA == naive GA,
/// the improvement phase, bad input, unallocated goals.

#include "dhrta/allocation.h"
#include "dhrta/distance_matrix.h"
#include "dhrta/random_mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>

using namespace dhrta;

namespace
{
const double kInf = std::numeric_limits<double>::infinity();

Goal goal(const std::string& name, double x, double y, const std::string& cap, double duration)
{
  Goal g;
  g.name = name;
  g.waypoint = "wp_" + name;
  g.position = {x, y, 0.0};
  g.capability = cap;
  g.duration = duration;
  return g;
}

Robot robot(const std::string& name, std::vector<std::string> caps, double x = 0.0, double y = 0.0)
{
  Robot r;
  r.name = name;
  r.capabilities = std::move(caps);
  r.start = {x, y, 0.0};
  r.speed = 1.0;
  return r;
}

RobotAllocation at(std::size_t goal, double makespan)
{
  RobotAllocation ra;
  ra.goals = {goal};
  ra.position = {Location::Kind::kGoal, goal};
  ra.makespan = makespan;
  return ra;
}

std::size_t locId(const Location& l, std::size_t goals)
{
  return l.kind == Location::Kind::kStart ? goals + l.index : l.index;
}

/// Every goal exactly once over robots + unallocated, each with a capable robot.
void expectConsistent(const Mission& m, const std::vector<RobotAllocation>& robots,
                      const std::vector<Unallocated>& unallocated)
{
  std::vector<int> seen(m.goals.size(), 0);
  for (std::size_t r = 0; r < robots.size(); ++r)
    for (std::size_t g : robots[r].goals)
    {
      ASSERT_LT(g, m.goals.size());
      ++seen[g];
      EXPECT_TRUE(capable(m.robots[r], m.goals[g])) << m.goals[g].name << " on " << m.robots[r].name;
    }
  for (const Unallocated& u : unallocated)
    ++seen[u.goal];
  for (std::size_t g = 0; g < seen.size(); ++g)
    EXPECT_EQ(seen[g], 1) << "goal " << m.goals[g].name;
}

double maxMakespan(const std::vector<RobotAllocation>& s)
{
  double m = 0.0;
  for (const auto& r : s)
    m = std::max(m, r.makespan);
  return m;
}
}  // namespace

// ---------------------------------------------------------------- paper, Fig. 3

TEST(PaperExample, Figure3GoalAllocation)
{
  // auv1 and auv2 are at their RD first goals f1, f2 with m(auv1)=9, m(auv2)=8.
  // Closest remaining goal of auv1: gx (duration 15, 4 away); of auv2: gy
  // (duration 10, 2 away).
  Mission m;
  m.robots = {robot("auv1", {"a", "b"}), robot("auv2", {"a", "b"})};
  m.goals = {goal("f1", 0, 0, "a", 5), goal("f2", 0, 0, "a", 4), goal("gx", 0, 0, "b", 15),
             goal("gy", 0, 0, "b", 10)};
  std::map<std::pair<std::size_t, std::size_t>, double> t;  // (from goal, to goal) -> travel
  t[{0, 2}] = 4;
  t[{0, 3}] = 50;
  t[{1, 2}] = 60;
  t[{1, 3}] = 2;
  t[{3, 2}] = 60;
  t[{2, 3}] = 60;
  TravelTimeFn travel = [&](std::size_t, const Location& from, const Location& to) {
    auto it = t.find({locId(from, 4), locId(to, 4)});
    return it == t.end() ? 1000.0 : it->second;
  };
  const double gamma = 0.45;
  EXPECT_DOUBLE_EQ(goalCost(gamma, 9, 15, 4), gamma * (9 + 15) + (1 - gamma) * 4);
  EXPECT_DOUBLE_EQ(goalCost(gamma, 8, 10, 2), gamma * (8 + 10) + (1 - gamma) * 2);
  EXPECT_LT(goalCost(gamma, 8, 10, 2), goalCost(gamma, 9, 15, 4));
  EXPECT_EQ(goalCost(gamma, 8, 10, kInf), kInf);

  AllocationConfig cfg;
  cfg.gamma = gamma;
  std::vector<RobotAllocation> state = {at(0, 9), at(1, 8)};
  std::vector<Unallocated> un;
  ASSERT_TRUE(goalAllocation(m, cfg, travel, &state, &un).ok);
  EXPECT_TRUE(un.empty());
  // Round 1: auv2 takes gy, m(auv2) = 8 + 10 + 2 = 20 (auv1 unchanged).
  ASSERT_EQ(state[1].goals, (std::vector<std::size_t>{1, 3}));
  EXPECT_DOUBLE_EQ(state[1].makespan, 20.0);
  EXPECT_DOUBLE_EQ(state[1].travel, 2.0);
  EXPECT_EQ(state[1].position.kind, Location::Kind::kGoal);
  EXPECT_EQ(state[1].position.index, 3u);
  // Round 2: gx costs auv1 gamma(9+15)+(1-gamma)4 = 13, auv2 gamma(20+15)+(1-gamma)60.
  ASSERT_EQ(state[0].goals, (std::vector<std::size_t>{0, 2}));
  EXPECT_DOUBLE_EQ(state[0].makespan, 9.0 + 4.0 + 15.0);

  // Same with the naive GA.
  std::vector<RobotAllocation> naive = {at(0, 9), at(1, 8)};
  ASSERT_TRUE(goalAllocationNaive(m, cfg, travel, &naive, &un).ok);
  EXPECT_EQ(naive[0].goals, state[0].goals);
  EXPECT_EQ(naive[1].goals, state[1].goals);
}

TEST(PaperExample, Figure3RobotDistribution)
{
  // Region 1 (near x=0): each AUV can do 4 goals; region 2 (near x=1000):
  // auv1 6, auv2 5.  Max sum: auv1 -> region 2, auv2 -> region 1 (10 > 9).
  Mission m;
  m.robots = {robot("auv1", {"c1", "c2"}, 500, 0), robot("auv2", {"c1", "c3"}, 500, 0)};
  int n = 0;
  auto add = [&](double x, const std::string& cap) {
    const std::string name = "g" + std::to_string(n);
    m.goals.push_back(goal(name, x, (n % 3) * 10.0, cap, 10));
    ++n;
  };
  add(0, "c1"), add(5, "c1"), add(10, "c1"), add(15, "c2"), add(20, "c3");
  add(1000, "c1"), add(1005, "c1"), add(1010, "c1"), add(1015, "c1"), add(1020, "c1"), add(990, "c2");
  AllocationConfig cfg;
  Distribution d;
  ASSERT_TRUE(robotsDistribution(m, cfg, euclideanTravelTime(m), &d).ok);
  ASSERT_EQ(d.centroids.size(), 2u);
  const int r1 = d.goal_region[0], r2 = d.goal_region[5];
  ASSERT_NE(r1, r2);
  for (int g = 0; g < 5; ++g)
    EXPECT_EQ(d.goal_region[g], r1);
  for (int g = 5; g < 11; ++g)
    EXPECT_EQ(d.goal_region[g], r2);
  EXPECT_EQ(d.weights[0][r1], 4);
  EXPECT_EQ(d.weights[1][r1], 4);
  EXPECT_EQ(d.weights[0][r2], 6);
  EXPECT_EQ(d.weights[1][r2], 5);
  EXPECT_EQ(d.robot_region[0], r2);
  EXPECT_EQ(d.robot_region[1], r1);
  // Closest goal of its region each can do: auv1 at x=500 -> g10 (x=990, c2);
  // auv2 -> g4 (x=20, c3).
  EXPECT_EQ(d.first_goal[0], 10);
  EXPECT_EQ(d.first_goal[1], 4);

  Allocation a;
  cfg.improve = false;  // the improvement phase may reorder
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &a).ok);
  expectConsistent(m, a.robots, a.unallocated);
  EXPECT_TRUE(a.unallocated.empty());
  EXPECT_EQ(a.robots[0].goals.front(), 10u);  // GA starts after RD's first goal
  EXPECT_EQ(a.robots[1].goals.front(), 4u);
}

// ---------------------------------------------------------------- capabilities

TEST(Capability, FilteringAndReasons)
{
  Robot r = robot("r", {"take-image", "inspect-valve"});
  EXPECT_TRUE(capable(r, goal("a", 0, 0, "take-image", 1)));
  EXPECT_TRUE(capable(r, goal("b", 0, 0, "", 1)));  // '' = any robot
  EXPECT_FALSE(capable(r, goal("c", 0, 0, "take-rock-sample", 1)));

  Mission m;
  m.robots = {robot("cam", {"take-image"}, 0, 0), robot("valve", {"inspect-valve"}, 100, 0)};
  m.goals = {goal("img1", 100, 0, "take-image", 10), goal("v1", 0, 0, "inspect-valve", 25),
             goal("rock", 50, 0, "take-rock-sample", 30), goal("any", 50, 5, "", 1),
             goal("img2", 90, 0, "take-image", 10)};
  Allocation a;
  ASSERT_TRUE(allocate(m, AllocationConfig(), euclideanTravelTime(m), &a).ok);
  expectConsistent(m, a.robots, a.unallocated);
  ASSERT_EQ(a.unallocated.size(), 1u);
  EXPECT_EQ(a.unallocated[0].goal, 2u);
  EXPECT_EQ(a.unallocated[0].reason, "no robot has capability 'take-rock-sample'");
  auto holds = [&](std::size_t r, std::size_t g) {
    return std::count(a.robots[r].goals.begin(), a.robots[r].goals.end(), g) == 1;
  };
  EXPECT_TRUE(holds(0, 0));
  EXPECT_TRUE(holds(0, 4));
  EXPECT_TRUE(holds(1, 1));
}

TEST(Unallocated, UnreachableGoalsReportedOthersAllocated)
{
  Mission m = randomMission(30, 4, 7);
  TravelTimeFn base = euclideanTravelTime(m);
  // Goals 3 and 11 are unreachable for everybody; goal 5 only for robot 0.
  TravelTimeFn travel = [&](std::size_t r, const Location& from, const Location& to) {
    if (to.kind == Location::Kind::kGoal && (to.index == 3 || to.index == 11 || (to.index == 5 && r == 0)))
      return kInf;
    return base(r, from, to);
  };
  for (bool improve : {false, true})
  {
    AllocationConfig cfg;
    cfg.improve = improve;
    Allocation a;
    ASSERT_TRUE(allocate(m, cfg, travel, &a).ok);
    expectConsistent(m, a.robots, a.unallocated);
    ASSERT_EQ(a.unallocated.size(), 2u);
    EXPECT_EQ(a.unallocated[0].goal, 3u);
    EXPECT_EQ(a.unallocated[1].goal, 11u);
    EXPECT_EQ(a.unallocated[0].reason, "unreachable for every capable robot");
    EXPECT_TRUE(std::isfinite(a.makespan));
    EXPECT_EQ(std::count(a.robots[0].goals.begin(), a.robots[0].goals.end(), 5u), 0);
  }
}

// ---------------------------------------------------------------- Hungarian

namespace
{
double bruteForce(const std::vector<std::vector<double>>& w, std::size_t row, std::vector<char>* used, int skips)
{
  if (row == w.size())
    return 0.0;
  double best = -kInf;
  if (skips > 0)
    best = bruteForce(w, row + 1, used, skips - 1);
  for (std::size_t c = 0; c < w[row].size(); ++c)
    if (!(*used)[c])
    {
      (*used)[c] = 1;
      best = std::max(best, w[row][c] + bruteForce(w, row + 1, used, skips));
      (*used)[c] = 0;
    }
  return best;
}
}  // namespace

TEST(Hungarian, MatchesBruteForceOnRandomRectangularCases)
{
  std::mt19937 rng(3);
  for (int trial = 0; trial < 400; ++trial)
  {
    const std::size_t rows = 1 + rng() % 6, cols = 1 + rng() % 6;
    std::vector<std::vector<double>> w(rows, std::vector<double>(cols));
    for (auto& row : w)
      for (double& v : row)
        v = static_cast<double>(rng() % 10);
    const std::vector<int> a = maxWeightAssignment(w);
    ASSERT_EQ(a.size(), rows);
    std::set<int> cols_used;
    double sum = 0.0;
    int assigned = 0;
    for (std::size_t r = 0; r < rows; ++r)
    {
      if (a[r] < 0)
        continue;
      ASSERT_LT(a[r], static_cast<int>(cols));
      EXPECT_TRUE(cols_used.insert(a[r]).second) << "column used twice";
      sum += w[r][a[r]];
      ++assigned;
    }
    EXPECT_EQ(assigned, static_cast<int>(std::min(rows, cols)));
    std::vector<char> used(cols, 0);
    const int skips = rows > cols ? static_cast<int>(rows - cols) : 0;
    EXPECT_DOUBLE_EQ(sum, bruteForce(w, 0, &used, skips)) << rows << "x" << cols << " trial " << trial;
  }
  EXPECT_EQ(maxWeightAssignment({{4, 6}, {4, 5}}), (std::vector<int>{1, 0}));  // Fig. 3
}

// ---------------------------------------------------------------- k-means

TEST(KMeans, DeterministicForASeedAndSeparatesBlobs)
{
  std::mt19937 rng(11);
  std::vector<Point> pts;
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < 20; ++i)
      pts.push_back({b * 1000.0 + (rng() % 100), (b % 2) * 1000.0 + (rng() % 100), 0.0});
  const KMeansResult a = kmeans(pts, 3, 42), b = kmeans(pts, 3, 42);
  EXPECT_EQ(a.labels, b.labels);
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_EQ(a.centroids[c].x, b.centroids[c].x);
    EXPECT_EQ(a.centroids[c].y, b.centroids[c].y);
  }
  for (int blob = 0; blob < 3; ++blob)
    for (int i = 1; i < 20; ++i)
      EXPECT_EQ(a.labels[blob * 20 + i], a.labels[blob * 20]);
  EXPECT_NE(a.labels[0], a.labels[20]);
  EXPECT_NE(a.labels[0], a.labels[40]);
  EXPECT_NE(a.labels[20], a.labels[40]);
  for (unsigned seed = 0; seed < 20; ++seed)  // well separated: any seed finds the blobs
  {
    const KMeansResult s = kmeans(pts, 3, seed);
    std::set<int> blob_labels = {s.labels[0], s.labels[20], s.labels[40]};
    EXPECT_EQ(blob_labels.size(), 3u) << "seed " << seed;
  }
}

TEST(KMeans, RestartsKeepTheLeastInertia)
{
  // Five structures of 1-4 points (like Experiment 1): one k-means++ run can
  // split a structure and merge two others; ten restarts find all five.
  const double cx[] = {400, 1800, 1900, 500, 1150}, cy[] = {400, 450, 1750, 1850, 1500};
  const int sizes[] = {4, 3, 4, 3, 1};
  std::vector<Point> pts;
  std::vector<int> blob;
  for (int b = 0; b < 5; ++b)
    for (int i = 0; i < sizes[b]; ++i)
    {
      pts.push_back({cx[b] + 25.0 * i, cy[b] - 20.0 * i, -40.0});
      blob.push_back(b);
    }
  int single_failures = 0;
  for (unsigned seed = 0; seed < 30; ++seed)
  {
    const KMeansResult one = kmeans(pts, 5, seed, 100, 1), ten = kmeans(pts, 5, seed, 100, 10);
    EXPECT_LE(ten.inertia, one.inertia);
    std::map<int, std::set<int>> blob_labels;
    for (std::size_t i = 0; i < pts.size(); ++i)
      blob_labels[blob[i]].insert(ten.labels[i]);
    std::set<int> distinct;
    for (const auto& kv : blob_labels)
    {
      EXPECT_EQ(kv.second.size(), 1u) << "seed " << seed << ": structure " << kv.first << " split";
      distinct.insert(*kv.second.begin());
    }
    EXPECT_EQ(distinct.size(), 5u) << "seed " << seed;
    single_failures += one.inertia > ten.inertia + 1e-9;
  }
  RecordProperty("single_run_worse", single_failures);
}

TEST(KMeans, FewerDistinctPointsThanK)
{
  std::vector<Point> pts = {{0, 0, 0}, {0, 0, 0}, {5, 5, 0}, {0, 0, 0}, {5, 5, 0}};
  const KMeansResult r = kmeans(pts, 4, 1);
  ASSERT_EQ(r.centroids.size(), 4u);
  std::map<int, int> count;
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    ++count[r.labels[i]];
    EXPECT_EQ(r.centroids[r.labels[i]].x, pts[i].x);
    EXPECT_EQ(r.centroids[r.labels[i]].y, pts[i].y);
  }
  EXPECT_EQ(count.size(), 2u);  // two non-empty regions, two empty ones
  EXPECT_NE(r.labels[0], r.labels[2]);
}

TEST(KMeans, AllPointsIdentical)
{
  std::vector<Point> pts(6, Point{3, 4, -5});
  const KMeansResult r = kmeans(pts, 3, 9);
  ASSERT_EQ(r.centroids.size(), 3u);
  for (int l : r.labels)
    EXPECT_EQ(l, r.labels[0]);
  for (const Point& c : r.centroids)
  {
    EXPECT_EQ(c.x, 3);
    EXPECT_EQ(c.y, 4);
    EXPECT_EQ(c.z, -5);
  }
}

TEST(KMeans, EmptyClustersAreRefilledWhenPossible)
{
  // More centroids than points: each point becomes its own region.
  std::vector<Point> pts = {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}};
  const KMeansResult r = kmeans(pts, 5, 2);
  std::set<int> labels(r.labels.begin(), r.labels.end());
  EXPECT_EQ(labels.size(), 3u);
  // Random sets: with distinct points >= k no region is ever empty.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial)
  {
    std::vector<Point> p;
    const int n = 1 + rng() % 30;
    for (int i = 0; i < n; ++i)
      p.push_back({static_cast<double>(rng() % 1000), static_cast<double>(rng() % 1000), 0.0});
    const int k = 1 + rng() % 8;
    const KMeansResult res = kmeans(p, k, trial);
    std::set<std::pair<double, double>> distinct;
    for (const Point& q : p)
      distinct.insert({q.x, q.y});
    std::set<int> used(res.labels.begin(), res.labels.end());
    EXPECT_EQ(used.size(), std::min<std::size_t>(k, distinct.size())) << "trial " << trial;
    for (int l : res.labels)
      ASSERT_TRUE(l >= 0 && l < k);
  }
}

TEST(RobotDistribution, MoreRegionsOrRobotsThanGoals)
{
  Mission m;
  m.robots = {robot("a", {"x"}), robot("b", {"x"}), robot("c", {"x"}), robot("d", {"x"})};
  m.goals = {goal("g0", 10, 0, "x", 1), goal("g1", 10, 0, "x", 1)};  // one distinct point, 4 regions
  Allocation a;
  ASSERT_TRUE(allocate(m, AllocationConfig(), euclideanTravelTime(m), &a).ok);
  expectConsistent(m, a.robots, a.unallocated);
  int with_first = 0;
  for (int f : a.distribution.first_goal)
    with_first += f >= 0;
  EXPECT_EQ(with_first, 1);  // only the robot on the non-empty region
  // k = 1 with 4 robots: 3 robots get no region (rectangular assignment).
  AllocationConfig cfg;
  cfg.k = 1;
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &a).ok);
  EXPECT_EQ(std::count(a.distribution.robot_region.begin(), a.distribution.robot_region.end(), -1), 3);
  expectConsistent(m, a.robots, a.unallocated);
}

// ---------------------------------------------------------------- incremental == naive

TEST(GoalAllocation, IncrementalEqualsNaiveOnRandomInstances)
{
  std::mt19937 rng(2020);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    const bool big = trial % 50 == 49;  // a few larger ones
    const int goals = big ? 300 : 1 + rng() % 60, robots = big ? 12 : 1 + rng() % 8;
    Mission m = randomMission(goals, robots, trial, 1 + rng() % 6);
    const bool lattice = trial % 3 == 0;  // many exact ties
    if (lattice)
      for (Goal& g : m.goals)
      {
        g.position = {static_cast<double>(rng() % 4) * 100.0, static_cast<double>(rng() % 4) * 100.0, 0.0};
        g.duration = 10.0;
      }
    const double gammas[] = {0.0, 0.45, 1.0, 0.7};
    AllocationConfig cfg;
    cfg.gamma = gammas[trial % 4];
    cfg.seed = trial;
    TravelTimeFn base = euclideanTravelTime(m);
    const bool holes = trial % 5 == 0;  // some unreachable pairs
    TravelTimeFn travel = [base, holes](std::size_t r, const Location& from, const Location& to) {
      if (holes && to.kind == Location::Kind::kGoal && (to.index * 7 + r * 3 + from.index) % 11 == 0)
        return kInf;
      return base(r, from, to);
    };
    Distribution d;
    ASSERT_TRUE(robotsDistribution(m, cfg, travel, &d).ok);
    std::vector<RobotAllocation> inc = initialState(m, travel, d), nv = inc;
    std::vector<Unallocated> inc_un, nv_un;
    ASSERT_TRUE(goalAllocation(m, cfg, travel, &inc, &inc_un).ok);
    ASSERT_TRUE(goalAllocationNaive(m, cfg, travel, &nv, &nv_un).ok);
    for (int r = 0; r < robots; ++r)
    {
      ASSERT_EQ(inc[r].goals, nv[r].goals) << "trial " << trial << " robot " << r;
      ASSERT_EQ(inc[r].makespan, nv[r].makespan);
      ASSERT_EQ(inc[r].travel, nv[r].travel);
    }
    ASSERT_EQ(inc_un.size(), nv_un.size());
    for (std::size_t i = 0; i < inc_un.size(); ++i)
    {
      EXPECT_EQ(inc_un[i].goal, nv_un[i].goal);
      EXPECT_EQ(inc_un[i].reason, nv_un[i].reason);
    }
    expectConsistent(m, inc, inc_un);
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

TEST(GoalAllocation, TiesBrokenByLowestGoalThenRobot)
{
  Mission m;
  m.robots = {robot("a", {"x"}), robot("b", {"x"})};
  m.goals = {goal("g0", 10, 0, "x", 5), goal("g1", -10, 0, "x", 5)};
  std::vector<RobotAllocation> s(2);
  s[0].position = {Location::Kind::kStart, 0};
  s[1].position = {Location::Kind::kStart, 1};
  std::vector<Unallocated> un;
  ASSERT_TRUE(goalAllocation(m, AllocationConfig(), euclideanTravelTime(m), &s, &un).ok);
  // All four costs equal: g0 first to robot a; then g1 is cheaper for b (M=0).
  EXPECT_EQ(s[0].goals, (std::vector<std::size_t>{0}));
  EXPECT_EQ(s[1].goals, (std::vector<std::size_t>{1}));
}

// ---------------------------------------------------------------- improvement

TEST(Improvement, NeverWorseKeepsGoalsOnCapableRobotsAndIsDeterministic)
{
  int strictly_better = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    const int goals = 2 + trial % 40, robots = 1 + trial % 6;
    Mission m = randomMission(goals, robots, 100 + trial);
    AllocationConfig cfg;
    cfg.seed = trial;
    cfg.improve = false;
    TravelTimeFn travel = euclideanTravelTime(m);
    Allocation ga, imp1, imp2;
    ASSERT_TRUE(allocate(m, cfg, travel, &ga).ok);
    cfg.improve = true;
    cfg.improve_time_budget_s = 60.0;  // safety net only: the iteration cap decides
    cfg.improve_max_iterations = 200;
    ASSERT_TRUE(allocate(m, cfg, travel, &imp1).ok);
    ASSERT_TRUE(allocate(m, cfg, travel, &imp2).ok);
    EXPECT_FALSE(imp1.improvement.budget_exhausted);
    EXPECT_EQ(imp1.makespan_before_improvement, ga.makespan);
    EXPECT_LE(imp1.makespan, imp1.makespan_before_improvement) << "trial " << trial;
    strictly_better += imp1.makespan < imp1.makespan_before_improvement - 1e-9;
    expectConsistent(m, imp1.robots, imp1.unallocated);
    EXPECT_EQ(imp1.unallocated.size(), ga.unallocated.size());
    for (std::size_t r = 0; r < m.robots.size(); ++r)
    {
      EXPECT_EQ(imp1.robots[r].goals, imp2.robots[r].goals) << "not deterministic, trial " << trial;
      double tr = 0.0;
      EXPECT_DOUBLE_EQ(imp1.robots[r].makespan, routeMakespan(m, travel, r, imp1.robots[r].goals, &tr));
      EXPECT_DOUBLE_EQ(imp1.robots[r].travel, tr);
    }
    EXPECT_DOUBLE_EQ(imp1.makespan, maxMakespan(imp1.robots));
  }
  EXPECT_GT(strictly_better, 10);  // it does improve, and often
}

TEST(Improvement, ZeroIterationsChangesNothing)
{
  Mission m = randomMission(40, 4, 3);
  AllocationConfig cfg;
  cfg.improve = false;
  Allocation ga, imp;
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &ga).ok);
  cfg.improve = true;
  cfg.improve_max_iterations = 0;
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &imp).ok);
  for (std::size_t r = 0; r < m.robots.size(); ++r)
    EXPECT_EQ(ga.robots[r].goals, imp.robots[r].goals);
  EXPECT_EQ(imp.makespan, ga.makespan);
}

// Per-robot travel times in seconds (what a running mission sends: each vehicle's
// own path lengths over its own speed).  Robot a reaches cluster X in 3000 s and
// cluster Y in 1000 s, robot b the other way round; inside a cluster a leg is 1 s.
// From a on X and b on Y (3043 s each) no move of up to three goals and no swap
// helps (each leaves a robot crossing between the clusters); handing over the
// whole runs does: 1043 s each.
TEST(Improvement, RobotsTradeWholeRunsOfGoalsUnderPerRobotTravelTimes)
{
  Mission m;
  m.robots = {robot("a", {}), robot("b", {})};
  m.robots[0].start_waypoint = "sa";
  m.robots[1].start_waypoint = "sb";
  DistanceMatrix matrix;
  matrix.names = {"sa", "sb"};
  std::vector<char> cluster = {'s', 's'};
  for (char c : {'x', 'y'})
    for (int i = 1; i <= 4; ++i)
    {
      const std::string name = std::string(1, c) + std::to_string(i);
      m.goals.push_back(goal(name, 0.0, 0.0, "", 10.0));
      matrix.names.push_back(m.goals.back().waypoint);
      cluster.push_back(c);
    }
  const std::size_t n = matrix.names.size();
  for (const std::string& r : {"a", "b"})
  {
    std::vector<double> t(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j)
          t[i * n + j] = cluster[i] == cluster[j] ? 1.0 : ((cluster[j] == 'x') == (r == "a") ? 3000.0 : 1000.0);
    matrix.seconds[r] = t;
  }
  ASSERT_TRUE(checkDistanceMatrix(m, matrix).ok);
  const TravelTimeFn travel = matrixTravelTime(m, matrix);
  std::vector<RobotAllocation> state(2);
  state[0].goals = {0, 1, 2, 3};
  state[1].goals = {4, 5, 6, 7};
  AllocationConfig cfg;
  cfg.improve_kicks = 0;  // the descent alone
  ImprovementStats stats;
  ASSERT_TRUE(improveAllocation(m, cfg, travel, &state, &stats).ok);
  EXPECT_DOUBLE_EQ(stats.makespan_before, 3043.0);
  EXPECT_EQ(state[0].goals, (std::vector<std::size_t>{4, 5, 6, 7}));
  EXPECT_EQ(state[1].goals, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(state[0].makespan, 1043.0);
  EXPECT_DOUBLE_EQ(state[1].makespan, 1043.0);
  EXPECT_DOUBLE_EQ(stats.makespan_after, 1043.0);
}

// A final goal (where the robot must end) is counted, and listed, after the
// robot's other goals: GA takes the one at the start first, but the robot must go
// out to the other goal and come back.
TEST(Improvement, FinalGoalIsCountedAndListedLast)
{
  Mission m;
  m.robots = {robot("r", {"c"})};
  m.goals = {goal("home", 0.0, 0.0, "c", 1.0), goal("far", 100.0, 0.0, "c", 1.0)};
  m.goals[0].final = true;
  for (bool improve : {false, true})
  {
    AllocationConfig cfg;
    cfg.improve = improve;
    Allocation a;
    const Status st = allocate(m, cfg, euclideanTravelTime(m), &a);
    ASSERT_TRUE(st.ok) << st.message;
    EXPECT_EQ(a.robots[0].goals, (std::vector<std::size_t>{1, 0})) << "improve " << improve;
    EXPECT_DOUBLE_EQ(a.robots[0].makespan, 202.0) << "improve " << improve;
    EXPECT_DOUBLE_EQ(a.makespan, 202.0) << "improve " << improve;
  }
  EXPECT_DOUBLE_EQ(routeMakespan(m, euclideanTravelTime(m), 0, {0, 1}), 202.0);
}

// ---------------------------------------------------------------- energy (stretch)

TEST(Energy, RouteEstimateCountsRechargeDetours)
{
  Mission m;
  m.robots = {robot("r", {"x"}, 0, 0)};
  m.robots[0].energy.capacity = 100.0;
  m.robots[0].energy.per_metre = 1.0;
  m.goals = {goal("g0", 40, 0, "x", 0), goal("g1", -40, 0, "x", 0), goal("far", 200, 0, "x", 0)};
  m.recharge_points = {{"dock", {0, 0, 0}, 10.0}};
  const TravelTimeFn t = euclideanTravelTime(m);
  // g0: 40 m + 40 m reserve <= 100: direct, 60 left.  g1: 80 m + 40 m reserve
  // > 60: detour via the dock (40 m, 20 left), recharge 80 / 10 = 8 s, 40 m on.
  RouteEstimate e = estimateRoute(m, t, 0, {0, 1});
  EXPECT_TRUE(e.feasible);
  EXPECT_DOUBLE_EQ(e.makespan, 40.0 + 80.0 + 8.0);
  EXPECT_DOUBLE_EQ(e.travel, 120.0);
  EXPECT_EQ(e.recharges, 1);
  EXPECT_DOUBLE_EQ(e.recharge_time, 8.0);
  m.robots[0].energy.recharge_rate = 2.0;  // the robot's own (slower) rate: 80 / 2 = 40 s
  e = estimateRoute(m, t, 0, {0, 1});
  EXPECT_DOUBLE_EQ(e.recharge_time, 40.0);
  EXPECT_DOUBLE_EQ(e.makespan, 40.0 + 80.0 + 40.0);
  m.robots[0].energy.recharge_rate = 0.0;
  e = estimateRoute(m, t, 0, {2});  // 200 m each way from any full charge: impossible
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.makespan, kInf);
  m.robots[0].energy = EnergyModel();  // no model: plain travel + execution
  e = estimateRoute(m, t, 0, {0, 1, 2});
  EXPECT_DOUBLE_EQ(e.makespan, routeMakespan(m, t, 0, {0, 1, 2}));
  EXPECT_EQ(e.recharges, 0);
}

TEST(Energy, ReserveIsToTheNearestOfSeveralDocks)
{
  Mission m;
  m.robots = {robot("r", {"x"}, 0, 0)};
  m.robots[0].energy.capacity = 50.0;
  m.robots[0].energy.per_metre = 1.0;
  m.goals = {goal("g0", 40, 0, "x", 0)};
  m.recharge_points = {{"far", {-10, 0, 0}, 10.0}, {"near", {43, 4, 0}, 10.0}};
  // 40 m there and a 5 m reserve to "near" fit in 50: no detour (the reserve
  // to "far", 50 m, would not)
  const RouteEstimate e = estimateRoute(m, euclideanTravelTime(m), 0, {0});
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(e.recharges, 0);
  EXPECT_DOUBLE_EQ(e.makespan, 40.0);
}

TEST(Energy, ImprovementSeesEnergyLimits)
{
  // GA (energy-blind, unchanged) gives `small` the goals next to it, which its
  // battery cannot reach without a dock; the improvement phase moves them to
  // `big`, so the estimate becomes finite.
  Mission m;
  m.robots = {robot("small", {"x"}, 0, 0), robot("big", {"x"}, 300, 0)};
  m.robots[0].energy.capacity = 50.0;
  m.robots[0].energy.per_metre = 1.0;
  for (int i = 0; i < 6; ++i)
    m.goals.push_back(goal("g" + std::to_string(i), 30.0 + 20.0 * i, 0, "x", 5));
  AllocationConfig cfg;
  cfg.improve = false;
  Allocation ga, imp;
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &ga).ok);
  ASSERT_FALSE(ga.robots[0].energy_feasible);
  EXPECT_EQ(ga.makespan, kInf);
  cfg.improve = true;
  cfg.improve_time_budget_s = 60.0;
  ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &imp).ok);
  EXPECT_TRUE(imp.robots[0].energy_feasible);
  EXPECT_LT(imp.makespan, kInf);
  expectConsistent(m, imp.robots, imp.unallocated);
  for (std::size_t r = 0; r < 2; ++r)
    EXPECT_DOUBLE_EQ(imp.robots[r].makespan, estimateRoute(m, euclideanTravelTime(m), r, imp.robots[r].goals).makespan);
}

TEST(Energy, ImprovementNeverWorseWithRechargePoints)
{
  int fewer_or_faster = 0;
  for (int trial = 0; trial < 25; ++trial)
  {
    Mission m = randomMission(8 + trial % 20, 2 + trial % 4, 500 + trial);
    for (Robot& r : m.robots)
    {
      r.energy.capacity = 6000.0;
      r.energy.per_metre = 1.0;
      r.energy.per_action_second = 2.0;
    }
    m.recharge_points = {{"dock", m.robots[0].start, 20.0}};
    AllocationConfig cfg;
    cfg.improve = false;
    Allocation ga, imp;
    ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &ga).ok);
    cfg.improve = true;
    cfg.improve_time_budget_s = 60.0;
    cfg.improve_max_iterations = 100;
    ASSERT_TRUE(allocate(m, cfg, euclideanTravelTime(m), &imp).ok);
    EXPECT_EQ(imp.makespan_before_improvement, ga.makespan);
    EXPECT_LE(imp.makespan, ga.makespan) << "trial " << trial;
    expectConsistent(m, imp.robots, imp.unallocated);
    fewer_or_faster += imp.makespan < ga.makespan;
  }
  EXPECT_GT(fewer_or_faster, 5);
}

TEST(Energy, DetourIsNeverShorterThanTheTravelFunctionsLeg)
{
  // A travel function twice the straight line (obstacles): the recharge
  // detour is scaled by the same tortuosity, so the energy-aware estimate is
  // never below the plain one (the improvement phase's pre-filter relies on it).
  Mission m;
  m.robots = {robot("r", {"x"}, 0, 0)};
  m.robots[0].energy.capacity = 50.0;
  m.robots[0].energy.per_metre = 0.5;
  m.goals = {goal("g0", 40, 0, "x", 0), goal("g1", 40, 30, "x", 0)};
  m.recharge_points = {{"dock", {40, 0, 0}, 10.0}};  // at g0
  const TravelTimeFn euclid = euclideanTravelTime(m);
  const TravelTimeFn twice = [&](std::size_t r, const Location& a, const Location& b) { return 2.0 * euclid(r, a, b); };
  const RouteEstimate e = estimateRoute(m, twice, 0, {0, 1});
  ASSERT_TRUE(e.feasible);
  EXPECT_EQ(e.recharges, 1);
  EXPECT_GE(e.makespan, routeMakespan(m, twice, 0, {0, 1}));
  // g0: 80 m by the function (40 energy, 10 left).  g1: 60 m by the function
  // (30 m straight), more than is left: recharge at the dock (at g0, 4 s),
  // then 30 m straight scaled by 2: 80 + 60 s of travel (unscaled: 80 + 30).
  EXPECT_DOUBLE_EQ(e.travel, 80.0 + 60.0);
  EXPECT_DOUBLE_EQ(e.makespan, 80.0 + 4.0 + 60.0);
}

TEST(Data, RouteEstimateCountsBroadcastDetours)
{
  // A buffer of one unit: the second goal's unit does not fit, so the robot
  // detours via the surface point (2 x sqrt(800) m), broadcasts 5 s, goes on.
  Mission m;
  m.robots = {robot("r", {"x"}, 0, 0)};
  m.robots[0].data.capacity = 1.0;
  m.goals = {goal("g0", 40, 0, "x", 0), goal("g1", 80, 0, "x", 0)};
  m.goals[0].data = m.goals[1].data = 1.0;
  m.surface_points = {{"s", {60, 20, 0}, 5.0}};
  const TravelTimeFn t = euclideanTravelTime(m);
  RouteEstimate e = estimateRoute(m, t, 0, {0, 1});
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(e.broadcasts, 1);
  EXPECT_DOUBLE_EQ(e.broadcast_time, 5.0);
  EXPECT_NEAR(e.travel, 40.0 + 2.0 * std::sqrt(800.0), 1e-9);
  EXPECT_NEAR(e.makespan, 40.0 + 2.0 * std::sqrt(800.0) + 5.0, 1e-9);
  m.robots[0].data.capacity = 2.0;  // both fit: the plain estimate
  e = estimateRoute(m, t, 0, {0, 1});
  EXPECT_EQ(e.broadcasts, 0);
  EXPECT_DOUBLE_EQ(e.makespan, routeMakespan(m, t, 0, {0, 1}));
  m.robots[0].data.capacity = 1.0;
  m.surface_points.clear();  // nowhere to broadcast: the data model is off
  EXPECT_DOUBLE_EQ(estimateRoute(m, t, 0, {0, 1}).makespan, routeMakespan(m, t, 0, {0, 1}));
}

TEST(Improvement, IteratedLocalSearchIsDeterministicAndNoWorseThanTheDescent)
{
  int better = 0;
  for (int trial = 0; trial < 12; ++trial)
  {
    Mission m = randomMission(20 + 5 * trial, 2 + trial % 4, 900 + trial);
    AllocationConfig cfg;
    cfg.improve_time_budget_s = 60.0;
    cfg.improve_kicks = 0;
    Allocation descent, ils1, ils2;
    const TravelTimeFn t = euclideanTravelTime(m);
    ASSERT_TRUE(allocate(m, cfg, t, &descent).ok);
    cfg.improve_kicks = 30;
    ASSERT_TRUE(allocate(m, cfg, t, &ils1).ok);
    ASSERT_TRUE(allocate(m, cfg, t, &ils2).ok);
    EXPECT_LE(ils1.makespan, descent.makespan + 1e-9) << "trial " << trial;
    better += ils1.makespan < descent.makespan - 1e-9;
    expectConsistent(m, ils1.robots, ils1.unallocated);
    for (std::size_t r = 0; r < m.robots.size(); ++r)
      EXPECT_EQ(ils1.robots[r].goals, ils2.robots[r].goals) << "not deterministic, trial " << trial;
  }
  EXPECT_GT(better, 3);
}

// ---------------------------------------------------------------- bad input

namespace
{
Mission goodMission()
{
  Mission m;
  m.robots = {robot("r1", {"a"}), robot("r2", {"a", "b"})};
  m.goals = {goal("g1", 1, 1, "a", 1), goal("g2", 2, 2, "b", 2), goal("g3", 3, 3, "a", 3)};
  return m;
}

std::string errorOf(const Mission& m, const AllocationConfig& cfg = AllocationConfig())
{
  const Status v = validate(m, cfg);
  // Every entry point rejects it with the same message, without crashing.
  Allocation a;
  const Status s = allocate(m, cfg, euclideanTravelTime(m), &a);
  Distribution d;
  const Status rd = robotsDistribution(m, cfg, euclideanTravelTime(m), &d);
  std::vector<RobotAllocation> st(m.robots.size());
  std::vector<Unallocated> un;
  const Status ga = goalAllocation(m, cfg, euclideanTravelTime(m), &st, &un);
  EXPECT_FALSE(s.ok);
  EXPECT_FALSE(rd.ok);
  EXPECT_FALSE(ga.ok);
  EXPECT_EQ(s.message, v.message);
  return v.ok ? std::string("<ok>") : v.message;
}
}  // namespace

TEST(BadInput, EachCaseNamesTheItem)
{
  EXPECT_TRUE(validate(goodMission(), AllocationConfig()).ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Mission m = goodMission();
  m.goals.clear();
  EXPECT_EQ(errorOf(m), "mission has no goals (empty goal set)");
  m = goodMission();
  m.robots.clear();
  EXPECT_EQ(errorOf(m), "mission has no robots");
  m = goodMission();
  m.robots[1].capabilities.clear();
  EXPECT_EQ(errorOf(m), "robot 'r2' (robots[1]): has no capabilities");
  m = goodMission();
  m.robots[1].name = "r1";
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[1]): duplicate robot name (also robots[0])");
  m = goodMission();
  m.goals[2].name = "g1";
  EXPECT_EQ(errorOf(m), "goal 'g1' (goals[2]): duplicate goal name (also goals[0])");
  m = goodMission();
  m.goals[2].position.x = nan;
  EXPECT_EQ(errorOf(m), "goal 'g3' (goals[2]): position.x is NaN");
  m = goodMission();
  m.goals[0].position.z = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(errorOf(m), "goal 'g1' (goals[0]): position.z is infinite");
  m = goodMission();
  m.robots[0].start.y = nan;
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): start.y is NaN");
  m = goodMission();
  m.robots[0].speed = 0.0;
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): speed must be > 0 and finite (got 0)");
  m = goodMission();
  m.robots[1].speed = -2.0;
  EXPECT_EQ(errorOf(m), "robot 'r2' (robots[1]): speed must be > 0 and finite (got -2)");
  m = goodMission();
  m.goals[1].duration = -1.0;
  EXPECT_EQ(errorOf(m), "goal 'g2' (goals[1]): duration must be >= 0 and finite (got -1)");
  m = goodMission();
  m.robots[0].energy.capacity = 10.0;
  m.robots[0].energy.initial = 20.0;
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): energy.initial must be <= energy.capacity (< 0 = full)");
  m = goodMission();
  m.recharge_points = {{"dock", {0, 0, 0}, 0.0}};
  EXPECT_EQ(errorOf(m), "recharge point 'dock' (recharge_points[0]): rate must be > 0 and finite (got 0)");
  m = goodMission();
  m.goals[1].name = "";
  EXPECT_EQ(errorOf(m), "goals[1]: name is empty");

  AllocationConfig cfg;
  cfg.k = -1;
  EXPECT_EQ(errorOf(goodMission(), cfg), "config: k = -1 is negative (number of regions; 0 = number of robots)");
  cfg = AllocationConfig();
  cfg.gamma = 1.5;
  EXPECT_EQ(errorOf(goodMission(), cfg), "config: gamma = 1.5 is outside [0, 1] (Eq. 5 weight of makespan vs distance)");
  cfg.gamma = -0.1;
  EXPECT_EQ(errorOf(goodMission(), cfg), "config: gamma = -0.1 is outside [0, 1] (Eq. 5 weight of makespan vs distance)");
  cfg.gamma = nan;
  EXPECT_NE(errorOf(goodMission(), cfg).find("config: gamma = "), std::string::npos);
}

TEST(BadInput, NamesArePddlIdentifiers)
{
  EXPECT_TRUE(isPddlIdentifier("auv-1_b"));
  EXPECT_FALSE(isPddlIdentifier(""));
  EXPECT_FALSE(isPddlIdentifier("1auv"));
  EXPECT_FALSE(isPddlIdentifier("_auv"));
  EXPECT_FALSE(isPddlIdentifier("bad name;rm"));
  const std::string rule = " is not a valid PDDL identifier (a letter, then letters, digits, '-' or '_')";
  Mission m = goodMission();
  m.robots[1].name = "bad name;rm";
  EXPECT_EQ(errorOf(m), "robots[1].name 'bad name;rm'" + rule);
  m = goodMission();
  m.goals[2].name = "g(3)";
  EXPECT_EQ(errorOf(m), "goals[2].name 'g(3)'" + rule);
  m = goodMission();
  m.goals[0].waypoint = "wp 1";
  EXPECT_EQ(errorOf(m), "goal 'g1' (goals[0]): waypoint 'wp 1'" + rule);
  m = goodMission();
  m.goals[1].capability = ":foo-bar";
  EXPECT_EQ(errorOf(m), "goal 'g2' (goals[1]): capability ':foo-bar'" + rule);
  m = goodMission();
  m.robots[0].capabilities = {"a", "x y"};
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): capabilities[1] 'x y'" + rule);
  m = goodMission();
  m.robots[0].start_waypoint = "dock;";
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): start_waypoint 'dock;'" + rule);
  m = goodMission();
  m.surface_points = {{"", {0, 0, 0}, 1.0}, {"-up", {0, 0, 0}, 1.0}};  // unnamed is allowed
  EXPECT_EQ(errorOf(m), "surface_points[1].name '-up'" + rule);
}

TEST(BadInput, DuplicateObjectsAreRefused)
{
  Mission m = goodMission();
  m.robots[1].capabilities = {"a", "b", "a"};
  EXPECT_EQ(errorOf(m), "robot 'r2' (robots[1]): capabilities[2]: duplicate capability 'a' (also capabilities[0])");
  m = goodMission();
  m.goals[1].waypoint = "r1";
  EXPECT_EQ(errorOf(m), "robot 'r1' (robots[0]): duplicate object: the name is also the waypoint of goal 'g2' (goals[1])");
  m = goodMission();
  m.robots[0].start_waypoint = "r2";
  EXPECT_EQ(errorOf(m),
            "robot 'r2' (robots[1]): duplicate object: the name is also the start_waypoint of robot 'r1' (robots[0])");
  m = goodMission();
  m.recharge_points = {{"dock", {0, 0, 0}, 1.0}, {"dock", {5, 0, 0}, 1.0}};
  EXPECT_EQ(errorOf(m), "recharge_points[1].name: duplicate recharge point name 'dock' (also recharge_points[0])");
  m = goodMission();
  m.goals[1].waypoint = m.goals[0].waypoint;  // two goals at one waypoint: one object, fine
  EXPECT_TRUE(validate(m, AllocationConfig()).ok);
}

TEST(BadInput, GoalAllocationRejectsABadState)
{
  Mission m = goodMission();
  std::vector<RobotAllocation> st(1);  // wrong size
  std::vector<Unallocated> un;
  EXPECT_FALSE(goalAllocation(m, AllocationConfig(), euclideanTravelTime(m), &st, &un).ok);
  st.resize(2);
  st[0].goals = {0};
  st[1].goals = {0};  // same goal twice
  const Status s = goalAllocation(m, AllocationConfig(), euclideanTravelTime(m), &st, &un);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("goal 'g1' (goals[0]) is allocated twice"), std::string::npos);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
