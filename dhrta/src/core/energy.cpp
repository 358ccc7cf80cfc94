/// \file energy.cpp
/// \brief Energy-aware route estimate (ours, beyond Carreno et al., ICAPS
/// 2020): recharge detours counted in a robot's estimated makespan so that
/// the improvement phase sees the cost of energy limits.

#include "dhrta/allocation.h"
#include "allocation_internal.h"

#include <cmath>

namespace dhrta
{
namespace
{
double dist(const Point& a, const Point& b)
{
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
}  // namespace

RouteEstimate estimateRoute(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                            const std::vector<std::size_t>& goals)
{
  RouteEstimate est;
  const Robot& rb = mission.robots[robot];
  const EnergyModel& em = rb.energy;
  if (!em.enabled())
  {
    est.makespan = routeMakespan(mission, travel, robot, goals, &est.travel);
    return est;
  }
  const std::vector<RechargePoint>& docks = mission.recharge_points;
  // Energy needed after a goal to reach the nearest recharge point.
  auto reserveAt = [&](const Point& p) {
    if (docks.empty())
      return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (const RechargePoint& c : docks)
      best = std::min(best, dist(p, c.position));
    return em.per_metre * best;
  };
  double energy = em.initial < 0.0 ? em.capacity : std::min(em.initial, em.capacity);
  Location at{Location::Kind::kStart, robot};
  Point pos = rb.start;
  for (std::size_t g : goals)
  {
    const Goal& goal = mission.goals[g];
    const Location next{Location::Kind::kGoal, g};
    const double t = sanitizeTravel(travel(robot, at, next));
    const double action = em.per_action_second * goal.duration;
    const double reserve = reserveAt(goal.position);
    if (t < std::numeric_limits<double>::infinity() && energy >= em.per_metre * t * rb.speed + action + reserve)
    {
      energy -= em.per_metre * t * rb.speed + action;
      est.makespan += t + goal.duration;
      est.travel += t;
    }
    else
    {
      // Detour via the recharge point that adds the least distance.
      int pick = -1;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < docks.size(); ++c)
      {
        const double to_dock = dist(pos, docks[c].position);
        if (em.per_metre * to_dock > energy)
          continue;
        const double d = to_dock + dist(docks[c].position, goal.position);
        if (d < best)
        {
          best = d;
          pick = static_cast<int>(c);
        }
      }
      if (pick < 0)
      {
        est.feasible = false;
        est.makespan = std::numeric_limits<double>::infinity();
        return est;
      }
      const RechargePoint& dock = docks[pick];
      const double to_dock = dist(pos, dock.position), to_goal = dist(dock.position, goal.position);
      energy -= em.per_metre * to_dock;
      const double charge_time = (em.capacity - energy) / dock.rate;
      energy = em.capacity;
      if (energy < em.per_metre * to_goal + action + reserve)
      {
        est.feasible = false;
        est.makespan = std::numeric_limits<double>::infinity();
        return est;
      }
      energy -= em.per_metre * to_goal + action;
      const double leg = (to_dock + to_goal) / rb.speed;
      est.makespan += leg + charge_time + goal.duration;
      est.travel += leg;
      est.recharge_time += charge_time;
      ++est.recharges;
    }
    at = next;
    pos = goal.position;
  }
  return est;
}

}  // namespace dhrta
