/// \file navigation.cpp
/// \brief ROS-free navigation core: direct Dubins + depth manoeuvres, helices and
///        OMPL RRT-Connect over Dubins(R) x R(z) with a climb-angle motion check.

#include "auv_sim/navigation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace auv_sim
{
namespace nav
{
namespace
{
constexpr double kEps = 1e-9;

double wrapAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

bool climbOk(const Primitive& p, double tan_pitch)
{
  return std::fabs(p.dz) <= tan_pitch * p.length_h * (1.0 + 1e-9) + kEps;
}

/// Spread a total depth change over the primitives in proportion to horizontal length.
void spreadDz(std::vector<Primitive>* prims, double dz)
{
  double lh = 0.0;
  for (const Primitive& p : *prims)
    lh += p.length_h;
  for (Primitive& p : *prims)
    p.dz = lh > kEps ? dz * p.length_h / lh : 0.0;
  if (lh <= kEps && std::fabs(dz) > kEps)
    prims->push_back(Primitive{ 'S', 0.0, dz });  // a vertical step: invalid by climb check
}

std::uint32_t fnv1a(const std::string& s)
{
  std::uint32_t h = 2166136261u;
  for (unsigned char c : s)
  {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

/// Exact minimum horizontal distance from (cx, cy) to the part of primitive `prim`
/// (leaving `from`, radius r) that lies below z_limit; +inf when no part is below.
double minClearance(const NavPose& from, const Primitive& prim, double r, double cx, double cy, double z_limit)
{
  const double lh = prim.length_h;
  double lo = 0.0, hi = lh;
  if (std::fabs(prim.dz) < 1e-12 || lh <= kEps)
  {
    if (std::min(from.z, from.z + prim.dz) >= z_limit)
      return std::numeric_limits<double>::infinity();
  }
  else
  {
    const double cross = (z_limit - from.z) * lh / prim.dz;  // where z(s) == z_limit
    if (prim.dz > 0)
      hi = std::min(hi, cross);
    else
      lo = std::max(lo, cross);
    if (lo > hi)
      return std::numeric_limits<double>::infinity();
  }
  const NavPose a = advance(from, prim, r, lo);
  const NavPose b = advance(from, prim, r, hi);
  const double ends = std::min(std::hypot(a.x - cx, a.y - cy), std::hypot(b.x - cx, b.y - cy));
  if (prim.type == 'S')
  {
    const double ux = std::cos(from.yaw), uy = std::sin(from.yaw);
    const double t = std::min(hi, std::max(lo, (cx - from.x) * ux + (cy - from.y) * uy));
    return std::hypot(from.x + t * ux - cx, from.y + t * uy - cy);
  }
  // Arc: centre of the turning circle and the polar angle of the arc's points on it.
  const double sgn = prim.type == 'L' ? 1.0 : -1.0;
  const double ax = from.x - sgn * r * std::sin(from.yaw), ay = from.y + sgn * r * std::cos(from.yaw);
  const double phi_lo = std::atan2(a.y - ay, a.x - ax);
  const double phi_q = std::atan2(cy - ay, cx - ax);
  double delta = sgn * (phi_q - phi_lo);  // angle travelled from `lo` to the closest point
  delta = std::fmod(delta, 2.0 * M_PI);
  if (delta < 0)
    delta += 2.0 * M_PI;
  if (delta * r <= hi - lo)
    return std::fabs(std::hypot(cx - ax, cy - ay) - r);
  return ends;
}

// ---------- OMPL plumbing -----------------------------------------------------------

const ob::SE2StateSpace::StateType* horiz(const ob::State* s)
{
  return s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
}
ob::SE2StateSpace::StateType* horiz(ob::State* s)
{
  return s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
}
double depthOf(const ob::State* s)
{
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1)->values[0];
}
double& depthOf(ob::State* s)
{
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1)->values[0];
}

/// Uniform sampler over the compound Dubins x R(z) box with its own seeded RNG, so a
/// query is reproducible whatever was planned before it in the process.
class SeededSampler : public ob::StateSampler
{
public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space)
  {
    rng_.setLocalSeed(seed);
    const auto* cs = space->as<ob::CompoundStateSpace>();
    xy_ = cs->getSubspace(0)->as<ob::SE2StateSpace>()->getBounds();
    z_ = cs->getSubspace(1)->as<ob::RealVectorStateSpace>()->getBounds();
  }
  void sampleUniform(ob::State* state) override
  {
    auto* h = horiz(state);
    h->setX(rng_.uniformReal(xy_.low[0], xy_.high[0]));
    h->setY(rng_.uniformReal(xy_.low[1], xy_.high[1]));
    h->setYaw(rng_.uniformReal(-M_PI, M_PI));
    depthOf(state) = rng_.uniformReal(z_.low[0], z_.high[0]);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override
  {
    const auto* n = horiz(near);
    auto* h = horiz(state);
    h->setX(clamp(n->getX() + rng_.uniformReal(-distance, distance), 0));
    h->setY(clamp(n->getY() + rng_.uniformReal(-distance, distance), 1));
    h->setYaw(wrapAngle(n->getYaw() + rng_.uniformReal(-M_PI, M_PI)));
    depthOf(state) = std::min(z_.high[0], std::max(z_.low[0], depthOf(near) +
                                                                   rng_.uniformReal(-distance, distance)));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override
  {
    const auto* n = horiz(mean);
    auto* h = horiz(state);
    h->setX(clamp(n->getX() + rng_.gaussian(0.0, stdDev), 0));
    h->setY(clamp(n->getY() + rng_.gaussian(0.0, stdDev), 1));
    h->setYaw(wrapAngle(n->getYaw() + rng_.gaussian(0.0, stdDev)));
    depthOf(state) =
        std::min(z_.high[0], std::max(z_.low[0], depthOf(mean) + rng_.gaussian(0.0, stdDev)));
  }

private:
  double clamp(double v, int i) const { return std::min(xy_.high[i], std::max(xy_.low[i], v)); }
  ob::RealVectorBounds xy_{ 2 };
  ob::RealVectorBounds z_{ 1 };
};

/// DiscreteMotionValidator plus the climb limit: an edge whose depth change exceeds
/// tan(max_pitch) times its horizontal Dubins length is invalid.
class ClimbMotionValidator : public ob::DiscreteMotionValidator
{
public:
  ClimbMotionValidator(ob::SpaceInformation* si, const ob::DubinsStateSpace* dubins, double tan_pitch)
    : ob::DiscreteMotionValidator(si), dubins_(dubins), tan_pitch_(tan_pitch)
  {
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    return climbOk(s1, s2) && ob::DiscreteMotionValidator::checkMotion(s1, s2);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override
  {
    if (!climbOk(s1, s2))
    {
      if (lastValid.first != nullptr)
        si_->copyState(lastValid.first, s1);
      lastValid.second = 0.0;
      return false;
    }
    return ob::DiscreteMotionValidator::checkMotion(s1, s2, lastValid);
  }

private:
  bool climbOk(const ob::State* s1, const ob::State* s2) const
  {
    const double lh = dubins_->distance(horiz(s1), horiz(s2));
    return std::fabs(depthOf(s2) - depthOf(s1)) <= tan_pitch_ * lh + kEps;
  }
  const ob::DubinsStateSpace* dubins_;
  double tan_pitch_;
};

/// RRT-Connect with a seeded RNG and a deterministic (linear) nearest-neighbour search.
class SeededRRTConnect : public og::RRTConnect
{
public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTConnect(si)
  {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

}  // namespace

// ---------- primitives and paths ---------------------------------------------------

NavPose advance(const NavPose& from, const Primitive& prim, double r, double s)
{
  NavPose p = from;
  if (prim.type == 'L')
  {
    const double yaw = from.yaw + s / r;
    p.x = from.x + r * (std::sin(yaw) - std::sin(from.yaw));
    p.y = from.y + r * (std::cos(from.yaw) - std::cos(yaw));
    p.yaw = wrapAngle(yaw);
  }
  else if (prim.type == 'R')
  {
    const double yaw = from.yaw - s / r;
    p.x = from.x + r * (std::sin(from.yaw) - std::sin(yaw));
    p.y = from.y + r * (std::cos(yaw) - std::cos(from.yaw));
    p.yaw = wrapAngle(yaw);
  }
  else
  {
    p.x = from.x + s * std::cos(from.yaw);
    p.y = from.y + s * std::sin(from.yaw);
  }
  p.z = from.z + (prim.length_h > kEps ? prim.dz * s / prim.length_h : prim.dz);
  return p;
}

double NavPath::length() const
{
  double l = 0.0;
  for (const Primitive& p : primitives)
    l += std::hypot(p.length_h, p.dz);
  return l;
}

double NavPath::horizontalLength() const
{
  double l = 0.0;
  for (const Primitive& p : primitives)
    l += p.length_h;
  return l;
}

NavPose NavPath::end() const
{
  NavPose p = start;
  for (const Primitive& prim : primitives)
    p = advance(p, prim, turning_radius, prim.length_h);
  return p;
}

NavPath dubinsPath(const NavPose& a, const NavPose& b, double r)
{
  // One space per radius and thread: constructing an OMPL space per call is costly.
  thread_local std::unique_ptr<ob::DubinsStateSpace> space;
  thread_local double space_r = -1.0;
  if (!space || space_r != r)
  {
    space = std::make_unique<ob::DubinsStateSpace>(r);
    space_r = r;
  }
  ob::State* sa = space->allocState();
  ob::State* sb = space->allocState();
  sa->as<ob::SE2StateSpace::StateType>()->setXY(a.x, a.y);
  sa->as<ob::SE2StateSpace::StateType>()->setYaw(a.yaw);
  sb->as<ob::SE2StateSpace::StateType>()->setXY(b.x, b.y);
  sb->as<ob::SE2StateSpace::StateType>()->setYaw(b.yaw);
  const ob::DubinsStateSpace::DubinsPath dp = space->dubins(sa, sb);
  space->freeState(sa);
  space->freeState(sb);

  NavPath path;
  path.start = a;
  path.turning_radius = r;
  for (int k = 0; k < 3; ++k)
  {
    const double len = dp.length_[k] * r;
    if (len <= 1e-12)
      continue;
    const char type = dp.type_[k] == ob::DubinsStateSpace::DUBINS_LEFT ?
                          'L' :
                          (dp.type_[k] == ob::DubinsStateSpace::DUBINS_RIGHT ? 'R' : 'S');
    path.primitives.push_back(Primitive{ type, len, 0.0 });
  }
  spreadDz(&path.primitives, b.z - a.z);
  return path;
}

std::vector<PathPose> Navigator::interpolate(const NavPath& path, double resolution)
{
  if (!(resolution > 0.0))
    throw std::invalid_argument("interpolate: resolution must be > 0");
  std::vector<PathPose> out;
  NavPose cur = path.start;
  double s0 = 0.0;
  double next = 0.0;
  double climb = path.primitives.empty() ? 0.0 :
                                           std::atan2(path.primitives[0].dz, path.primitives[0].length_h);
  for (const Primitive& prim : path.primitives)
  {
    const double l3 = std::hypot(prim.length_h, prim.dz);
    climb = std::atan2(prim.dz, prim.length_h);
    while (next < s0 + l3 - 1e-9)
    {
      const double frac = l3 > kEps ? (next - s0) / l3 : 0.0;
      const NavPose p = advance(cur, prim, path.turning_radius, frac * prim.length_h);
      out.push_back(PathPose{ p.x, p.y, p.z, p.yaw, climb, next });
      next += resolution;
    }
    cur = advance(cur, prim, path.turning_radius, prim.length_h);
    s0 += l3;
  }
  out.push_back(PathPose{ cur.x, cur.y, cur.z, wrapAngle(cur.yaw), climb, s0 });
  return out;
}

const char* toString(NavStatus status)
{
  switch (status)
  {
    case NavStatus::SUCCESS: return "success";
    case NavStatus::INVALID_VEHICLE: return "invalid vehicle";
    case NavStatus::INVALID_START: return "invalid start";
    case NavStatus::INVALID_GOAL: return "invalid goal";
    case NavStatus::NO_PATH: return "no path within the time budget";
  }
  return "?";
}

const char* toString(PlanMethod method)
{
  switch (method)
  {
    case PlanMethod::NONE: return "none";
    case PlanMethod::TRIVIAL: return "trivial";
    case PlanMethod::DIRECT: return "direct";
    case PlanMethod::HELIX: return "helix";
    case PlanMethod::SAMPLED: return "sampled";
  }
  return "?";
}

// ---------- Navigator --------------------------------------------------------------

struct Navigator::Impl
{
  struct Entry
  {
    PlanResult result;
    double budget = 0.0;  ///< budget a NO_PATH result was obtained with
    std::list<std::string>::iterator lru;
  };
  std::list<std::string> lru;  ///< most recent first
  std::unordered_map<std::string, Entry> cache;
};

Navigator::Navigator(NavWorld world, NavConfig config)
  : world_(std::move(world)), config_(config), impl_(std::make_unique<Impl>())
{
  if (!(world_.seabed_z + world_.seabed_clearance < -world_.surface_clearance))
    throw std::invalid_argument("navigation: no valid depth between seabed + clearance and surface - clearance");
  if (world_.safety_margin < 0.0 || world_.seabed_clearance < 0.0 || world_.surface_clearance < 0.0)
    throw std::invalid_argument("navigation: margins and clearances must be >= 0");
  for (const Cylinder& c : world_.cylinders)
    if (!(c.radius > 0.0))
      throw std::invalid_argument("navigation: structure '" + c.name + "' has a non-positive radius");
  if (!(config_.check_resolution > 0.0) || !(config_.cache_rounding > 0.0) || config_.local_margin < 0.0)
    throw std::invalid_argument("navigation: check_resolution and cache_rounding must be > 0");
}

Navigator::~Navigator() = default;

void Navigator::clearCache()
{
  impl_->cache.clear();
  impl_->lru.clear();
}

bool Navigator::isValid(double x, double y, double z, std::string* why) const
{
  char buf[160];
  if (z < world_.seabed_z + world_.seabed_clearance)
  {
    if (why)
    {
      std::snprintf(buf, sizeof(buf), "z %.2f is below seabed %.2f + clearance %.2f", z, world_.seabed_z,
                    world_.seabed_clearance);
      *why = buf;
    }
    return false;
  }
  if (z > -world_.surface_clearance)
  {
    if (why)
    {
      std::snprintf(buf, sizeof(buf), "z %.2f is above the surface clearance (z <= %.2f)", z,
                    -world_.surface_clearance);
      *why = buf;
    }
    return false;
  }
  for (const Cylinder& c : world_.cylinders)
  {
    const double r = c.radius + world_.safety_margin;
    if (z < c.z_top + world_.safety_margin && (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) < r * r)
    {
      if (why)
        *why = "inside the safety margin of structure '" + c.name + "'";
      return false;
    }
  }
  return true;
}

bool Navigator::isPathValid(const NavPath& path, double max_pitch) const
{
  const double tan_pitch = std::tan(max_pitch);
  const double zlo = world_.seabed_z + world_.seabed_clearance;
  const double zhi = -world_.surface_clearance;
  if (!isValid(path.start.x, path.start.y, path.start.z))
    return false;
  NavPose cur = path.start;
  for (const Primitive& prim : path.primitives)
  {
    if (!climbOk(prim, tan_pitch))
      return false;
    const NavPose end = advance(cur, prim, path.turning_radius, prim.length_h);
    // Depth is linear along a primitive: its end points bound it.
    if (std::min(cur.z, end.z) < zlo - kEps || std::max(cur.z, end.z) > zhi + kEps)
      return false;
    for (const Cylinder& c : world_.cylinders)
    {
      const double rr = c.radius + world_.safety_margin;
      // Quick prune: a primitive stays within horizontal distance length_h of its start.
      if (std::hypot(c.x - cur.x, c.y - cur.y) - rr > prim.length_h)
        continue;
      if (minClearance(cur, prim, path.turning_radius, c.x, c.y, c.z_top + world_.safety_margin) < rr - kEps)
        return false;
    }
    cur = end;
  }
  return true;
}

bool Navigator::tryHelix(const NavVehicle& v, const NavPose& start, const NavPose& goal, NavPath* out) const
{
  const double r = v.turning_radius;
  const double tan_pitch = std::tan(v.max_pitch);
  const NavPath d = dubinsPath(start, goal, r);
  const double dz = goal.z - start.z;
  const double needed = std::fabs(dz) / tan_pitch;
  const double lh = d.horizontalLength();
  const double circle = 2.0 * M_PI * r;
  const int loops = std::max(1, static_cast<int>(std::ceil((needed - lh) / circle - 1e-9)));
  // Deterministic order: loops at the start (left, right), then at the goal (left, right).
  for (int variant = 0; variant < 4; ++variant)
  {
    NavPath h;
    h.start = start;
    h.turning_radius = r;
    const Primitive loop{ (variant % 2 == 0) ? 'L' : 'R', loops * circle, 0.0 };
    if (variant < 2)
      h.primitives.push_back(loop);
    for (const Primitive& p : d.primitives)
      h.primitives.push_back(Primitive{ p.type, p.length_h, 0.0 });
    if (variant >= 2)
      h.primitives.push_back(loop);
    spreadDz(&h.primitives, dz);
    if (isPathValid(h, v.max_pitch))
    {
      *out = h;
      return true;
    }
  }
  return false;
}

PlanResult Navigator::plan(const NavVehicle& vehicle, const NavPose& start_in, const NavPose& goal_in,
                           double time_budget)
{
  ++stats_.queries;
  const double budget = time_budget > 0.0 ? time_budget : config_.time_budget;
  NavPose start = start_in, goal = goal_in;
  start.yaw = wrapAngle(start.yaw);
  goal.yaw = wrapAngle(goal.yaw);

  // Cache key: vehicle limits and rounded endpoints.
  const double q = config_.cache_rounding;
  char key[320];
  std::snprintf(key, sizeof(key), "%.9g|%.9g|%.9g|%ld|%ld|%ld|%ld|%ld|%ld|%ld|%ld", vehicle.speed,
                vehicle.turning_radius, vehicle.max_pitch, std::lround(start.x / q), std::lround(start.y / q),
                std::lround(start.z / q), std::lround(start.yaw / 1e-4), std::lround(goal.x / q),
                std::lround(goal.y / q), std::lround(goal.z / q), std::lround(goal.yaw / 1e-4));
  const std::string k(key);
  if (config_.cache_size > 0)
  {
    auto it = impl_->cache.find(k);
    if (it != impl_->cache.end() &&
        (it->second.result.status != NavStatus::NO_PATH || budget <= it->second.budget))
    {
      impl_->lru.splice(impl_->lru.begin(), impl_->lru, it->second.lru);
      ++stats_.cache_hits;
      PlanResult r = it->second.result;
      r.cached = true;
      return r;
    }
  }

  std::uint32_t seed = fnv1a(k) ^ (config_.seed * 2654435761u);
  if (seed == 0)
    seed = 1;
  PlanResult r = planUncached(vehicle, start, goal, budget, seed);
  switch (r.method)
  {
    case PlanMethod::DIRECT: ++stats_.direct; break;
    case PlanMethod::HELIX: ++stats_.helix; break;
    case PlanMethod::SAMPLED: ++stats_.sampled; break;
    default: break;
  }
  if (!r.ok())
    ++stats_.failed;

  if (config_.cache_size > 0 && r.status != NavStatus::INVALID_VEHICLE)
  {
    auto it = impl_->cache.find(k);
    if (it != impl_->cache.end())
    {
      impl_->lru.erase(it->second.lru);
      impl_->cache.erase(it);
    }
    impl_->lru.push_front(k);
    impl_->cache[k] = Impl::Entry{ r, budget, impl_->lru.begin() };
    while (impl_->cache.size() > config_.cache_size)
    {
      impl_->cache.erase(impl_->lru.back());
      impl_->lru.pop_back();
    }
  }
  return r;
}

PlanResult Navigator::planUncached(const NavVehicle& v, const NavPose& start, const NavPose& goal,
                                   double time_budget, std::uint32_t seed)
{
  PlanResult res;
  auto fail = [&res](NavStatus st, const std::string& why) {
    res.status = st;
    res.method = PlanMethod::NONE;
    res.message = std::string(toString(st)) + ": " + why;
    return res;
  };
  if (!(v.speed > 0.0) || !(v.turning_radius > 0.0) || !(v.max_pitch > 0.0) || !(v.max_pitch < M_PI / 2))
    return fail(NavStatus::INVALID_VEHICLE, "vehicle '" + v.name + "' needs speed > 0, turning_radius > 0, "
                                                                 "0 < max_pitch < pi/2");
  std::string why;
  if (!isValid(start.x, start.y, start.z, &why))
    return fail(NavStatus::INVALID_START, why);
  if (!isValid(goal.x, goal.y, goal.z, &why))
    return fail(NavStatus::INVALID_GOAL, why);

  const double r = v.turning_radius;
  auto succeed = [&](PlanMethod m, const NavPath& p) {
    res.status = NavStatus::SUCCESS;
    res.method = m;
    res.path = p;
    res.length = p.length();
    res.duration = res.length / v.speed;
    res.message = toString(m);
    return res;
  };

  if (std::fabs(start.x - goal.x) < kEps && std::fabs(start.y - goal.y) < kEps &&
      std::fabs(start.z - goal.z) < kEps && std::fabs(wrapAngle(start.yaw - goal.yaw)) < 1e-9)
  {
    NavPath p;
    p.start = start;
    p.turning_radius = r;
    return succeed(PlanMethod::TRIVIAL, p);
  }

  // 1. Direct manoeuvre: Dubins curve with a linear depth change.
  const NavPath direct = dubinsPath(start, goal, r);
  const double tan_pitch = std::tan(v.max_pitch);
  const bool climb_ok = std::fabs(goal.z - start.z) <= tan_pitch * direct.horizontalLength() + kEps;
  if (climb_ok && isPathValid(direct, v.max_pitch))
    return succeed(PlanMethod::DIRECT, direct);
  // 2. Too steep: whole turning circles at one end.
  NavPath helix;
  if (!climb_ok && tryHelix(v, start, goal, &helix))
    return succeed(PlanMethod::HELIX, helix);

  // 3. Sampling: RRT-Connect over Dubins(R) x R(z) in a local box.
  ++stats_.sampler_runs;
  const double pad = config_.local_margin + 6.0 * r;
  auto space = std::make_shared<ob::CompoundStateSpace>();
  auto dub = std::make_shared<ob::DubinsStateSpace>(r);
  ob::RealVectorBounds bxy(2);
  bxy.setLow(0, std::min(start.x, goal.x) - pad);
  bxy.setHigh(0, std::max(start.x, goal.x) + pad);
  bxy.setLow(1, std::min(start.y, goal.y) - pad);
  bxy.setHigh(1, std::max(start.y, goal.y) + pad);
  dub->setBounds(bxy);
  auto zsp = std::make_shared<ob::RealVectorStateSpace>(1);
  zsp->setBounds(world_.seabed_z + world_.seabed_clearance, -world_.surface_clearance);
  space->addSubspace(dub, 1.0);
  space->addSubspace(zsp, 1.0);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed ^ 0x9e3779b9u); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([this, &si](const ob::State* s) {
    const auto* h = horiz(s);
    return si->satisfiesBounds(s) && isValid(h->getX(), h->getY(), depthOf(s));
  });
  si->setMotionValidator(std::make_shared<ClimbMotionValidator>(si.get(), dub.get(), tan_pitch));
  si->setStateValidityCheckingResolution(config_.check_resolution / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<> s0(space), s1(space);
  horiz(s0.get())->setXY(start.x, start.y);
  horiz(s0.get())->setYaw(start.yaw);
  depthOf(s0.get()) = start.z;
  horiz(s1.get())->setXY(goal.x, goal.y);
  horiz(s1.get())->setYaw(goal.yaw);
  depthOf(s1.get()) = goal.z;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s0, s1);
  auto planner = std::make_shared<SeededRRTConnect>(si, seed);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(time_budget));
  if (st != ob::PlannerStatus::EXACT_SOLUTION)
  {
    char buf[120];
    std::snprintf(buf, sizeof(buf), "sampling found no path in %.3g s (%s)", time_budget, st.asString().c_str());
    return fail(NavStatus::NO_PATH, buf);
  }
  std::vector<NavPose> verts;
  for (const ob::State* s : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
  {
    const auto* h = horiz(s);
    verts.push_back(NavPose{ h->getX(), h->getY(), depthOf(s), h->getYaw() });
  }
  verts.front() = start;
  verts.back() = goal;

  // Greedy deterministic shortcut: from each vertex jump to the farthest vertex the
  // direct Dubins + depth edge reaches validly; every kept edge is re-verified here.
  NavPath out;
  out.start = start;
  out.turning_radius = r;
  int checks = 0;
  std::size_t i = 0;
  while (i + 1 < verts.size())
  {
    std::size_t chosen = 0;
    for (std::size_t j = verts.size() - 1; j > i; --j)
    {
      if (j != i + 1 && checks >= config_.max_shortcut_checks)
        continue;
      ++checks;
      const NavPath e = dubinsPath(verts[i], verts[j], r);
      if (isPathValid(e, v.max_pitch))
      {
        chosen = j;
        for (const Primitive& p : e.primitives)
          out.primitives.push_back(p);
        break;
      }
    }
    if (chosen == 0)
      return fail(NavStatus::NO_PATH, "sampled path failed re-verification");
    i = chosen;
  }
  if (!isPathValid(out, v.max_pitch))
    return fail(NavStatus::NO_PATH, "sampled path failed re-verification");
  return succeed(PlanMethod::SAMPLED, out);
}

MatrixResult Navigator::distanceMatrix(const NavVehicle& vehicle, const std::vector<NavPoint>& points,
                                       double time_budget)
{
  MatrixResult m;
  const std::size_t n = points.size();
  m.n = n;
  m.durations.assign(n * n, -1.0);
  m.lengths.assign(n * n, -1.0);
  m.methods.assign(n * n, PlanMethod::NONE);
  std::vector<bool> valid(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    std::string why;
    valid[i] = isValid(points[i].x, points[i].y, points[i].z, &why);
    if (!valid[i])
      m.invalid_points.push_back(std::to_string(i) + ": " + why);
    else
    {
      m.durations[i * n + i] = 0.0;
      m.lengths[i * n + i] = 0.0;
      m.methods[i * n + i] = PlanMethod::TRIVIAL;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
    {
      if (i == j)
        continue;
      if (!valid[i] || !valid[j])
      {
        ++m.unreachable;
        continue;
      }
      const NavPoint& a = points[i];
      const NavPoint& b = points[j];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double yaw = std::hypot(dx, dy) > 1e-9 ? std::atan2(dy, dx) : 0.0;
      const PlanResult r = plan(vehicle, NavPose{ a.x, a.y, a.z, yaw }, NavPose{ b.x, b.y, b.z, yaw }, time_budget);
      if (r.cached)
        ++m.cache_hits;
      if (!r.ok())
      {
        ++m.unreachable;
        continue;
      }
      m.durations[i * n + j] = r.duration;
      m.lengths[i * n + j] = r.length;
      m.methods[i * n + j] = r.method;
      if (r.method == PlanMethod::DIRECT)
        ++m.direct;
      else if (r.method == PlanMethod::HELIX)
        ++m.helix;
      else if (r.method == PlanMethod::SAMPLED)
        ++m.sampled;
    }
  return m;
}

}  // namespace nav
}  // namespace auv_sim
