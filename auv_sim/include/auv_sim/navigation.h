#pragma once
/// \file navigation.h
/// \brief ROS-free AUV path planning: turning-radius and climb-angle feasible,
///        collision-free paths among vertical cylinders, and distance matrices.
///
/// Stands in for the sampling-based motion planner of Pairet et al. 2018 used by
/// Carreno et al., ICAPS 2020 ("Motion Planner Strategy").  The kinematic model is a
/// Dubins car in the horizontal plane (minimum turning radius R; Dubins 1957)
/// composed with depth: depth changes linearly with horizontal arc length along every
/// edge, so an edge's climb/dive angle is atan(|dz| / horizontal length) and must not
/// exceed max_pitch.  Dubins curves are computed here (dubinsPath, the word formulas
/// of Shkel & Lumelsky 2001), not by OMPL's DubinsStateSpace, whose Debian build
/// aborts on an internal assertion for some near-degenerate inputs.
///
/// A query is answered, in this order, by
///  1. trivial:  start == goal;
///  2. direct:   the Dubins curve start -> goal with a linear depth change, when it is
///               within the climb limit and collision-free (no sampling at all);
///  3. helix:    when the depth change is too steep for the Dubins length, the
///               shortest collision-free lengthened manoeuvre among: whole turning
///               circles (radius R) at the start or at the goal (a helix), and two
///               Dubins curves through a via pose near the midpoint (an extended loop);
///  4. sampled:  OMPL RRT-Connect (Kuffner & LaValle 2000) over the compound space
///               Dubins(R) x R(z) in a local box around start and goal, under a time
///               budget, with a motion validator that rejects edges steeper than
///               max_pitch and then checks the edge against the cylinders analytically
///               (or, optionally, states every check_resolution as OMPL's
///               DiscreteMotionValidator does); the result is shortened
///               deterministically (greedy farthest-reachable shortcuts over its
///               vertices, then over poses along it) and re-verified.
/// Expected failures (invalid start or goal, no path within the budget) are returned
/// as a status with a reason; a straight line is never substituted.
///
/// Frame: ENU, z up, sea surface z = 0, depth negative.  Structures are vertical
/// cylinders standing on the seabed; a state is valid when it is outside every
/// cylinder inflated by the safety margin (radius + margin, top + margin), above
/// seabed + seabed_clearance and below -surface_clearance.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace auv_sim
{
namespace nav
{

/// Kinematic limits of one vehicle that the planner needs.
struct NavVehicle
{
  std::string name;
  double speed = 1.5;           ///< cruise speed, m/s (> 0)
  double turning_radius = 8.0;  ///< minimum horizontal turning radius, m (> 0)
  double max_pitch = 0.35;      ///< maximum climb/dive angle, rad, in (0, pi/2)
};

/// A structure: a vertical cylinder from the seabed up to z_top (absolute z).
struct Cylinder
{
  std::string name;
  double x = 0.0, y = 0.0;
  double radius = 3.0;  ///< m, without the safety margin
  double z_top = -90.0;  ///< m, absolute z of the top (seabed_z + height)
};

/// The static world the paths must stay valid in.
struct NavWorld
{
  double seabed_z = -100.0;        ///< flat seabed, negative
  double safety_margin = 2.0;      ///< kept from every cylinder (sides and top), m
  double seabed_clearance = 1.0;   ///< valid z >= seabed_z + seabed_clearance
  double surface_clearance = 0.0;  ///< valid z <= -surface_clearance (0: surface points are reachable)
  std::vector<Cylinder> cylinders;
};

/// Planner settings (the node reads them from parameters, the bench from argv).
struct NavConfig
{
  double time_budget = 1.0;        ///< default sampling budget per query, s
  std::uint32_t seed = 1;          ///< base seed; each query derives its own from it
  std::size_t cache_size = 200000; ///< max cached queries (LRU); 0 disables the cache
  double check_resolution = 0.25;  ///< state-check step of the discrete motion validator, m
  bool exact_motion_check = true;  ///< sampler edges checked analytically (else states every check_resolution)
  double cache_rounding = 0.01;    ///< cache keys: positions rounded to this (m), yaw to 1e-4 rad
  double local_margin = 60.0;      ///< sampling box = bbox(start, goal) + this + 6 R, m
  int max_shortcut_checks = 3000;  ///< exact edge checks the deterministic shortening may spend
};

/// A pose: position and heading (yaw, rad, ENU: 0 = east, counter-clockwise).
struct NavPose
{
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

/// A point (distance matrix input).
struct NavPoint
{
  double x = 0.0, y = 0.0, z = 0.0;
};

/// One primitive of a path: a left arc, a straight line or a right arc of horizontal
/// length `length_h` (arcs have the vehicle's turning radius) with a linear depth
/// change `dz` over it.
struct Primitive
{
  char type = 'S';        ///< 'L', 'S' or 'R'
  double length_h = 0.0;  ///< m
  double dz = 0.0;        ///< m
};

/// An exact path: the start pose and a sequence of primitives.
struct NavPath
{
  NavPose start;
  double turning_radius = 1.0;
  std::vector<Primitive> primitives;

  double length() const;            ///< 3-D length, m
  double horizontalLength() const;  ///< m
  NavPose end() const;              ///< pose after the last primitive
};

/// A densely interpolated pose along a path.
struct PathPose
{
  double x = 0.0, y = 0.0, z = 0.0;
  double yaw = 0.0;    ///< heading, rad
  double climb = 0.0;  ///< climb angle, rad, positive up (ROS pitch = -climb)
  double s = 0.0;      ///< 3-D arc length from the start, m
};

enum class NavStatus
{
  SUCCESS,
  INVALID_VEHICLE,  ///< non-positive speed or radius, pitch outside (0, pi/2)
  INVALID_START,    ///< inside a structure's margin, below the seabed or above the surface
  INVALID_GOAL,
  NO_PATH           ///< no valid path found within the time budget
};

enum class PlanMethod
{
  NONE,
  TRIVIAL,
  DIRECT,
  HELIX,    ///< helix or extended loop, for a depth change too steep for the Dubins curve
  SAMPLED
};

const char* toString(NavStatus status);
const char* toString(PlanMethod method);

/// The answer to one query.
struct PlanResult
{
  NavStatus status = NavStatus::NO_PATH;
  PlanMethod method = PlanMethod::NONE;
  std::string message;  ///< reason on failure
  NavPath path;         ///< valid only on success
  double length = -1.0;    ///< m, -1 unless success
  double duration = -1.0;  ///< s, length / speed, -1 unless success
  bool cached = false;     ///< answered from the cache
  bool ok() const { return status == NavStatus::SUCCESS; }
};

/// All ordered pairs of a point set.
struct MatrixResult
{
  std::size_t n = 0;
  std::vector<double> durations;  ///< row-major n x n, s; -1 unreachable; 0 diagonal
  std::vector<double> lengths;    ///< row-major n x n, m; -1 unreachable; 0 diagonal
  std::vector<PlanMethod> methods;  ///< row-major n x n
  int unreachable = 0;  ///< off-diagonal unreachable ordered pairs
  int direct = 0, helix = 0, sampled = 0, cache_hits = 0;
  std::vector<std::string> invalid_points;  ///< "i: reason" for every invalid point
};

/// Counters over the lifetime of a Navigator.
struct NavStats
{
  long queries = 0, cache_hits = 0, direct = 0, helix = 0, sampled = 0, failed = 0;
  long sampler_runs = 0;  ///< times the sampling planner was started (0 in direct cases)
};

/// Answers path and distance-matrix queries in one world; caches results.
/// Not thread-safe (one instance per thread).
class Navigator
{
public:
  /// \throws std::invalid_argument on an inconsistent world or config.
  Navigator(NavWorld world, NavConfig config);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  /// Plan from `start` to `goal` for `vehicle`.
  /// \param[in] time_budget  s of sampling allowed if the direct manoeuvres fail;
  ///                         <= 0 uses config().time_budget.
  PlanResult plan(const NavVehicle& vehicle, const NavPose& start, const NavPose& goal,
                  double time_budget = 0.0);

  /// Every ordered pair i != j of `points`: the vehicle leaves points[i] and reaches
  /// points[j] heading along the horizontal bearing from points[i] to points[j] (east
  /// when they are vertically aligned).  This makes the free-water entry the exact
  /// 3-D straight-line distance, so the matrix never undercuts what a vehicle can fly
  /// and differs from the straight line only where structures, the climb limit or the
  /// bounds force it.  An invalid point makes its whole row and column -1 (diagonal too).
  /// \param[in] time_budget  per pair that needs sampling, s; <= 0 uses the default.
  MatrixResult distanceMatrix(const NavVehicle& vehicle, const std::vector<NavPoint>& points,
                              double time_budget = 0.0);

  /// Whether a position is valid; on false `why` (if given) gets the reason.
  bool isValid(double x, double y, double z, std::string* why = nullptr) const;

  /// Whether `path` is valid: every primitive within max_pitch (the turning radius holds
  /// by construction), depth bounds, and the exact (analytic, not sampled) minimum
  /// distance of every line/arc to every cylinder it passes below the top of.
  bool isPathValid(const NavPath& path, double max_pitch) const;

  /// Dense poses along `path` every `resolution` m of 3-D length (plus the end pose).
  static std::vector<PathPose> interpolate(const NavPath& path, double resolution);

  const NavWorld& world() const { return world_; }
  const NavConfig& config() const { return config_; }
  const NavStats& stats() const { return stats_; }
  void clearCache();

private:
  struct Impl;
  PlanResult planUncached(const NavVehicle& vehicle, const NavPose& start, const NavPose& goal,
                          double time_budget, std::uint32_t seed);
  bool tryHelix(const NavVehicle& v, const NavPose& start, const NavPose& goal,
                NavPath* out) const;

  NavWorld world_;
  NavConfig config_;
  NavStats stats_;
  std::unique_ptr<Impl> impl_;
};

/// The Dubins path (Dubins 1957) from `a` to `b` with radius `r` as primitives,
/// with `dz` spread over it in proportion to horizontal length.
NavPath dubinsPath(const NavPose& a, const NavPose& b, double r);

/// Pose reached after horizontal arc length `s` along `prim` (with the depth change
/// pro rata) from `from`.
NavPose advance(const NavPose& from, const Primitive& prim, double r, double s);

}  // namespace nav
}  // namespace auv_sim
