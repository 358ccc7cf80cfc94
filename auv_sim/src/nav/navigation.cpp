/// \file navigation.cpp
/// \brief ROS-free navigation core: direct Dubins + depth manoeuvres, helices and
///        OMPL RRT-Connect over Dubins(R) x R(z) with a climb-angle motion check.

#include "auv_sim/navigation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <list>
#include <stdexcept>
#include <unordered_map>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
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

NavPose toPose(const ob::SE2StateSpace::StateType* h, double z)
{
  return NavPose{ h->getX(), h->getY(), z, h->getYaw() };
}

/// SE(2) with the Dubins metric and Dubins interpolation of radius r (asymmetric, not
/// a metric space), computed with auv_sim::nav::dubinsPath.
class DubinsSpace : public ob::SE2StateSpace
{
public:
  explicit DubinsSpace(double r) : r_(r) { setName("AuvDubins" + getName()); }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  double distance(const ob::State* a, const ob::State* b) const override
  {
    return dubinsPath(toPose(a->as<StateType>(), 0.0), toPose(b->as<StateType>(), 0.0), r_).horizontalLength();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override
  {
    const NavPose a = toPose(from->as<StateType>(), 0.0);
    const NavPath p = dubinsPath(a, toPose(to->as<StateType>(), 0.0), r_);
    double s = std::min(1.0, std::max(0.0, t)) * p.horizontalLength();
    NavPose cur = a;
    for (const Primitive& prim : p.primitives)
    {
      const double step = std::min(s, prim.length_h);
      cur = advance(cur, prim, r_, step);
      s -= step;
      if (s <= 0.0)
        break;
    }
    auto* out = state->as<StateType>();
    out->setXY(cur.x, cur.y);
    out->setYaw(cur.yaw);
  }

private:
  double r_;
};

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
/// tan(max_pitch) times its horizontal Dubins length is invalid.  When `exact` is given,
/// checkMotion(s1, s2) uses it (the analytic line/arc-cylinder test of the very same
/// Dubins + linear-depth edge) instead of checking interpolated states; the last-valid
/// variant (not used by RRT-Connect) always checks states every check_resolution.
class ClimbMotionValidator : public ob::DiscreteMotionValidator
{
public:
  using ExactCheck = std::function<bool(const ob::State*, const ob::State*)>;
  ClimbMotionValidator(ob::SpaceInformation* si, const DubinsSpace* dubins, double tan_pitch,
                       ExactCheck exact)
    : ob::DiscreteMotionValidator(si), dubins_(dubins), tan_pitch_(tan_pitch), exact_(std::move(exact))
  {
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    if (!climbOk(s1, s2))
    {
      ++invalid_;
      return false;
    }
    if (!exact_)
      return ob::DiscreteMotionValidator::checkMotion(s1, s2);
    const bool ok = si_->isValid(s2) && exact_(s1, s2);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override
  {
    if (!climbOk(s1, s2))
    {
      if (lastValid.first != nullptr)
        si_->copyState(lastValid.first, s1);
      lastValid.second = 0.0;
      ++invalid_;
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
  const DubinsSpace* dubins_;
  double tan_pitch_;
  ExactCheck exact_;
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

namespace
{
double mod2pi(double v)
{
  v = std::fmod(v, 2.0 * M_PI);
  if (v < 0)
    v += 2.0 * M_PI;
  if (v > 2.0 * M_PI - 1e-10)  // a full turn from rounding is no turn
    v = 0.0;
  return v;
}
}  // namespace

NavPath dubinsPath(const NavPose& a, const NavPose& b, double r)
{
  // The six Dubins words (Dubins 1957) in the normalised form of Shkel & Lumelsky 2001
  // (as in A. Walker's dubins.c).  Every candidate is integrated and kept only if it
  // really ends at b, so no numerical corner case can return a wrong curve.  (OMPL
  // 1.5.2's DubinsStateSpace is not used: Debian builds it with assertions that abort
  // on some near-degenerate inputs.)
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double d = std::hypot(dx, dy) / r;
  const double th = d > 1e-12 ? mod2pi(std::atan2(dy, dx)) : 0.0;
  const double al = mod2pi(a.yaw - th), be = mod2pi(b.yaw - th);
  const double sa = std::sin(al), sb = std::sin(be), ca = std::cos(al), cb = std::cos(be);
  const double cab = std::cos(al - be), d2 = d * d;
  struct Cand
  {
    const char* word;
    double t, p, q;
    bool ok;
  };
  Cand c[6];
  {
    const double p2 = 2 + d2 - 2 * cab + 2 * d * (sa - sb);
    const double t1 = std::atan2(cb - ca, d + sa - sb);
    c[0] = { "LSL", mod2pi(t1 - al), std::sqrt(std::max(0.0, p2)), mod2pi(be - t1), p2 >= -1e-12 };
  }
  {
    const double p2 = 2 + d2 - 2 * cab + 2 * d * (sb - sa);
    const double t1 = std::atan2(ca - cb, d - sa + sb);
    c[1] = { "RSR", mod2pi(al - t1), std::sqrt(std::max(0.0, p2)), mod2pi(t1 - be), p2 >= -1e-12 };
  }
  {
    const double p2 = -2 + d2 + 2 * cab + 2 * d * (sa + sb);
    const double p = std::sqrt(std::max(0.0, p2));
    const double t0 = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    c[2] = { "LSR", mod2pi(t0 - al), p, mod2pi(t0 - be), p2 >= -1e-12 };
  }
  {
    const double p2 = -2 + d2 + 2 * cab - 2 * d * (sa + sb);
    const double p = std::sqrt(std::max(0.0, p2));
    const double t0 = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    c[3] = { "RSL", mod2pi(al - t0), p, mod2pi(be - t0), p2 >= -1e-12 };
  }
  {
    const double t0 = (6. - d2 + 2 * cab + 2 * d * (sa - sb)) / 8.;
    const double phi = std::atan2(ca - cb, d - sa + sb);
    const bool ok = std::fabs(t0) <= 1.0;
    const double p = ok ? mod2pi(2 * M_PI - std::acos(t0)) : 0.0;
    const double t = mod2pi(al - phi + mod2pi(p / 2.));
    c[4] = { "RLR", t, p, mod2pi(al - be - t + p), ok };
  }
  {
    const double t0 = (6. - d2 + 2 * cab + 2 * d * (sb - sa)) / 8.;
    const double phi = std::atan2(ca - cb, d + sa - sb);
    const bool ok = std::fabs(t0) <= 1.0;
    const double p = ok ? mod2pi(2 * M_PI - std::acos(t0)) : 0.0;
    const double t = mod2pi(-al - phi + p / 2.);
    c[5] = { "LRL", t, p, mod2pi(be - al - t + p), ok };
  }

  NavPath best;
  best.start = a;
  best.turning_radius = r;
  double best_len = std::numeric_limits<double>::infinity();
  const double tol = 1e-6 * std::max(1.0, r + std::hypot(dx, dy));
  for (const Cand& k : c)
  {
    if (!k.ok)
      continue;
    const double len = (k.t + k.p + k.q) * r;
    if (len >= best_len)
      continue;
    NavPath cand;
    cand.start = a;
    cand.turning_radius = r;
    const double ls[3] = { k.t, k.p, k.q };
    for (int i = 0; i < 3; ++i)
      if (ls[i] * r > 1e-12)
        cand.primitives.push_back(Primitive{ k.word[i], ls[i] * r, 0.0 });
    const NavPose e = cand.end();
    if (std::hypot(e.x - b.x, e.y - b.y) > tol || std::fabs(wrapAngle(e.yaw - b.yaw)) > 1e-6)
      continue;
    best = cand;
    best_len = len;
  }
  if (!std::isfinite(best_len))
    throw std::logic_error("dubinsPath: no Dubins word reaches the goal (bug)");
  spreadDz(&best.primitives, b.z - a.z);
  return best;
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
  // The depth change needs a horizontal length of at least |dz| / tan(max_pitch).
  // Candidates that are that long: (a) whole turning circles at the start or at the
  // goal followed/preceded by the Dubins curve (a helix), (b) two Dubins curves through
  // a via pose around the midpoint (an extended loop).  The depth change is spread
  // uniformly (constant climb angle), so the 3-D length grows with the horizontal
  // length: the shortest collision-free candidate is taken.
  const double r = v.turning_radius;
  const double tan_pitch = std::tan(v.max_pitch);
  const NavPath d = dubinsPath(start, goal, r);
  const double dz = goal.z - start.z;
  const double needed = std::fabs(dz) / tan_pitch;
  const double lh = d.horizontalLength();
  const double circle = 2.0 * M_PI * r;
  const int loops = std::max(1, static_cast<int>(std::ceil((needed - lh) / circle - 1e-9)));
  std::vector<std::pair<double, std::vector<Primitive>>> cands;
  for (int variant = 0; variant < 4; ++variant)
  {
    std::vector<Primitive> prims;
    const Primitive loop{ (variant % 2 == 0) ? 'L' : 'R', loops * circle, 0.0 };
    if (variant < 2)
      prims.push_back(loop);
    prims.insert(prims.end(), d.primitives.begin(), d.primitives.end());
    if (variant >= 2)
      prims.push_back(loop);
    cands.emplace_back(lh + loops * circle, prims);
  }
  const double mx = 0.5 * (start.x + goal.x), my = 0.5 * (start.y + goal.y);
  for (double f : { 0.2, 0.3, 0.4, 0.5 })
    for (int k = 0; k < 12; ++k)
    {
      const double phi = 2.0 * M_PI * k / 12;
      NavPose via{ mx + f * needed * std::cos(phi), my + f * needed * std::sin(phi), 0.0, 0.0 };
      for (int h = 0; h < 8; ++h)
      {
        via.yaw = wrapAngle(2.0 * M_PI * h / 8);
        NavPose s0 = start, g0 = goal;
        s0.z = g0.z = via.z = 0.0;
        const NavPath p1 = dubinsPath(s0, via, r);
        const NavPath p2 = dubinsPath(via, g0, r);
        const double l = p1.horizontalLength() + p2.horizontalLength();
        if (l < needed - 1e-9)
          continue;
        std::vector<Primitive> prims = p1.primitives;
        prims.insert(prims.end(), p2.primitives.begin(), p2.primitives.end());
        cands.emplace_back(l, prims);
      }
    }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& c : cands)
  {
    NavPath h;
    h.start = start;
    h.turning_radius = r;
    h.primitives = c.second;
    for (Primitive& p : h.primitives)
      p.dz = 0.0;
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
  auto dub = std::make_shared<DubinsSpace>(r);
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
  ClimbMotionValidator::ExactCheck exact;
  if (config_.exact_motion_check)
    exact = [this, r, &v](const ob::State* a, const ob::State* b) {
      const auto *ha = horiz(a), *hb = horiz(b);
      return isPathValid(dubinsPath(NavPose{ ha->getX(), ha->getY(), depthOf(a), ha->getYaw() },
                                    NavPose{ hb->getX(), hb->getY(), depthOf(b), hb->getYaw() }, r),
                         v.max_pitch);
    };
  si->setMotionValidator(std::make_shared<ClimbMotionValidator>(si.get(), dub.get(), tan_pitch, exact));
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

  // Deterministic shortening with a budget of edge checks: greedy "farthest reachable"
  // shortcuts over the tree's vertices, then over poses taken every turning radius
  // along the result (so corners can be cut), while the path gets shorter.  Every
  // kept edge is checked exactly, so the result is valid by construction.
  int checks = 0;
  auto greedy = [&](const std::vector<NavPose>& vs, NavPath* out) {
    out->start = start;
    out->turning_radius = r;
    out->primitives.clear();
    std::size_t i = 0;
    while (i + 1 < vs.size())
    {
      std::size_t chosen = 0;
      for (std::size_t j = vs.size() - 1; j > i; --j)
      {
        if (j != i + 1 && checks >= config_.max_shortcut_checks)
          continue;
        ++checks;
        const NavPath e = dubinsPath(vs[i], vs[j], r);
        if (isPathValid(e, v.max_pitch))
        {
          chosen = j;
          out->primitives.insert(out->primitives.end(), e.primitives.begin(), e.primitives.end());
          break;
        }
      }
      if (chosen == 0)
        return false;
      i = chosen;
    }
    return true;
  };
  NavPath out;
  if (!greedy(verts, &out))
    return fail(NavStatus::NO_PATH, "sampled path failed re-verification");
  for (int pass = 0; pass < 4 && checks < config_.max_shortcut_checks; ++pass)
  {
    const double step = std::max(r, out.length() / 60.0);
    std::vector<NavPose> dense;
    for (const PathPose& p : interpolate(out, step))
      dense.push_back(NavPose{ p.x, p.y, p.z, p.yaw });
    dense.front() = start;
    dense.back() = goal;
    NavPath shorter;
    if (!greedy(dense, &shorter) || shorter.length() >= out.length() - 1e-6)
      break;
    out = shorter;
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
