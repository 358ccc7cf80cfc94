/// \file test_ros_conversions.cpp
/// \brief Plain gtest (no master) of the allocation services' wrapper code:
/// parameter checks, the distance-matrix travel time, msg <-> core conversions,
/// the initial state of a GA-only request, and the request handlers on bad input.

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "dhrta/allocation_config.h"
#include "dhrta/ros/allocation_server.h"
#include "dhrta/ros/conversions.h"
#include "dhrta/distance_matrix.h"

namespace
{

using dhrta::Location;

dhrta_msgs::Robot robotMsg(const std::string& name, const std::string& cap, double x, double y, double speed = 1.0)
{
  dhrta_msgs::Robot r;
  r.name = name;
  r.capabilities = {cap};
  r.start.x = x;
  r.start.y = y;
  r.speed = speed;
  return r;
}

dhrta_msgs::Goal goalMsg(const std::string& name, const std::string& cap, double x, double y, double duration = 0.0)
{
  dhrta_msgs::Goal g;
  g.name = name;
  g.type = "survey";
  g.waypoint = "wp_" + name;
  g.position.x = x;
  g.position.y = y;
  g.capability = cap;
  g.duration = duration;
  return g;
}

bool contains(const std::string& haystack, const std::string& needle)
{
  return haystack.find(needle) != std::string::npos;
}

const Location kStart0{Location::Kind::kStart, 0};
const Location kStart1{Location::Kind::kStart, 1};
const Location kGoal0{Location::Kind::kGoal, 0};
const Location kGoal1{Location::Kind::kGoal, 1};

}  // namespace

TEST(AllocationConfig, DefaultsAndBoundsAreAccepted)
{
  dhrta::AllocationConfig c;
  EXPECT_TRUE(dhrta::checkAllocationConfig(c).ok);
  c.gamma = 0.0;
  EXPECT_TRUE(dhrta::checkAllocationConfig(c).ok);
  c.gamma = 1.0;
  c.improve_time_budget_s = 0.0;
  EXPECT_TRUE(dhrta::checkAllocationConfig(c).ok);
}

TEST(AllocationConfig, GammaOutsideUnitIntervalNamesParameterAndValue)
{
  dhrta::AllocationConfig c;
  c.gamma = 1.5;
  const dhrta::Status st = dhrta::checkAllocationConfig(c, "/dhrta/allocation/");
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "/dhrta/allocation/gamma")) << st.message;
  EXPECT_TRUE(contains(st.message, "1.5")) << st.message;
  EXPECT_TRUE(contains(st.message, "[0, 1]")) << st.message;
  c.gamma = -0.1;
  EXPECT_FALSE(dhrta::checkAllocationConfig(c).ok);
  c.gamma = std::nan("");
  EXPECT_FALSE(dhrta::checkAllocationConfig(c).ok);
}

TEST(AllocationConfig, NegativeKAndBudgetAreRejected)
{
  dhrta::AllocationConfig c;
  c.k = -1;
  dhrta::Status st = dhrta::checkAllocationConfig(c);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "parameter k = -1")) << st.message;
  c = dhrta::AllocationConfig();
  c.improve_time_budget_s = -2.0;
  st = dhrta::checkAllocationConfig(c);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "improve_time_budget_s")) << st.message;
  c.improve_time_budget_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(dhrta::checkAllocationConfig(c).ok);
  c = dhrta::AllocationConfig();
  c.kmeans_max_iterations = 0;
  EXPECT_FALSE(dhrta::checkAllocationConfig(c).ok);
}

TEST(Conversions, RequestFieldsReachTheCore)
{
  dhrta_msgs::Robot r = robotMsg("auv1", "take-image", 1.0, 2.0, 1.5);
  r.start.z = -3.0;
  r.start_waypoint = "dock";
  r.capabilities.push_back("sample");
  const dhrta_msgs::Goal g = goalMsg("g1", "take-image", 4.0, 5.0, 12.0);
  const dhrta::Mission m = dhrta::toMission({r}, {g});
  ASSERT_EQ(m.robots.size(), 1u);
  ASSERT_EQ(m.goals.size(), 1u);
  EXPECT_EQ(m.robots[0].name, "auv1");
  EXPECT_EQ(m.robots[0].capabilities, (std::vector<std::string>{"take-image", "sample"}));
  EXPECT_DOUBLE_EQ(m.robots[0].start.z, -3.0);
  EXPECT_EQ(m.robots[0].start_waypoint, "dock");
  EXPECT_DOUBLE_EQ(m.robots[0].speed, 1.5);
  EXPECT_EQ(m.goals[0].waypoint, "wp_g1");
  EXPECT_EQ(m.goals[0].type, "survey");
  EXPECT_EQ(m.goals[0].capability, "take-image");
  EXPECT_DOUBLE_EQ(m.goals[0].position.y, 5.0);
  EXPECT_DOUBLE_EQ(m.goals[0].duration, 12.0);
}

TEST(Conversions, EnergyUsedBecomesInitialEnergy)
{
  dhrta_msgs::Robot r = robotMsg("auv1", "a", 0, 0);
  EXPECT_FALSE(dhrta::toCore(r).energy.enabled());  // message defaults: no energy limit
  r.energy_capacity = 100.0;
  r.energy_per_metre = 0.5;
  r.energy_per_action_second = 0.25;
  EXPECT_LT(dhrta::toCore(r).energy.initial, 0.0);  // nothing used: full
  r.energy_used = 30.0;
  const dhrta::Robot core = dhrta::toCore(r);
  EXPECT_DOUBLE_EQ(core.energy.initial, 70.0);
  EXPECT_DOUBLE_EQ(core.energy.per_metre, 0.5);
  EXPECT_DOUBLE_EQ(core.energy.per_action_second, 0.25);
  EXPECT_TRUE(dhrta::checkRobotMessages({r}).ok);
  r.energy_used = 130.0;
  dhrta::Status st = dhrta::checkRobotMessages({r});
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "robot 'auv1'")) << st.message;
  EXPECT_TRUE(contains(st.message, "energy_used = 130")) << st.message;
  r.energy_used = std::nan("");
  EXPECT_FALSE(dhrta::checkRobotMessages({r}).ok);

  dhrta_msgs::RechargePoint dock;
  dock.name = "dock";
  dock.position.x = 7.0;
  dock.rate = 2.0;
  const dhrta::Mission m = dhrta::toMission({robotMsg("auv1", "a", 0, 0)}, {goalMsg("g", "a", 1, 0)}, {dock});
  ASSERT_EQ(m.recharge_points.size(), 1u);
  EXPECT_EQ(m.recharge_points[0].name, "dock");
  EXPECT_DOUBLE_EQ(m.recharge_points[0].position.x, 7.0);
  EXPECT_DOUBLE_EQ(m.recharge_points[0].rate, 2.0);
}

class MatrixTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    mission_ = dhrta::toMission({robotMsg("r1", "a", 0, 0, 1.0), robotMsg("r2", "a", 0, 0, 2.0)},
                                {goalMsg("g1", "a", 3, 4), goalMsg("g2", "a", 6, 8)});
    mission_.robots[0].start_waypoint = "s1";  // r2 has no start waypoint: Euclidean
    matrix_.names = {"s1", "wp_g1", "wp_g2"};
    matrix_.metres = {0, 100, 200,  //
                      100, 0, -1,   //
                      200, 50, 0};
  }
  dhrta::Mission mission_;
  dhrta::DistanceMatrix matrix_;
};

TEST_F(MatrixTest, DistanceOverSpeedUnreachableAndEuclideanFallback)
{
  ASSERT_TRUE(dhrta::checkDistanceMatrix(mission_, matrix_).ok);
  const dhrta::TravelTimeFn t = dhrta::matrixTravelTime(mission_, matrix_);
  EXPECT_DOUBLE_EQ(t(0, kStart0, kGoal0), 100.0);
  EXPECT_DOUBLE_EQ(t(0, kStart0, kGoal1), 200.0);
  EXPECT_DOUBLE_EQ(t(1, kGoal1, kGoal0), 25.0);  // 50 m at 2 m/s
  EXPECT_TRUE(std::isinf(t(0, kGoal0, kGoal1)));  // -1 = unreachable
  EXPECT_DOUBLE_EQ(t(1, kStart1, kGoal0), 2.5);  // no start waypoint: 5 m Euclidean at 2 m/s
  EXPECT_DOUBLE_EQ(t(0, kGoal0, kGoal0), 0.0);
}

TEST_F(MatrixTest, PerRobotSecondsOverrideDistanceOverSpeed)
{
  dhrta::DistanceMatrix m = matrix_;
  m.seconds["r1"] = {0, 7, -1,  //
                     7, 0, 3,   //
                     -1, 3, 0};
  ASSERT_TRUE(dhrta::checkDistanceMatrix(mission_, m).ok);
  const dhrta::TravelTimeFn t = dhrta::matrixTravelTime(mission_, m);
  EXPECT_DOUBLE_EQ(t(0, kStart0, kGoal0), 7.0);   // its own seconds, not 100 m / 1 m/s
  EXPECT_TRUE(std::isinf(t(0, kStart0, kGoal1)));  // unreachable for r1 only
  EXPECT_DOUBLE_EQ(t(1, kGoal1, kGoal0), 25.0);   // r2 keeps distance / speed
  // every robot with seconds: no metres needed
  m.metres.clear();
  m.seconds["r2"] = m.seconds["r1"];
  EXPECT_TRUE(dhrta::checkDistanceMatrix(mission_, m).ok);
  m.seconds.erase("r2");
  EXPECT_FALSE(dhrta::checkDistanceMatrix(mission_, m).ok);  // r2 would have nothing
  m = matrix_;
  m.seconds["ghost"] = std::vector<double>(9, 1.0);
  dhrta::Status st = dhrta::checkDistanceMatrix(mission_, m);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "'ghost'")) << st.message;
  m = matrix_;
  m.seconds["r1"] = {0, 1};
  st = dhrta::checkDistanceMatrix(mission_, m);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "need 9")) << st.message;
}

TEST_F(MatrixTest, EmptyMatrixIsEuclidean)
{
  const dhrta::DistanceMatrix none;
  ASSERT_TRUE(dhrta::checkDistanceMatrix(mission_, none).ok);
  EXPECT_DOUBLE_EQ(dhrta::matrixTravelTime(mission_, none)(0, kStart0, kGoal1), 10.0);
}

TEST_F(MatrixTest, BadMatricesAreRejectedWithTheItem)
{
  dhrta::DistanceMatrix m = matrix_;
  m.metres.pop_back();
  dhrta::Status st = dhrta::checkDistanceMatrix(mission_, m);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "need 9")) << st.message;
  EXPECT_TRUE(contains(st.message, "got 8")) << st.message;

  m = matrix_;
  m.names[2] = "elsewhere";
  st = dhrta::checkDistanceMatrix(mission_, m);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "goal 'g2'")) << st.message;

  m = matrix_;
  m.names[2] = "s1";
  st = dhrta::checkDistanceMatrix(mission_, m);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "duplicate waypoint name 's1'")) << st.message;

  m = matrix_;
  m.metres[4] = std::nan("");
  EXPECT_FALSE(dhrta::checkDistanceMatrix(mission_, m).ok);

  dhrta::Mission typo = mission_;
  typo.robots[1].start_waypoint = "s2";
  st = dhrta::checkDistanceMatrix(typo, matrix_);
  ASSERT_FALSE(st.ok);
  EXPECT_TRUE(contains(st.message, "robot 'r2'")) << st.message;
}

TEST(InitialState, MovesRobotsAndKeepsAssignedGoals)
{
  dhrta::Mission m = dhrta::toMission({robotMsg("r1", "a", 0, 0), robotMsg("r2", "a", 9, 9)},
                                      {goalMsg("g1", "a", 1, 0), goalMsg("g2", "a", 2, 0)});
  dhrta_msgs::RobotAllocationState e;
  e.robot = "r2";
  e.position.x = 50.0;
  e.waypoint = "wp_g2";
  e.makespan = 30.0;
  e.travel = 20.0;
  e.goals = {"g2"};
  std::vector<dhrta::RobotAllocation> state;
  ASSERT_TRUE(dhrta::toCoreState({e}, &m, &state).ok);
  ASSERT_EQ(state.size(), 2u);
  EXPECT_TRUE(state[0].goals.empty());
  EXPECT_DOUBLE_EQ(state[0].makespan, 0.0);
  EXPECT_DOUBLE_EQ(m.robots[0].start.x, 0.0);  // no entry: unchanged
  EXPECT_EQ(state[1].goals, (std::vector<std::size_t>{1}));
  EXPECT_DOUBLE_EQ(state[1].makespan, 30.0);
  EXPECT_DOUBLE_EQ(state[1].travel, 20.0);
  EXPECT_TRUE(state[1].position.kind == Location::Kind::kStart && state[1].position.index == 1);
  EXPECT_DOUBLE_EQ(m.robots[1].start.x, 50.0);
  EXPECT_EQ(m.robots[1].start_waypoint, "wp_g2");
}

TEST(InitialState, BadEntriesNameTheItem)
{
  const dhrta::Mission base = dhrta::toMission({robotMsg("r1", "a", 0, 0), robotMsg("r2", "a", 9, 9)},
                                               {goalMsg("g1", "a", 1, 0)});
  auto error = [&](const std::vector<dhrta_msgs::RobotAllocationState>& entries) {
    dhrta::Mission m = base;
    std::vector<dhrta::RobotAllocation> state;
    const dhrta::Status st = dhrta::toCoreState(entries, &m, &state);
    EXPECT_FALSE(st.ok);
    return st.message;
  };
  dhrta_msgs::RobotAllocationState e;
  e.robot = "r9";
  EXPECT_TRUE(contains(error({e}), "robot 'r9'"));
  e.robot = "r1";
  EXPECT_TRUE(contains(error({e, e}), "more than once"));
  e.makespan = -1.0;
  EXPECT_TRUE(contains(error({e}), "makespan -1"));
  e.makespan = 0.0;
  e.position.y = std::nan("");
  EXPECT_TRUE(contains(error({e}), "NaN"));
  e.position.y = 0.0;
  e.goals = {"g7"};
  EXPECT_TRUE(contains(error({e}), "goal 'g7'"));
  e.goals = {"g1"};
  e.waypoint = "wp 1";
  EXPECT_TRUE(contains(error({e}), "robot 'r1': waypoint 'wp 1' is not a valid PDDL identifier"));
  e.waypoint = "";
  dhrta_msgs::RobotAllocationState f = e;
  f.robot = "r2";
  EXPECT_TRUE(contains(error({e, f}), "goal 'g1' is assigned to both"));
}

TEST(Handlers, BadInputIsAnsweredWithAMessageNamingTheItem)
{
  const dhrta::AllocationConfig config;
  dhrta_msgs::GoalAllocation::Request req;
  req.robots = {robotMsg("auv1", "a", 0, 0), robotMsg("auv1", "a", 5, 0)};
  req.goals = {goalMsg("g1", "a", 1, 0)};
  dhrta_msgs::GoalAllocation::Response res;
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "auv1")) << res.message;

  req.robots[1].name = "auv2";
  req.robots[1].speed = 0.0;
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "auv2")) << res.message;

  req.robots[1].speed = 1.0;
  req.distances.names = {"wp_g1"};
  req.distances.metres = {0.0, 1.0};
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "distance matrix")) << res.message;

  req.distances = dhrta_msgs::WaypointDistances();
  req.robots[1].name = "bad name;rm";
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "robots[1].name 'bad name;rm' is not a valid PDDL identifier")) << res.message;
  req.robots[1].name = "auv2";

  dhrta_msgs::RobotsDistribution::Request rd;
  rd.robots = req.robots;
  dhrta_msgs::RobotsDistribution::Response rd_res;
  dhrta::serveRobotsDistribution(config, rd, &rd_res);  // no goals
  EXPECT_FALSE(rd_res.success);
  EXPECT_FALSE(rd_res.message.empty());
}

TEST(Handlers, CapabilitiesForceTheAllocation)
{
  const dhrta::AllocationConfig config;
  dhrta_msgs::GoalAllocation::Request req;
  req.robots = {robotMsg("auv1", "a", 0, 0), robotMsg("auv2", "b", 100, 0)};
  req.goals = {goalMsg("a1", "a", 10, 0, 5), goalMsg("b1", "b", 110, 0, 5), goalMsg("a2", "a", 20, 0, 5),
               goalMsg("c1", "c", 50, 0, 5)};
  dhrta_msgs::GoalAllocation::Response res;
  dhrta::serveGoalAllocation(config, req, &res);
  ASSERT_TRUE(res.success) << res.message;
  ASSERT_EQ(res.allocations.size(), 2u);
  EXPECT_EQ(res.allocations[0].robot, "auv1");
  EXPECT_EQ(res.allocations[0].goals, (std::vector<std::string>{"a1", "a2"}));
  EXPECT_EQ(res.allocations[1].goals, (std::vector<std::string>{"b1"}));
  ASSERT_EQ(res.unallocated.size(), 1u);
  EXPECT_EQ(res.unallocated[0].goal, "c1");
  EXPECT_TRUE(contains(res.unallocated[0].reason, "'c'")) << res.unallocated[0].reason;
  EXPECT_EQ(res.goal_region.size(), req.goals.size());
  EXPECT_NEAR(res.allocations[0].makespan, 20.0 + 10.0, 1e-9);
  EXPECT_NEAR(res.makespan, 30.0, 1e-9);
  EXPECT_LE(res.makespan, res.makespan_before_improvement + 1e-9);
}

TEST(Handlers, GoalUnreachableForEveryRobotIsReportedNotDropped)
{
  const dhrta::AllocationConfig config;
  dhrta_msgs::GoalAllocation::Request req;
  req.robots = {robotMsg("auv1", "a", 0, 0), robotMsg("auv2", "a", 5, 0)};
  req.robots[0].start_waypoint = "s1";
  req.robots[1].start_waypoint = "s2";
  req.goals = {goalMsg("g1", "a", 1, 0), goalMsg("walled", "a", 2, 0)};
  req.distances.names = {"s1", "s2", "wp_g1", "wp_walled"};
  req.distances.metres = {0, 5, 1, -1,  //
                          5, 0, 4, -1,  //
                          1, 4, 0, -1,  //
                          -1, -1, -1, 0};
  for (bool ga_only : {false, true})
  {
    if (ga_only)  // GA from auv1 at its start waypoint
    {
      dhrta_msgs::RobotAllocationState at_start;
      at_start.robot = "auv1";
      at_start.waypoint = "s1";
      req.initial_state = {at_start};
    }
    dhrta_msgs::GoalAllocation::Response res;
    dhrta::serveGoalAllocation(config, req, &res);
    ASSERT_TRUE(res.success) << res.message;
    ASSERT_EQ(res.unallocated.size(), 1u) << "ga_only " << ga_only;
    EXPECT_EQ(res.unallocated[0].goal, "walled");
    EXPECT_FALSE(res.unallocated[0].reason.empty());
    std::vector<std::string> all;
    for (const auto& a : res.allocations)
      all.insert(all.end(), a.goals.begin(), a.goals.end());
    EXPECT_EQ(all, (std::vector<std::string>{"g1"})) << "ga_only " << ga_only;
  }
}

TEST(Handlers, EnergyModelReachesTheEstimate)
{
  const dhrta::AllocationConfig config;
  dhrta_msgs::GoalAllocation::Request req;
  req.robots = {robotMsg("auv1", "a", 0, 0)};
  req.goals = {goalMsg("east", "a", 40, 0), goalMsg("west", "a", -40, 0)};
  dhrta_msgs::GoalAllocation::Response plain;
  dhrta::serveGoalAllocation(config, req, &plain);
  ASSERT_TRUE(plain.success) << plain.message;
  EXPECT_EQ(plain.allocations[0].recharges, 0);
  EXPECT_TRUE(plain.allocations[0].energy_feasible);
  EXPECT_NEAR(plain.allocations[0].makespan, 120.0, 1e-9);

  // A 100-unit battery at 1 unit/m and a dock at the start: 40 m out, 80 m
  // across is too far with a reserve to get back, so the estimate goes via
  // the dock (40 m back, 8 s charging at 10 units/s) and then 40 m out.
  req.robots[0].energy_capacity = 100.0;
  req.robots[0].energy_per_metre = 1.0;
  dhrta_msgs::RechargePoint dock;
  dock.name = "dock";
  dock.rate = 10.0;
  req.recharge_points = {dock};
  dhrta_msgs::GoalAllocation::Response res;
  dhrta::serveGoalAllocation(config, req, &res);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.allocations[0].recharges, 1);
  EXPECT_NEAR(res.allocations[0].recharge_time, 8.0, 1e-9);
  EXPECT_TRUE(res.allocations[0].energy_feasible);
  EXPECT_NEAR(res.allocations[0].makespan, 128.0, 1e-9);

  // 60 m out and back does not fit a 100-unit battery: infeasible, said so
  req.goals = {goalMsg("far", "a", 60, 0)};
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_FALSE(res.allocations[0].energy_feasible);

  req.robots[0].energy_used = 150.0;
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "energy_used")) << res.message;
}

TEST(Handlers, DataModelAndRequestGammaReachTheCore)
{
  const dhrta::AllocationConfig config;
  dhrta_msgs::GoalAllocation::Request req;
  req.robots = {robotMsg("auv1", "a", 0, 0)};
  req.goals = {goalMsg("east", "a", 40, 0), goalMsg("west", "a", -40, 0)};
  // a 1-unit buffer, each goal records 1 unit, a surface point at the start
  // taking 5 s: the second goal needs a broadcast detour
  req.robots[0].data_capacity = 1.0;
  req.goals[0].data = 1.0;
  req.goals[1].data = 1.0;
  dhrta_msgs::SurfacePoint sp;
  sp.name = "surface";
  sp.duration = 5.0;
  req.surface_points = {sp};
  dhrta_msgs::GoalAllocation::Response res;
  dhrta::serveGoalAllocation(config, req, &res);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.allocations[0].broadcasts, 1);
  EXPECT_NEAR(res.allocations[0].broadcast_time, 5.0, 1e-9);
  EXPECT_GT(res.allocations[0].makespan, 120.0);

  req.use_gamma = true;
  req.gamma = 2.0;
  res = dhrta_msgs::GoalAllocation::Response();
  dhrta::serveGoalAllocation(config, req, &res);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(contains(res.message, "gamma = 2")) << res.message;
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
