/// \file allocation_server.cpp
/// \brief The robots_distribution / goal_allocation services (see dhrta/ros/allocation_server.h).

#include "dhrta/ros/allocation_server.h"

#include <exception>
#include <set>
#include <string>
#include <vector>

#include "dhrta/allocation_config.h"
#include "dhrta/ros/conversions.h"
#include "dhrta/distance_matrix.h"

namespace dhrta
{

namespace
{

/// Read `name` into `value` if it is set; an error if it is set with the wrong type.
template <typename T>
Status readParam(const ros::NodeHandle& nh, const std::string& name, const char* type, T* value)
{
  if (!nh.hasParam(name))
  {
    return Status::success();
  }
  if (!nh.getParam(name, *value))
  {
    return Status::error("parameter " + nh.resolveName(name) + " must be " + type);
  }
  return Status::success();
}

}  // namespace

Status loadAllocationConfig(const ros::NodeHandle& private_nh, AllocationConfig* config)
{
  // A misspelt key would silently leave a default in place: say so.
  static const std::set<std::string> kKnown = {"gamma", "k", "seed", "kmeans_max_iterations",
                                               "improve", "improve_time_budget_s", "improve_max_iterations"};
  std::vector<std::string> names;
  const std::string ns = private_nh.getNamespace() + "/";
  if (ros::param::getParamNames(names))
  {
    for (const std::string& n : names)
    {
      if (n.compare(0, ns.size(), ns) == 0 && n.find('/', ns.size()) == std::string::npos &&
          kKnown.count(n.substr(ns.size())) == 0)
        ROS_WARN("unknown allocation parameter %s ignored (known: gamma, k, seed, kmeans_max_iterations, improve, "
                 "improve_time_budget_s, improve_max_iterations)", n.c_str());
    }
  }

  AllocationConfig c;  // explicit defaults: those of the core
  int seed = static_cast<int>(c.seed);
  Status st = readParam(private_nh, "gamma", "a number", &c.gamma);
  if (st.ok)
    st = readParam(private_nh, "k", "an integer", &c.k);
  if (st.ok)
    st = readParam(private_nh, "seed", "an integer", &seed);
  if (st.ok)
    st = readParam(private_nh, "kmeans_max_iterations", "an integer", &c.kmeans_max_iterations);
  if (st.ok)
    st = readParam(private_nh, "improve", "true or false", &c.improve);
  if (st.ok)
    st = readParam(private_nh, "improve_time_budget_s", "a number", &c.improve_time_budget_s);
  if (st.ok)
    st = readParam(private_nh, "improve_max_iterations", "an integer", &c.improve_max_iterations);
  if (!st.ok)
  {
    return st;
  }
  std::string prefix = private_nh.getNamespace();
  if (prefix.empty() || prefix.back() != '/')
  {
    prefix += '/';
  }
  if (seed < 0)
  {
    return Status::error("parameter " + prefix + "seed = " + std::to_string(seed) + " is negative");
  }
  c.seed = static_cast<unsigned>(seed);
  st = checkAllocationConfig(c, prefix);
  if (st.ok)
  {
    *config = c;
  }
  return st;
}

void serveRobotsDistribution(const AllocationConfig& config, const dhrta_msgs::RobotsDistribution::Request& req,
                             dhrta_msgs::RobotsDistribution::Response* res)
{
  const Mission mission = toMission(req.robots, req.goals);
  const DistanceMatrix matrix = toCore(req.distances, req.robot_travel);
  Status st = checkRobotMessages(req.robots);
  if (st.ok)
    st = validate(mission, config);
  if (st.ok)
    st = checkDistanceMatrix(mission, matrix);
  if (st.ok)
  {
    Distribution distribution;
    st = robotsDistribution(mission, config, matrixTravelTime(mission, matrix), &distribution);
    if (st.ok)
      toMsg(mission, distribution, res);
  }
  res->success = st.ok;
  res->message = st.ok ? "ok" : st.message;
}

void serveGoalAllocation(const AllocationConfig& node_config, const dhrta_msgs::GoalAllocation::Request& req,
                         dhrta_msgs::GoalAllocation::Response* res)
{
  Mission mission = toMission(req.robots, req.goals, req.recharge_points, req.surface_points);
  const DistanceMatrix matrix = toCore(req.distances, req.robot_travel);
  AllocationConfig config = node_config;
  if (req.use_gamma)
    config.gamma = req.gamma;  // the mission's own; validate() checks it
  Status st = checkRobotMessages(req.robots);
  if (st.ok)
    st = validate(mission, config);
  std::vector<RobotAllocation> state;
  const bool ga_only = !req.initial_state.empty();
  if (st.ok && ga_only)
    st = toCoreState(req.initial_state, &mission, &state);  // moves robots to where they are now
  if (st.ok)
    st = checkDistanceMatrix(mission, matrix);
  if (st.ok)
  {
    const TravelTimeFn travel = matrixTravelTime(mission, matrix);
    if (ga_only)
    {
      std::vector<Unallocated> unallocated;
      st = goalAllocation(mission, config, travel, &state, &unallocated);
      if (st.ok)
        toMsg(mission, state, unallocated, res);
    }
    else
    {
      Allocation allocation;
      st = allocate(mission, config, travel, &allocation);
      if (st.ok)
        toMsg(mission, allocation, res);
    }
  }
  res->success = st.ok;
  res->message = st.ok ? (res->unallocated.empty() ? "ok"
                                                   : "ok; " + std::to_string(res->unallocated.size()) +
                                                         " goal(s) could not be allocated")
                       : st.message;
}

AllocationServer::AllocationServer(ros::NodeHandle nh, const AllocationConfig& config)
  : nh_(std::move(nh)), config_(config)
{
  robots_distribution_ = nh_.advertiseService("robots_distribution", &AllocationServer::onRobotsDistribution, this);
  goal_allocation_ = nh_.advertiseService("goal_allocation", &AllocationServer::onGoalAllocation, this);
  ROS_INFO("allocation services %s and %s ready (gamma %.3f, k %d, seed %u, improve %s, budget %.3f s)",
           robots_distribution_.getService().c_str(), goal_allocation_.getService().c_str(), config_.gamma,
           config_.k, config_.seed, config_.improve ? "on" : "off", config_.improve_time_budget_s);
}

bool AllocationServer::onRobotsDistribution(dhrta_msgs::RobotsDistribution::Request& req,
                                            dhrta_msgs::RobotsDistribution::Response& res)
{
  try
  {
    serveRobotsDistribution(config_, req, &res);
  }
  catch (const std::exception& e)  // a bug in the core: answer, do not take the node down
  {
    res = dhrta_msgs::RobotsDistribution::Response();
    res.message = std::string("internal error: ") + e.what();
    ROS_ERROR("robots_distribution: %s", res.message.c_str());
  }
  if (!res.success)
    ROS_WARN("robots_distribution rejected a request: %s", res.message.c_str());
  return true;
}

bool AllocationServer::onGoalAllocation(dhrta_msgs::GoalAllocation::Request& req,
                                        dhrta_msgs::GoalAllocation::Response& res)
{
  try
  {
    serveGoalAllocation(config_, req, &res);
  }
  catch (const std::exception& e)  // a bug in the core: answer, do not take the node down
  {
    res = dhrta_msgs::GoalAllocation::Response();
    res.message = std::string("internal error: ") + e.what();
    ROS_ERROR("goal_allocation: %s", res.message.c_str());
  }
  if (!res.success)
    ROS_WARN("goal_allocation rejected a request: %s", res.message.c_str());
  return true;
}

}  // namespace dhrta
