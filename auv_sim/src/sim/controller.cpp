/// \file controller.cpp
/// \brief Lookahead LOS path following (see controller.h).

#include "auv_sim/controller.h"

#include <algorithm>
#include <cmath>

namespace auv_sim
{

bool PathFollower::setPath(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& from)
{
  clear();
  if (points.empty())
    return false;
  if ((points.front() - from).norm() > cfg_.acceptance_radius)
    path_.push_back(from);
  for (const auto& p : points)
    if (path_.empty() || (p - path_.back()).norm() > 1e-6)
      path_.push_back(p);
  if (path_.size() == 1)  // already there
    path_.push_back(path_.front());
  cumulative_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + (path_[i] - path_[i - 1]).norm();
  total_length_ = cumulative_.back();
  return true;
}

void PathFollower::clear()
{
  path_.clear();
  cumulative_.clear();
  total_length_ = 0.0;
  segment_ = 0;
  covered_ = 0.0;
  cross_track_ = 0.0;
  vertical_error_ = 0.0;
  arrived_ = false;
  started_ = false;
  aligning_ = false;
}

double PathFollower::progress() const
{
  if (arrived_)
    return 1.0;
  return total_length_ > 0.0 ? std::clamp(covered_ / total_length_, 0.0, 1.0) : 0.0;
}

double PathFollower::distanceRemaining() const
{
  return arrived_ ? 0.0 : std::max(0.0, total_length_ - covered_);
}

KinematicCommand PathFollower::update(const Vector6& eta, const KinematicLimits& lim)
{
  KinematicCommand cmd;
  if (path_.size() < 2 || arrived_)
    return cmd;
  const Eigen::Vector3d p = eta.head<3>();
  const double psi = eta(5);
  const Eigen::Vector3d goal = path_.back();
  if ((goal - p).norm() <= cfg_.acceptance_radius)
  {
    arrived_ = true;
    covered_ = total_length_;
    return cmd;
  }

  // Active segment: advance while the along-track position is past its end.
  double t = 0.0;
  Eigen::Vector3d a, b, d;
  for (;;)
  {
    a = path_[segment_];
    b = path_[segment_ + 1];
    d = b - a;
    const double L2 = d.squaredNorm();
    t = L2 > 1e-12 ? (p - a).dot(d) / L2 : 1.0;
    if ((t >= 1.0 || (b - p).norm() < 0.25) && segment_ + 2 < path_.size())
    {
      ++segment_;
      continue;
    }
    break;
  }
  const double L = d.norm();
  covered_ = cumulative_[segment_] + std::clamp(t, 0.0, 1.0) * L;

  const double dist_goal = (goal - p).norm();
  const bool last = segment_ + 2 == path_.size();
  const Eigen::Vector2d dh = d.head<2>();
  const double Lh = dh.norm();
  const double delta = cfg_.lookahead;

  double chi_d = psi;
  double surge = lim.max_surge;
  bool vertical = false;
  if (last && t >= 1.0)
  {
    // Past the end of the last segment: head for the last point directly.
    const Eigen::Vector2d to = (goal - p).head<2>();
    chi_d = to.norm() > 1e-6 ? std::atan2(to.y(), to.x()) : psi;
    cross_track_ = to.norm();
  }
  else if (Lh > 1e-6)
  {
    const Eigen::Vector2d rel = (p - a).head<2>();
    const double e = (dh.x() * rel.y() - dh.y() * rel.x()) / Lh;  // > 0: left of the path
    cross_track_ = std::abs(e);
    chi_d = std::atan2(dh.y(), dh.x()) + std::atan(-e / delta);
  }
  else
  {
    // A vertical segment: hold the heading, descend/climb with the thrusters.
    cross_track_ = (p - a).head<2>().norm();
    surge = 0.0;
    vertical = true;
  }

  // Depth: path depth at the along-track position and Delta ahead.
  const double s_here = std::clamp(t, 0.0, 1.0);
  const double s_ahead = L > 1e-9 ? std::clamp(t + delta / L, 0.0, 1.0) : 1.0;
  const double z_here = a.z() + s_here * d.z();
  const double z_ahead = a.z() + s_ahead * d.z();
  vertical_error_ = std::abs(z_here - p.z());
  cmd.pitch = -std::atan2(z_ahead - p.z(), delta);
  const double z_target = vertical || (last && t >= 1.0) ? b.z() : z_here;
  cmd.heave = (vertical ? 10.0 : cfg_.heave_gain) * (z_target - p.z());
  if (vertical)
    cmd.pitch = 0.0;

  const double heading_error = wrapAngle(chi_d - psi);
  if (dist_goal < cfg_.slow_down_distance)
    surge *= std::max(0.2, dist_goal / cfg_.slow_down_distance);
  // Starting a path well off the heading, or the goal behind and close: the
  // hover-capable AUV moves along the desired course at its speed (surge and sway)
  // while it turns, instead of flying a loop of the turning radius or stopping to
  // turn on the spot, neither of which the heading-free navigation costs count.
  if (!started_)
  {
    started_ = true;
    aligning_ = std::abs(heading_error) > kStartTurnInPlace;
  }
  if (aligning_ && std::abs(heading_error) < kAligned)
    aligning_ = false;
  const bool behind = last && std::abs(heading_error) > M_PI / 2.0 && dist_goal < 2.0 * lim.turning_radius;
  if ((aligning_ || behind) && !vertical)
  {
    cmd.hover = true;
    cmd.surge = surge * std::cos(heading_error);
    cmd.sway = surge * std::sin(heading_error);
  }
  else
    cmd.surge = surge;
  cmd.yaw_rate = cfg_.yaw_gain * heading_error;
  return cmd;
}

}  // namespace auv_sim
