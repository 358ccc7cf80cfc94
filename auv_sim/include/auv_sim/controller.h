#pragma once
/// \file controller.h
/// \brief Line-of-sight path following (no ROS).
///
/// Lookahead-based LOS guidance, Fossen (2011) section 10.3.2, eqs. (10.73)-(10.76):
/// for the active segment with path-tangential angle alpha_k and cross-track error e
/// (horizontal, positive when the vehicle is left of the path), the desired course
/// is chi_d = alpha_k + atan(-e / Delta), Delta the lookahead distance; the yaw rate
/// command is r = k_psi * wrap(chi_d - psi).  Depth is tracked the same way in the
/// vertical plane: the pitch command points the nose at the path's depth Delta ahead
/// (theta_d = -atan((z_ahead - z) / Delta), positive pitch = nose down in the FLU
/// body frame), and the vertical thrusters (heave) remove the remaining depth error.
/// Segments switch when the along-track position passes the segment's end.
///
/// Cross-track tolerance (what the gtests check, with the default config, for a
/// vehicle whose turning radius is at most the path's radius of curvature): at most
/// kStraightTolerance on straight paths once the vehicle has converged onto the
/// first segment and kCurvedTolerance on curved (arc / Dubins-like) paths.
/// Arrival: within acceptance_radius of the last point.  A hover-capable AUV (the
/// vehicles of the paper, e.g. Nessie / Girona 500) can turn on the spot: when the
/// last point lies behind the vehicle and within two turning radii, or when a path
/// starts more than kStartTurnInPlace off the heading, the controller translates
/// along the path at full speed (surge and sway, KinematicCommand::hover) while the
/// heading turns towards it; so a leg takes its length over the speed whatever the
/// heading it starts with, as the navigation costs of the plan count it (they are
/// heading-free), and the vehicle never orbits the goal.

#include <Eigen/Dense>

#include <vector>

#include "auv_sim/kinematics.h"

namespace auv_sim
{

constexpr double kStraightTolerance = 0.5;  ///< m
constexpr double kCurvedTolerance = 2.0;    ///< m
/// A path starting more than this off the heading (rad): translate along it while
/// turning (hover) until the heading is within kAligned of it.
constexpr double kStartTurnInPlace = 0.5;
constexpr double kAligned = 0.05;

/// Tuning of the path follower.
struct FollowerConfig
{
  double lookahead = 6.0;          ///< Delta, m
  double yaw_gain = 1.0;           ///< k_psi, 1/s (saturated by the vehicle limits)
  double heave_gain = 0.5;         ///< 1/s, heave = heave_gain * depth error
  double acceptance_radius = 2.0;  ///< m, arrival at the last point
  double slow_down_distance = 4.0; ///< m; surge ramps down linearly inside it (to 20%)
};

/// Tracks a polyline of 3D points.
class PathFollower
{
public:
  explicit PathFollower(FollowerConfig cfg = FollowerConfig()) : cfg_(cfg) {}

  /// Start following `points` (frame world).  Consecutive duplicates are dropped;
  /// when `from` (the vehicle position) is farther than acceptance_radius from the
  /// first point, it is prepended so the first segment starts at the vehicle.
  /// \return false (and no path) when `points` is empty.
  bool setPath(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& from);
  void clear();

  /// The command for the current pose; also updates progress and arrival.
  KinematicCommand update(const Vector6& eta, const KinematicLimits& lim);

  bool active() const { return !path_.empty(); }
  bool arrived() const { return arrived_; }
  double progress() const;            ///< 0..1 of the path length
  double distanceRemaining() const;   ///< m along the path
  double crossTrackError() const { return cross_track_; }  ///< m, horizontal, |e|
  double verticalError() const { return vertical_error_; } ///< m, |z_path - z|
  double length() const { return total_length_; }
  const std::vector<Eigen::Vector3d>& path() const { return path_; }
  const FollowerConfig& config() const { return cfg_; }
  void setAcceptanceRadius(double r) { cfg_.acceptance_radius = r; }

private:
  FollowerConfig cfg_;
  std::vector<Eigen::Vector3d> path_;
  std::vector<double> cumulative_;  ///< path length up to each point
  double total_length_ = 0.0;
  std::size_t segment_ = 0;
  double covered_ = 0.0;
  double cross_track_ = 0.0;
  double vertical_error_ = 0.0;
  bool arrived_ = false;
  bool started_ = false;   ///< update() has run on this path
  bool aligning_ = false;  ///< translating along the start of the path while turning
};

}  // namespace auv_sim
