#pragma once
/// \file kinematics.h
/// \brief 6-DOF kinematics of an AUV (no ROS): eta_dot = J(eta) nu.
///
/// Fossen, "Handbook of Marine Craft Hydrodynamics and Motion Control" (2011),
/// section 2.2.1, eqs. (2.40)-(2.41): eta = [x y z phi theta psi] (position and
/// zyx Euler angles), nu = [u v w p q r] (body linear and angular velocities),
/// J(eta) = diag(R(Theta), T(Theta)), R = Rz(psi) Ry(theta) Rx(phi),
///
///          | 1  sin(phi)tan(theta)  cos(phi)tan(theta) |
///   T   =  | 0  cos(phi)           -sin(phi)           |
///          | 0  sin(phi)/cos(theta) cos(phi)/cos(theta)|
///
/// Fossen writes these for NED/FRD; the formulas are the same for any right-handed
/// pair, and here they are used for the ENU world (z up, as UUV Simulator) with a
/// forward-left-up body frame (REP 103): at zero attitude surge moves +x, psi = 90°
/// maps surge to +y, and a positive pitch puts the nose down (z_dot = -u sin(theta)).
///
/// Singularity: T is undefined at theta = ±90°.  Every function here clamps theta to
/// ±(pi/2 - kPitchGuard) first (kPitchGuard = 1e-3 rad); the vehicles' own pitch
/// limit (max_pitch < pi/2, checked by the mission loader) keeps them far from it.

#include <Eigen/Dense>

#include "auv_sim/mission.h"

namespace auv_sim
{

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Distance (rad) kept from theta = ±pi/2.
constexpr double kPitchGuard = 1e-3;

/// theta clamped to [-(pi/2 - kPitchGuard), pi/2 - kPitchGuard].
double guardPitch(double theta);

/// Angle wrapped to (-pi, pi].
double wrapAngle(double a);

/// R(Theta): body-to-world rotation, zyx convention (Fossen eq. 2.18).
Eigen::Matrix3d rotationR(double phi, double theta, double psi);

/// T(Theta): body angular rates -> Euler-angle rates (Fossen eq. 2.41); theta guarded.
Eigen::Matrix3d transformT(double phi, double theta);

/// T(Theta)^-1: Euler-angle rates -> body angular rates, [p q r] = T^-1 [phi_dot theta_dot psi_dot].
Eigen::Matrix3d transformTInverse(double phi, double theta);

/// J(eta) = diag(R, T) (Fossen eq. 2.40).
Matrix6 jacobianJ(const Vector6& eta);

/// eta_dot = J(eta) nu.
Vector6 etaDot(const Vector6& eta, const Vector6& nu);

/// Kinematic limits of one vehicle (from its VehicleSpec).
struct KinematicLimits
{
  double max_surge = 1.5;       ///< m/s; surge is saturated to [0, max_surge]
  double max_yaw_rate = 0.3;    ///< rad/s, heading rate psi_dot; also <= u cos(theta) / turning_radius
  double turning_radius = 8.0;  ///< m
  double max_pitch = 0.35;      ///< rad
  double max_depth_rate = 0.5;  ///< m/s, |z_dot| in the world
  double pitch_gain = 1.0;      ///< 1/s: q = pitch_gain (theta_cmd - theta)
  double roll_gain = 1.0;       ///< 1/s: p = -roll_gain phi (the vehicle is roll-stable)

  static KinematicLimits fromSpec(const VehicleSpec& v);
};

/// Commands of the path-following controller.
struct KinematicCommand
{
  double surge = 0.0;     ///< desired u, m/s
  double yaw_rate = 0.0;  ///< desired r, rad/s
  double pitch = 0.0;     ///< desired theta, rad (positive = nose down)
  double heave = 0.0;     ///< desired w, m/s (vertical thrusters)
  /// Hover-capable translation: (surge, sway) is the body's horizontal velocity, of
  /// either sign, so the vehicle moves along a line while its heading turns freely.
  bool hover = false;
  double sway = 0.0;      ///< desired v, m/s (hover only)
};

/// The body velocity nu a command produces, with every limit applied (saturation):
/// 0 <= u <= max_surge; heading rate |psi_dot| <= min(max_yaw_rate, u cos(theta) /
/// turning_radius) (horizontal turning radius >= turning_radius) unless u = 0 (then
/// <= max_yaw_rate: the vehicle may turn on the spot with thrusters); with `hover`,
/// |(u, v)| <= max_surge (either sign) and |psi_dot| <= max_yaw_rate (the course is
/// the line the controller holds, not the heading, so no turning radius applies);
/// |theta_cmd| <= max_pitch; w chosen so that |z_dot| <= max_depth_rate.  The
/// Euler-angle rates (phi_dot = -roll_gain phi, theta_dot = pitch_gain (theta_cmd -
/// theta), psi_dot) are mapped to body rates with T^-1, so a pitched, turning
/// vehicle does not roll.
Vector6 saturate(const KinematicCommand& cmd, const Vector6& eta, const KinematicLimits& lim);

/// Vertical bounds of the water column.
struct WaterColumn
{
  double seabed_z = -100.0;
  double surface_z = 0.0;
};

/// One fixed step of classical RK4 on eta_dot = J(eta) nu (nu held constant over
/// the step), then theta guarded and clamped to +/-max_pitch, psi and phi wrapped,
/// the depth change clamped to max_depth_rate * dt (the attitude changes inside
/// the step), and z clamped to [seabed_z, surface_z] (never out of the water).
Vector6 integrate(const Vector6& eta, const Vector6& nu, double dt, const WaterColumn& water,
                  const KinematicLimits& lim);

}  // namespace auv_sim
