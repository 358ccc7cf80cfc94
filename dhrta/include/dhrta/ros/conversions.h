#pragma once
/// \file conversions.h
/// \brief dhrta_msgs <-> allocation core (dhrta/allocation.h) conversions for the
/// RobotsDistribution and GoalAllocation services (Carreno et al., ICAPS 2020).
/// Message types only (no ros::NodeHandle): unit-tested without a master.

#include <vector>

#include <dhrta_msgs/WaypointDistances.h>
#include <dhrta_msgs/Goal.h>
#include <dhrta_msgs/RechargePoint.h>
#include <dhrta_msgs/RobotTravel.h>
#include <dhrta_msgs/SurfacePoint.h>
#include <dhrta_msgs/GoalAllocation.h>
#include <dhrta_msgs/Robot.h>
#include <dhrta_msgs/RobotAllocationState.h>
#include <dhrta_msgs/RobotsDistribution.h>
#include <geometry_msgs/Point.h>

#include "dhrta/allocation.h"
#include "dhrta/distance_matrix.h"

namespace dhrta
{

Point toCore(const geometry_msgs::Point& p);
geometry_msgs::Point toMsg(const Point& p);
/// \pre checkRobotMessages({msg}).ok (energy_used -> EnergyModel::initial)
Robot toCore(const dhrta_msgs::Robot& msg);
RechargePoint toCore(const dhrta_msgs::RechargePoint& msg);
Goal toCore(const dhrta_msgs::Goal& msg);
SurfacePoint toCore(const dhrta_msgs::SurfacePoint& msg);
/// The matrix of a request, with every robot's own travel times (RobotTravel).
DistanceMatrix toCore(const dhrta_msgs::WaypointDistances& msg,
                      const std::vector<dhrta_msgs::RobotTravel>& robot_travel = {});

/// What the core cannot see once converted: energy_used must be finite and in
/// [0, energy_capacity] for a robot with an energy model (capacity > 0).
Status checkRobotMessages(const std::vector<dhrta_msgs::Robot>& robots);

/// The mission of a request: robots, goals, recharge and surface points in request order.
Mission toMission(const std::vector<dhrta_msgs::Robot>& robots, const std::vector<dhrta_msgs::Goal>& goals,
                  const std::vector<dhrta_msgs::RechargePoint>& recharge_points = {},
                  const std::vector<dhrta_msgs::SurfacePoint>& surface_points = {});

/// Turn a request's initial state into the core's Goal Allocation state.
/// Every robot starts at its start with zero makespan; a robot with an entry
/// starts instead at the entry's position/waypoint (written into
/// mission->robots[r].start / start_waypoint) with its makespan, travel and
/// already-assigned goals.  Errors (named): unknown or repeated robot, NaN/inf
/// position, negative or non-finite makespan/travel, unknown goal, a goal
/// assigned twice.
/// \pre validate(*mission, ...).ok
Status toCoreState(const std::vector<dhrta_msgs::RobotAllocationState>& entries, Mission* mission,
                   std::vector<RobotAllocation>* state);

/// Fill a RobotsDistribution response (success and message excepted).
void toMsg(const Mission& mission, const Distribution& distribution, dhrta_msgs::RobotsDistribution::Response* res);

/// Fill a GoalAllocation response from a whole DHRTA run (success and message excepted).
void toMsg(const Mission& mission, const Allocation& allocation, dhrta_msgs::GoalAllocation::Response* res);

/// Fill a GoalAllocation response from a GA-only run: no regions (-1), the
/// mission makespan is the largest robot makespan, before = after.
void toMsg(const Mission& mission, const std::vector<RobotAllocation>& state,
           const std::vector<Unallocated>& unallocated, dhrta_msgs::GoalAllocation::Response* res);

}  // namespace dhrta
