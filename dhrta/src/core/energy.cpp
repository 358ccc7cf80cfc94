/// \file energy.cpp
/// \brief Energy-aware route estimate (ours, beyond Carreno et al., ICAPS
/// 2020): recharge detours counted in a robot's estimated makespan so that
/// the improvement phase sees the cost of energy limits.

#include "dhrta/energy.h"
#include "dhrta/route.h"
#include "allocation_internal.h"

#include <algorithm>
#include <cmath>

namespace dhrta
{
namespace
{
double dist2(const Point& a, const Point& b)
{
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

double dist(const Point& a, const Point& b)
{
  return std::sqrt(dist2(a, b));
}
}  // namespace

RouteEstimate estimateRoute(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                            const std::vector<std::size_t>& route)
{
  std::vector<std::size_t> scratch;
  const std::vector<std::size_t>& goals = finalsLast(mission, route, &scratch);
  RouteEstimate est;
  const Robot& rb = mission.robots[robot];
  const EnergyModel& em = rb.energy;
  const DataModel& dm = rb.data;
  const std::vector<SurfacePoint>& surf = mission.surface_points;
  const bool data_on = dm.enabled() && !surf.empty();
  if (!em.enabled() && !data_on)
  {
    est.makespan = routeMakespan(mission, travel, robot, goals, &est.travel);
    return est;
  }
  const double inf = std::numeric_limits<double>::infinity();
  auto infeasible = [&est, inf]() {
    est.feasible = false;
    est.makespan = inf;
    return est;
  };
  const std::vector<RechargePoint>& docks = mission.recharge_points;
  // Energy needed after a goal to reach the nearest recharge point.
  auto reserveAt = [&](const Point& p) {
    if (docks.empty())
      return 0.0;
    // the nearest by squared distance, one square root: the same value (sqrt is
    // monotone and correctly rounded), and the improvement phase calls this for
    // every goal of every candidate route
    double best = inf;
    for (const RechargePoint& c : docks)
      best = std::min(best, dist2(p, c.position));
    return em.per_metre * std::sqrt(best);
  };
  double energy = em.initial < 0.0 ? em.capacity : std::min(em.initial, em.capacity);
  double buffer = std::max(0.0, dm.initial);
  Location at{Location::Kind::kStart, robot};
  Point pos = rb.start;
  for (std::size_t g : goals)
  {
    const Goal& goal = mission.goals[g];
    const Location next{Location::Kind::kGoal, g};
    const double t = sanitizeTravel(travel(robot, at, next));
    // Detour legs are Euclidean scaled by the tortuosity of the leg they
    // replace (travel-function metres over straight-line metres, >= 1), so
    // that a path the travel function (e.g. an obstacle-aware matrix) makes
    // longer is not cut short by a straight-line detour.
    const double straight = dist(pos, goal.position);
    const double f = (t < inf && straight > 1e-9) ? std::max(1.0, t * rb.speed / straight) : 1.0;
    // Data: a full buffer is emptied at the surface point of least detour.
    const SurfacePoint* sp = nullptr;
    if (data_on && goal.data > 0.0 && buffer + goal.data > dm.capacity + 1e-9)
    {
      double best = inf;
      for (const SurfacePoint& c : surf)
      {
        const double d = dist(pos, c.position) + dist(c.position, goal.position);
        if (d < best)
        {
          best = d;
          sp = &c;
        }
      }
    }
    // The leg to the goal (via the surface point when broadcasting), metres.
    const Point& via = sp ? sp->position : goal.position;
    const double leg_m = sp ? f * (dist(pos, via) + dist(via, goal.position)) : t * rb.speed;
    const double action = em.per_action_second * goal.duration;
    double leg_time = sp ? leg_m / rb.speed : t;
    double charge_time = 0.0;
    if (em.enabled())
    {
      const double reserve = reserveAt(goal.position);
      if (leg_m < inf && energy >= em.per_metre * leg_m + action + reserve)
        energy -= em.per_metre * leg_m + action;
      else
      {
        // Detour via the recharge point that adds the least distance.
        int pick = -1;
        double best = inf;
        for (std::size_t c = 0; c < docks.size(); ++c)
        {
          const double to_dock = f * dist(pos, docks[c].position);
          if (em.per_metre * to_dock > energy)
            continue;
          const double d = to_dock + f * dist(docks[c].position, via);
          if (d < best)
          {
            best = d;
            pick = static_cast<int>(c);
          }
        }
        if (pick < 0)
          return infeasible();
        const RechargePoint& dock = docks[pick];
        const double to_dock = f * dist(pos, dock.position);
        const double to_goal = f * (dist(dock.position, via) + (sp ? dist(via, goal.position) : 0.0));
        energy -= em.per_metre * to_dock;
        charge_time = (em.capacity - energy) / (em.recharge_rate > 0.0 ? em.recharge_rate : dock.rate);
        energy = em.capacity;
        if (energy < em.per_metre * to_goal + action + reserve)
          return infeasible();
        energy -= em.per_metre * to_goal + action;
        leg_time = (to_dock + to_goal) / rb.speed;
        est.recharge_time += charge_time;
        ++est.recharges;
      }
    }
    if (sp)
    {
      leg_time += sp->duration;
      est.broadcast_time += sp->duration;
      ++est.broadcasts;
      buffer = 0.0;
    }
    buffer += goal.data;
    est.makespan += leg_time + charge_time + goal.duration;
    est.travel += leg_time - (sp ? sp->duration : 0.0);
    at = next;
    pos = goal.position;
  }
  return est;
}

}  // namespace dhrta
