/// \file allocation.cpp
/// \brief Capability analysis, Robot Distribution (Eqs. 1-3) and Goal
/// Allocation (Eqs. 4-5) of Carreno, Pairet, Petillot, Petrick, ICAPS 2020.

#include "dhrta/allocation.h"
#include "dhrta/allocation_config.h"
#include "allocation_internal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace dhrta
{

bool isPddlIdentifier(const std::string& s)
{
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (s.empty() || !alpha(s[0]))
    return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9') && c != '-' && c != '_')
      return false;
  return true;
}

namespace
{
const double kInf = std::numeric_limits<double>::infinity();

std::string num(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

/// "" when finite, else "<field> is NaN" / "<field> is infinite".
std::string badNumber(double v, const std::string& field)
{
  if (std::isnan(v))
    return field + " is NaN";
  if (std::isinf(v))
    return field + " is infinite";
  return "";
}

std::string badPoint(const Point& p, const std::string& field)
{
  std::string m = badNumber(p.x, field + ".x");
  if (m.empty())
    m = badNumber(p.y, field + ".y");
  if (m.empty())
    m = badNumber(p.z, field + ".z");
  return m;
}

std::string robotId(const Mission& m, std::size_t i)
{
  return "robot '" + m.robots[i].name + "' (robots[" + std::to_string(i) + "])";
}

std::string goalId(const Mission& m, std::size_t i)
{
  return "goal '" + m.goals[i].name + "' (goals[" + std::to_string(i) + "])";
}

/// "" when `value` is a PDDL identifier (or empty and `optional`), else why not, naming `field`.
std::string badName(const std::string& value, const std::string& field, bool optional)
{
  if (value.empty())
    return optional ? "" : field + " is empty";
  if (isPddlIdentifier(value))
    return "";
  return field + " '" + value + "' is not a valid PDDL identifier (a letter, then letters, digits, '-' or '_')";
}

/// Names of the recharge or surface points: identifiers, each at most once.
template <typename Point_>
Status checkPointNames(const std::vector<Point_>& points, const char* list, const char* what)
{
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const std::string field = std::string(list) + "[" + std::to_string(i) + "].name";
    const std::string bad = badName(points[i].name, field, true);
    if (!bad.empty())
      return Status::error(bad);
    if (points[i].name.empty())
      continue;
    const auto ins = seen.emplace(points[i].name, i);
    if (!ins.second)
      return Status::error(field + ": duplicate " + what + " name '" + points[i].name + "' (also " + list + "[" +
                           std::to_string(ins.first->second) + "])");
  }
  return Status::success();
}

void applyGoal(RobotAllocation* ra, std::size_t goal, double travel_time, double duration)
{
  ra->goals.push_back(goal);
  ra->makespan += travel_time + duration;
  ra->travel += travel_time;
  ra->position = Location{Location::Kind::kGoal, goal};
}

/// Common set-up of both GA versions: checks `state`, lists the goals still
/// to allocate (ascending), and reports those no robot is capable of.
Status prepareGa(const Mission& mission, const std::vector<RobotAllocation>& state, const CapabilityMatrix& cap,
                 std::vector<std::size_t>* todo, std::vector<Unallocated>* unallocated)
{
  const std::size_t nr = mission.robots.size(), ng = mission.goals.size();
  if (state.size() != nr)
    return Status::error("goal allocation: state has " + std::to_string(state.size()) + " robots, mission has " +
                         std::to_string(nr));
  std::vector<char> taken(ng, 0);
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t g : state[r].goals)
    {
      if (g >= ng)
        return Status::error("goal allocation: " + robotId(mission, r) + " holds goal index " + std::to_string(g) +
                             " out of range");
      if (taken[g])
        return Status::error("goal allocation: " + goalId(mission, g) + " is allocated twice");
      taken[g] = 1;
    }
  for (std::size_t g = 0; g < ng; ++g)
  {
    if (taken[g])
      continue;
    bool any = false;
    for (std::size_t r = 0; r < nr && !any; ++r)
      any = cap.can(g, r);
    if (any)
      todo->push_back(g);
    else
      unallocated->push_back({g, "no robot has capability '" + mission.goals[g].capability + "'"});
  }
  return Status::success();
}

void finishGa(const std::vector<std::size_t>& left, std::vector<Unallocated>* unallocated)
{
  for (std::size_t g : left)
    unallocated->push_back({g, "unreachable for every capable robot"});
  std::sort(unallocated->begin(), unallocated->end(),
            [](const Unallocated& a, const Unallocated& b) { return a.goal < b.goal; });
}

Status distributionImpl(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                        const CapabilityMatrix& cap, Distribution* out)
{
  const std::size_t nr = mission.robots.size(), ng = mission.goals.size();
  const int k = config.k > 0 ? config.k : static_cast<int>(nr);
  std::vector<Point> points(ng);
  for (std::size_t g = 0; g < ng; ++g)
    points[g] = mission.goals[g].position;
  int restarts = config.kmeans_restarts;
  if (restarts <= 0)
  {
    const double work = static_cast<double>(ng) * k;
    restarts = work <= 2e4 ? 10 : work <= 2e5 ? 3 : 1;
  }
  KMeansResult km = kmeans(points, k, config.seed, config.kmeans_max_iterations, restarts);

  Distribution d;
  d.centroids = km.centroids;
  d.goal_region = km.labels;
  d.weights.assign(nr, std::vector<int>(k, 0));
  for (std::size_t g = 0; g < ng; ++g)
    for (std::size_t r = 0; r < nr; ++r)
      if (cap.can(g, r))
        ++d.weights[r][d.goal_region[g]];
  std::vector<std::vector<double>> w(nr, std::vector<double>(k));
  for (std::size_t r = 0; r < nr; ++r)
    for (int s = 0; s < k; ++s)
      w[r][s] = d.weights[r][s];
  d.robot_region = maxWeightAssignment(w);

  // Each robot takes the closest (travel time) goal of its region it can do.
  d.first_goal.assign(nr, -1);
  for (std::size_t r = 0; r < nr; ++r)
  {
    if (d.robot_region[r] < 0)
      continue;
    double best = kInf;
    const Location start{Location::Kind::kStart, r};
    for (std::size_t g = 0; g < ng; ++g)
    {
      if (d.goal_region[g] != d.robot_region[r] || !cap.can(g, r))
        continue;
      const double t = sanitizeTravel(travel(r, start, Location{Location::Kind::kGoal, g}));
      if (t < best)
      {
        best = t;
        d.first_goal[r] = static_cast<int>(g);
      }
    }
  }
  *out = std::move(d);
  return Status::success();
}

Status gaIncrementalImpl(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                         const CapabilityMatrix& cap, std::vector<RobotAllocation>* state,
                         std::vector<Unallocated>* unallocated)
{
  unallocated->clear();
  std::vector<std::size_t> rem;  // ascending goal index, kept sorted
  Status st = prepareGa(mission, *state, cap, &rem, unallocated);
  if (!st.ok)
    return st;
  const std::size_t nr = mission.robots.size(), ng = mission.goals.size();
  const double gamma = config.gamma;
  std::vector<RobotAllocation>& robots = *state;

  // Cached cost and travel time per (goal, robot), goal-major so that the
  // rescan of one goal over all robots reads contiguous memory.
  struct Entry
  {
    double cost = kInf;
    double travel = kInf;
  };
  std::vector<Entry> cache(ng * nr);
  std::vector<double> best_c(ng, kInf);
  std::vector<int> best_r(ng, -1);
  auto refresh = [&](std::size_t g, std::size_t r) {
    Entry& e = cache[g * nr + r];
    e.travel = sanitizeTravel(travel(r, robots[r].position, Location{Location::Kind::kGoal, g}));
    e.cost = goalCost(gamma, robots[r].makespan, mission.goals[g].duration, e.travel);
  };
  auto rescan = [&](std::size_t g) {
    double bc = kInf;
    int br = -1;
    const Entry* row = &cache[g * nr];
    for (std::size_t r = 0; r < nr; ++r)
      if (row[r].cost < bc)
      {
        bc = row[r].cost;
        br = static_cast<int>(r);
      }
    best_c[g] = bc;
    best_r[g] = br;
  };
  // Eq. 4: the cheapest (goal, robot) pair; rem is ascending, so a strict <
  // keeps the lowest goal index on ties (and best_r the lowest robot index).
  std::size_t pick = rem.size();
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t g : rem)
      if (cap.can(g, r))
        refresh(g, r);
  for (std::size_t i = 0; i < rem.size(); ++i)
  {
    rescan(rem[i]);
    if (best_c[rem[i]] < (pick == rem.size() ? kInf : best_c[rem[pick]]))
      pick = i;
  }

  while (pick < rem.size())
  {
    const std::size_t g = rem[pick];
    const std::size_t r = static_cast<std::size_t>(best_r[g]);
    applyGoal(&robots[r], g, cache[g * nr + r].travel, mission.goals[g].duration);
    rem.erase(rem.begin() + static_cast<std::ptrdiff_t>(pick));

    // Only robot r changed: refresh its cost for every remaining goal, and
    // find the next pick in the same pass.
    pick = rem.size();
    double pick_c = kInf;
    for (std::size_t i = 0; i < rem.size(); ++i)
    {
      const std::size_t h = rem[i];
      if (cap.can(h, r))
      {
        refresh(h, r);
        const double c = cache[h * nr + r].cost;
        if (best_r[h] == static_cast<int>(r))
        {
          // r was the best: it stays so if its cost did not rise (the others
          // are >= the old best, and any tie has a higher robot index).
          if (c <= best_c[h])
            best_c[h] = c;
          else
            rescan(h);
        }
        else if (c < best_c[h] || (c == best_c[h] && c < kInf && static_cast<int>(r) < best_r[h]))
        {
          best_c[h] = c;
          best_r[h] = static_cast<int>(r);
        }
      }
      if (best_c[h] < pick_c)
      {
        pick_c = best_c[h];
        pick = i;
      }
    }
  }
  finishGa(rem, unallocated);  // everything left is unreachable
  return Status::success();
}

}  // namespace

double sanitizeTravel(double t)
{
  return (t >= 0.0) ? t : kInf;  // NaN and negative: unreachable
}

CapabilityMatrix::CapabilityMatrix(const Mission& mission)
  : robots_(mission.robots.size()), bits_(mission.goals.size() * mission.robots.size(), 0)
{
  for (std::size_t g = 0; g < mission.goals.size(); ++g)
    for (std::size_t r = 0; r < robots_; ++r)
      bits_[g * robots_ + r] = capable(mission.robots[r], mission.goals[g]) ? 1 : 0;
}

double goalCost(double gamma, double robot_makespan, double goal_duration, double travel_time)
{
  if (!(travel_time < kInf))
    return kInf;
  return gamma * (robot_makespan + goal_duration) + (1.0 - gamma) * travel_time;
}

bool capable(const Robot& robot, const Goal& goal)
{
  if (goal.capability.empty())
    return true;
  return std::find(robot.capabilities.begin(), robot.capabilities.end(), goal.capability) !=
         robot.capabilities.end();
}

TravelTimeFn euclideanTravelTime(const Mission& mission)
{
  std::vector<Point> starts, goals;
  std::vector<double> speed;
  for (const Robot& r : mission.robots)
  {
    starts.push_back(r.start);
    speed.push_back(r.speed);
  }
  for (const Goal& g : mission.goals)
    goals.push_back(g.position);
  return [starts, goals, speed](std::size_t robot, const Location& from, const Location& to) {
    const Point& a = from.kind == Location::Kind::kStart ? starts[from.index] : goals[from.index];
    const Point& b = to.kind == Location::Kind::kStart ? starts[to.index] : goals[to.index];
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return std::sqrt(dx * dx + dy * dy + dz * dz) / speed[robot];
  };
}

const std::vector<std::size_t>& finalsLast(const Mission& mission, const std::vector<std::size_t>& goals,
                                           std::vector<std::size_t>* scratch)
{
  bool seen_final = false, misplaced = false;
  for (std::size_t g : goals)
  {
    const bool fin = mission.goals[g].final;
    misplaced = misplaced || (seen_final && !fin);
    seen_final = seen_final || fin;
  }
  if (!misplaced)
    return goals;
  scratch->clear();
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t g : goals)
      if (mission.goals[g].final == (pass == 1))
        scratch->push_back(g);
  return *scratch;
}

double routeMakespan(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                     const std::vector<std::size_t>& route, double* travel_out)
{
  std::vector<std::size_t> scratch;
  const std::vector<std::size_t>& goals = finalsLast(mission, route, &scratch);
  double makespan = 0.0, tr = 0.0;
  Location at{Location::Kind::kStart, robot};
  for (std::size_t g : goals)
  {
    const Location next{Location::Kind::kGoal, g};
    const double t = sanitizeTravel(travel(robot, at, next));
    makespan += t + mission.goals[g].duration;
    tr += t;
    at = next;
  }
  if (travel_out)
    *travel_out = tr;
  return makespan;
}

Status validate(const Mission& mission, const AllocationConfig& config)
{
  const Status config_ok = checkAllocationConfig(config, "", "config: ");
  if (!config_ok.ok)
    return config_ok;
  if (mission.robots.empty())
    return Status::error("mission has no robots");
  if (mission.goals.empty())
    return Status::error("mission has no goals (empty goal set)");

  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < mission.robots.size(); ++i)
  {
    const Robot& r = mission.robots[i];
    if (r.name.empty())
      return Status::error("robots[" + std::to_string(i) + "]: name is empty");
    std::string bad_name = badName(r.name, "robots[" + std::to_string(i) + "].name", false);
    if (!bad_name.empty())
      return Status::error(bad_name);
    auto ins = seen.emplace(r.name, i);
    if (!ins.second)
      return Status::error(robotId(mission, i) + ": duplicate robot name (also robots[" +
                           std::to_string(ins.first->second) + "])");
    bad_name = badName(r.start_waypoint, "start_waypoint", true);
    if (!bad_name.empty())
      return Status::error(robotId(mission, i) + ": " + bad_name);
    if (r.capabilities.empty())
      return Status::error(robotId(mission, i) + ": has no capabilities");
    for (std::size_t c = 0; c < r.capabilities.size(); ++c)
    {
      const std::string field = "capabilities[" + std::to_string(c) + "]";
      bad_name = badName(r.capabilities[c], field, false);
      if (!bad_name.empty())
        return Status::error(robotId(mission, i) + ": " + bad_name);
      for (std::size_t d = 0; d < c; ++d)
        if (r.capabilities[d] == r.capabilities[c])
          return Status::error(robotId(mission, i) + ": " + field + ": duplicate capability '" + r.capabilities[c] +
                               "' (also capabilities[" + std::to_string(d) + "])");
    }
    const std::string bad = badPoint(r.start, "start");
    if (!bad.empty())
      return Status::error(robotId(mission, i) + ": " + bad);
    if (!(r.speed > 0.0) || std::isinf(r.speed))
      return Status::error(robotId(mission, i) + ": speed must be > 0 and finite (got " + num(r.speed) + ")");
    const EnergyModel& e = r.energy;
    if (!(e.capacity >= 0.0) || std::isinf(e.capacity))
      return Status::error(robotId(mission, i) + ": energy.capacity must be >= 0 and finite (0 = unlimited)");
    if (e.enabled())
    {
      if (std::isnan(e.initial) || e.initial > e.capacity)
        return Status::error(robotId(mission, i) + ": energy.initial must be <= energy.capacity (< 0 = full)");
      if (!(e.per_metre >= 0.0) || std::isinf(e.per_metre))
        return Status::error(robotId(mission, i) + ": energy.per_metre must be >= 0 and finite");
      if (!(e.per_action_second >= 0.0) || std::isinf(e.per_action_second))
        return Status::error(robotId(mission, i) + ": energy.per_action_second must be >= 0 and finite");
    }
  }
  for (std::size_t i = 0; i < mission.recharge_points.size(); ++i)
  {
    const RechargePoint& c = mission.recharge_points[i];
    const std::string id = "recharge point '" + c.name + "' (recharge_points[" + std::to_string(i) + "])";
    const std::string bad = badPoint(c.position, "position");
    if (!bad.empty())
      return Status::error(id + ": " + bad);
    if (!(c.rate > 0.0) || std::isinf(c.rate))
      return Status::error(id + ": rate must be > 0 and finite (got " + num(c.rate) + ")");
  }
  Status names_ok = checkPointNames(mission.recharge_points, "recharge_points", "recharge point");
  if (names_ok.ok)
    names_ok = checkPointNames(mission.surface_points, "surface_points", "surface point");
  if (!names_ok.ok)
    return names_ok;
  seen.clear();
  for (std::size_t i = 0; i < mission.goals.size(); ++i)
  {
    const Goal& g = mission.goals[i];
    if (g.name.empty())
      return Status::error("goals[" + std::to_string(i) + "]: name is empty");
    std::string bad_name = badName(g.name, "goals[" + std::to_string(i) + "].name", false);
    if (!bad_name.empty())
      return Status::error(bad_name);
    auto ins = seen.emplace(g.name, i);
    if (!ins.second)
      return Status::error(goalId(mission, i) + ": duplicate goal name (also goals[" +
                           std::to_string(ins.first->second) + "])");
    bad_name = badName(g.waypoint, "waypoint", true);
    if (bad_name.empty())
      bad_name = badName(g.capability, "capability", true);
    if (!bad_name.empty())
      return Status::error(goalId(mission, i) + ": " + bad_name);
    const std::string bad = badPoint(g.position, "position");
    if (!bad.empty())
      return Status::error(goalId(mission, i) + ": " + bad);
    if (!(g.duration >= 0.0) || std::isinf(g.duration))
      return Status::error(goalId(mission, i) + ": duration must be >= 0 and finite (got " + num(g.duration) + ")");
  }
  // Robots and waypoints are objects of one PDDL problem: a robot named as a waypoint is a duplicate object.
  // waypoint -> the first goal (index) or robot start (-1 - index) that names it
  std::unordered_map<std::string, long> waypoint_of;
  for (std::size_t g = 0; g < mission.goals.size(); ++g)
    waypoint_of.emplace(mission.goals[g].waypoint, static_cast<long>(g));
  for (std::size_t o = 0; o < mission.robots.size(); ++o)
    waypoint_of.emplace(mission.robots[o].start_waypoint, -1 - static_cast<long>(o));
  for (std::size_t i = 0; i < mission.robots.size(); ++i)
  {
    const auto w = waypoint_of.find(mission.robots[i].name);
    if (w != waypoint_of.end())
      return Status::error(robotId(mission, i) + ": duplicate object: the name is also " +
                           (w->second >= 0 ? "the waypoint of " + goalId(mission, static_cast<std::size_t>(w->second))
                                           : "the start_waypoint of " +
                                                 robotId(mission, static_cast<std::size_t>(-1 - w->second))));
  }
  return Status::success();
}

Status robotsDistribution(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                          Distribution* out)
{
  Status st = validate(mission, config);
  if (!st.ok)
    return st;
  return distributionImpl(mission, config, travel, CapabilityMatrix(mission), out);
}

Status goalAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                      std::vector<RobotAllocation>* state, std::vector<Unallocated>* unallocated)
{
  Status st = validate(mission, config);
  if (!st.ok)
    return st;
  return gaIncrementalImpl(mission, config, travel, CapabilityMatrix(mission), state, unallocated);
}

Status goalAllocationNaive(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                           std::vector<RobotAllocation>* state, std::vector<Unallocated>* unallocated)
{
  Status st = validate(mission, config);
  if (!st.ok)
    return st;
  const CapabilityMatrix cap(mission);
  unallocated->clear();
  std::vector<std::size_t> rem;  // ascending goal index
  st = prepareGa(mission, *state, cap, &rem, unallocated);
  if (!st.ok)
    return st;
  const std::size_t nr = mission.robots.size();
  std::vector<RobotAllocation>& robots = *state;
  while (!rem.empty())
  {
    double best = kInf, best_t = kInf;
    std::size_t best_i = rem.size(), best_r = 0;
    for (std::size_t i = 0; i < rem.size(); ++i)
    {
      const std::size_t g = rem[i];
      for (std::size_t r = 0; r < nr; ++r)
      {
        if (!cap.can(g, r))
          continue;
        const double t = sanitizeTravel(travel(r, robots[r].position, Location{Location::Kind::kGoal, g}));
        const double c = goalCost(config.gamma, robots[r].makespan, mission.goals[g].duration, t);
        if (c < best)
        {
          best = c;
          best_t = t;
          best_i = i;
          best_r = r;
        }
      }
    }
    if (best_i == rem.size())
      break;
    const std::size_t g = rem[best_i];
    applyGoal(&robots[best_r], g, best_t, mission.goals[g].duration);
    rem.erase(rem.begin() + static_cast<std::ptrdiff_t>(best_i));
  }
  finishGa(rem, unallocated);
  return Status::success();
}

Status allocate(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel, Allocation* out)
{
  Status st = validate(mission, config);
  if (!st.ok)
    return st;
  const CapabilityMatrix cap(mission);
  Allocation a;
  st = distributionImpl(mission, config, travel, cap, &a.distribution);
  if (!st.ok)
    return st;
  a.robots = initialState(mission, travel, a.distribution);
  st = gaIncrementalImpl(mission, config, travel, cap, &a.robots, &a.unallocated);
  if (!st.ok)
    return st;
  // With energy or data models the estimate counts recharge and broadcast
  // detours (GA is unchanged); a robot's final goals go after its others.
  for (std::size_t r = 0; r < a.robots.size(); ++r)
  {
    std::vector<std::size_t> scratch;
    const bool reordered = &finalsLast(mission, a.robots[r].goals, &scratch) == &scratch;
    if (reordered)
    {
      a.robots[r].goals = scratch;
      a.robots[r].position = Location{Location::Kind::kGoal, scratch.back()};
    }
    if (reordered || mission.robots[r].energy.enabled() ||
        (mission.robots[r].data.enabled() && !mission.surface_points.empty()))
    {
      const RouteEstimate est = estimateRoute(mission, travel, r, a.robots[r].goals);
      a.robots[r].makespan = est.makespan;
      a.robots[r].travel = est.travel;
      a.robots[r].recharges = est.recharges;
      a.robots[r].recharge_time = est.recharge_time;
      a.robots[r].energy_feasible = est.feasible;
      a.robots[r].broadcasts = est.broadcasts;
      a.robots[r].broadcast_time = est.broadcast_time;
    }
  }
  a.makespan_before_improvement = 0.0;
  for (const RobotAllocation& r : a.robots)
    a.makespan_before_improvement = std::max(a.makespan_before_improvement, r.makespan);
  a.makespan = a.makespan_before_improvement;
  if (config.improve)
  {
    a.improvement_ran = true;
    st = improveAllocation(mission, config, travel, &a.robots, &a.improvement);
    if (!st.ok)
      return st;
    a.makespan = a.improvement.makespan_after;
  }
  *out = std::move(a);
  return Status::success();
}

std::vector<RobotAllocation> initialState(const Mission& mission, const TravelTimeFn& travel,
                                          const Distribution& distribution)
{
  std::vector<RobotAllocation> state(mission.robots.size());
  for (std::size_t r = 0; r < state.size(); ++r)
  {
    state[r].position = Location{Location::Kind::kStart, r};
    const int g = r < distribution.first_goal.size() ? distribution.first_goal[r] : -1;
    if (g < 0)
      continue;
    const Location to{Location::Kind::kGoal, static_cast<std::size_t>(g)};
    const double t = sanitizeTravel(travel(r, state[r].position, to));
    applyGoal(&state[r], static_cast<std::size_t>(g), t, mission.goals[g].duration);
  }
  return state;
}

}  // namespace dhrta
