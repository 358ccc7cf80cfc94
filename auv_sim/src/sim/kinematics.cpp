/// \file kinematics.cpp
/// \brief Fossen's 6-DOF kinematics (see kinematics.h).

#include "auv_sim/kinematics.h"

#include <algorithm>
#include <cmath>

namespace auv_sim
{

double guardPitch(double theta)
{
  const double lim = M_PI / 2.0 - kPitchGuard;
  return std::clamp(theta, -lim, lim);
}

double wrapAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

Eigen::Matrix3d rotationR(double phi, double theta, double psi)
{
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  Eigen::Matrix3d R;
  R << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,  //
      spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,   //
      -sth, cth * sphi, cth * cphi;
  return R;
}

Eigen::Matrix3d transformT(double phi, double theta)
{
  theta = guardPitch(theta);
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), tth = std::tan(theta);
  Eigen::Matrix3d T;
  T << 1.0, sphi * tth, cphi * tth,  //
      0.0, cphi, -sphi,              //
      0.0, sphi / cth, cphi / cth;
  return T;
}

Eigen::Matrix3d transformTInverse(double phi, double theta)
{
  theta = guardPitch(theta);
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  Eigen::Matrix3d Ti;
  Ti << 1.0, 0.0, -sth,      //
      0.0, cphi, cth * sphi,  //
      0.0, -sphi, cth * cphi;
  return Ti;
}

Matrix6 jacobianJ(const Vector6& eta)
{
  Matrix6 J = Matrix6::Zero();
  J.topLeftCorner<3, 3>() = rotationR(eta(3), eta(4), eta(5));
  J.bottomRightCorner<3, 3>() = transformT(eta(3), eta(4));
  return J;
}

Vector6 etaDot(const Vector6& eta, const Vector6& nu)
{
  return jacobianJ(eta) * nu;
}

KinematicLimits KinematicLimits::fromSpec(const VehicleSpec& v)
{
  KinematicLimits l;
  l.max_surge = v.speed;
  l.max_yaw_rate = v.max_yaw_rate;
  l.turning_radius = v.turning_radius;
  l.max_pitch = v.max_pitch;
  l.max_depth_rate = v.max_depth_rate;
  return l;
}

Vector6 saturate(const KinematicCommand& cmd, const Vector6& eta, const KinematicLimits& lim)
{
  double u = std::clamp(cmd.surge, 0.0, lim.max_surge), v = 0.0;
  if (cmd.hover)
  {
    u = cmd.surge;
    v = cmd.sway;
    const double h = std::hypot(u, v);
    if (h > lim.max_surge)
    {
      u *= lim.max_surge / h;
      v *= lim.max_surge / h;
    }
  }
  const double phi = eta(3), theta = guardPitch(eta(4));
  double rmax = lim.max_yaw_rate;
  if (u > 0.0 && !cmd.hover)
    rmax = std::min(rmax, u * std::cos(theta) / lim.turning_radius);
  const double psi_dot = std::clamp(cmd.yaw_rate, -rmax, rmax);
  const double theta_cmd = std::clamp(cmd.pitch, -lim.max_pitch, lim.max_pitch);
  const Eigen::Vector3d euler_rates(-lim.roll_gain * phi, lim.pitch_gain * (theta_cmd - theta), psi_dot);
  const Eigen::Vector3d pqr = transformTInverse(phi, theta) * euler_rates;

  // World vertical rate z_dot = -u sin(theta) + v cos(theta) sin(phi) + w cos(theta) cos(phi)
  // (third row of R); choose w so that |z_dot| <= max_depth_rate.  When the
  // pitch alone exceeds the limit, w cancels the excess.
  const double c = std::cos(theta) * std::cos(phi);
  const double D = lim.max_depth_rate;
  const double zu = -u * std::sin(theta) + v * std::cos(theta) * std::sin(phi);
  double w = cmd.heave;
  if (c > 1e-6)
  {
    const double wlo = (-D - zu) / c, whi = (D - zu) / c;
    w = std::clamp(w, wlo, whi);
  }
  else
    w = 0.0;
  Vector6 nu;
  nu << u, v, w, pqr(0), pqr(1), pqr(2);
  return nu;
}

Vector6 integrate(const Vector6& eta, const Vector6& nu, double dt, const WaterColumn& water,
                  const KinematicLimits& lim)
{
  const Vector6 k1 = etaDot(eta, nu);
  const Vector6 k2 = etaDot(eta + 0.5 * dt * k1, nu);
  const Vector6 k3 = etaDot(eta + 0.5 * dt * k2, nu);
  const Vector6 k4 = etaDot(eta + dt * k3, nu);
  Vector6 next = eta + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const double dz = lim.max_depth_rate * dt;
  next(2) = std::clamp(next(2), eta(2) - dz, eta(2) + dz);
  next(2) = std::clamp(next(2), water.seabed_z, water.surface_z);
  next(3) = wrapAngle(next(3));
  next(4) = std::clamp(guardPitch(next(4)), -lim.max_pitch, lim.max_pitch);
  next(5) = wrapAngle(next(5));
  return next;
}

}  // namespace auv_sim
