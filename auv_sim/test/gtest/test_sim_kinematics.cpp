/// \file test_sim_kinematics.cpp
/// \brief Fossen's J(eta) against hand-computed cases, the pitch guard, and the
/// vehicle limits under saturating commands.

#include <gtest/gtest.h>

#include <cmath>

#include "auv_sim/kinematics.h"

using namespace auv_sim;

namespace
{
Vector6 eta(double phi, double theta, double psi)
{
  Vector6 e;
  e << 0, 0, -10, phi, theta, psi;
  return e;
}
Vector6 nu(double u, double v, double w, double p, double q, double r)
{
  Vector6 n;
  n << u, v, w, p, q, r;
  return n;
}
void expectNear(const Vector6& a, const Vector6& b, double tol = 1e-9)
{
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(a(i), b(i), tol) << "component " << i;
}
}  // namespace

TEST(Kinematics, IdentityAtZeroAttitude)
{
  const Matrix6 J = jacobianJ(eta(0, 0, 0));
  EXPECT_TRUE(J.isApprox(Matrix6::Identity(), 1e-12));
}

TEST(Kinematics, PureYaw90MapsSurgeToPlusY)
{
  expectNear(etaDot(eta(0, 0, M_PI / 2), nu(1, 0, 0, 0, 0, 0)), nu(0, 1, 0, 0, 0, 0));
  // sway (body +y, left) then points to world -x
  expectNear(etaDot(eta(0, 0, M_PI / 2), nu(0, 1, 0, 0, 0, 0)), nu(-1, 0, 0, 0, 0, 0));
  // yaw 180: surge to -x
  expectNear(etaDot(eta(0, 0, M_PI), nu(2, 0, 0, 0, 0, 0)), nu(-2, 0, 0, 0, 0, 0));
}

TEST(Kinematics, PitchDownDives)
{
  // theta = 30 deg, nose down (FLU body, ENU world): x_dot = u cos30, z_dot = -u sin30
  const Vector6 d = etaDot(eta(0, M_PI / 6, 0), nu(2, 0, 0, 0, 0, 0));
  expectNear(d, nu(2 * std::cos(M_PI / 6), 0, -1.0, 0, 0, 0));
  // heave at theta = 90 deg - eps... at 30 deg: body w maps to x sin30, z cos30
  const Vector6 h = etaDot(eta(0, M_PI / 6, 0), nu(0, 0, 1, 0, 0, 0));
  expectNear(h, nu(0.5, 0, std::cos(M_PI / 6), 0, 0, 0));
  // pitch then yaw: theta = 45, psi = 90: surge -> (0, cos45, -sin45)
  const Vector6 py = etaDot(eta(0, M_PI / 4, M_PI / 2), nu(1, 0, 0, 0, 0, 0));
  expectNear(py, nu(0, std::sqrt(0.5), -std::sqrt(0.5), 0, 0, 0));
}

TEST(Kinematics, RotationIsOrthonormal)
{
  const Eigen::Matrix3d R = rotationR(0.3, -0.7, 2.1);
  EXPECT_TRUE((R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Kinematics, TransformTAtRollAndPitch)
{
  // zero attitude: identity
  EXPECT_TRUE(transformT(0, 0).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  // roll 90 deg: q (body pitch rate) becomes yaw rate: psi_dot = sin(phi)/cos(theta) q = q
  const Eigen::Vector3d r90 = transformT(M_PI / 2, 0) * Eigen::Vector3d(0, 1, 0);
  EXPECT_NEAR(r90(0), 0, 1e-12);
  EXPECT_NEAR(r90(1), 0, 1e-12);
  EXPECT_NEAR(r90(2), 1, 1e-12);
  // pitch 45 deg: r gives phi_dot = tan45 r = r, psi_dot = r / cos45
  const Eigen::Vector3d p45 = transformT(0, M_PI / 4) * Eigen::Vector3d(0, 0, 1);
  EXPECT_NEAR(p45(0), 1.0, 1e-12);
  EXPECT_NEAR(p45(1), 0.0, 1e-12);
  EXPECT_NEAR(p45(2), std::sqrt(2.0), 1e-12);
  // J's lower block is T
  const Matrix6 J = jacobianJ(eta(0.2, 0.3, 1.0));
  const Eigen::Matrix3d lower = J.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d upper_right = J.topRightCorner<3, 3>();
  const Eigen::Matrix3d lower_left = J.bottomLeftCorner<3, 3>();
  EXPECT_TRUE(lower.isApprox(transformT(0.2, 0.3), 1e-12));
  EXPECT_TRUE(upper_right.isZero());
  EXPECT_TRUE(lower_left.isZero());
}

TEST(Kinematics, TransformTInverseInvertsT)
{
  const Eigen::Matrix3d I = transformT(0.4, -0.6) * transformTInverse(0.4, -0.6);
  EXPECT_TRUE(I.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(Kinematics, PitchedTurnDoesNotRoll)
{
  KinematicLimits lim;
  WaterColumn water{-100.0, 0.0};
  Vector6 e = eta(0, 0.3, 0);
  KinematicCommand cmd;
  cmd.surge = 1.5;
  cmd.yaw_rate = 0.3;
  cmd.pitch = 0.3;
  for (int k = 0; k < 200; ++k)
    e = integrate(e, saturate(cmd, e, lim), 0.05, water, lim);
  EXPECT_NEAR(e(3), 0.0, 1e-6);
  EXPECT_NEAR(e(4), 0.3, 1e-6);
}

TEST(Kinematics, PitchSingularityIsGuarded)
{
  const Eigen::Matrix3d T = transformT(0.1, M_PI / 2);
  EXPECT_TRUE(T.allFinite());
  EXPECT_NEAR(guardPitch(M_PI / 2), M_PI / 2 - kPitchGuard, 1e-15);
  EXPECT_NEAR(guardPitch(-M_PI), -(M_PI / 2 - kPitchGuard), 1e-15);
  EXPECT_DOUBLE_EQ(guardPitch(0.3), 0.3);
}

TEST(Kinematics, WrapAngle)
{
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-12);
}

TEST(Kinematics, SaturatingCommandsRespectLimits)
{
  KinematicLimits lim;
  lim.max_surge = 1.5;
  lim.max_yaw_rate = 0.3;
  lim.turning_radius = 8.0;
  lim.max_pitch = 0.35;
  lim.max_depth_rate = 0.5;
  WaterColumn water{-100.0, 0.0};
  Vector6 e = eta(0, 0, 0);
  KinematicCommand cmd;
  cmd.surge = 10.0;
  cmd.yaw_rate = 5.0;
  cmd.pitch = 1.4;   // far beyond max_pitch
  cmd.heave = -3.0;  // dive hard
  const double dt = 0.05;
  double max_u = 0, max_r = 0, max_th = 0, max_zdot = 0;
  for (int k = 0; k < 4000; ++k)
  {
    const Vector6 n = saturate(cmd, e, lim);
    const Vector6 next = integrate(e, n, dt, water, lim);
    max_u = std::max(max_u, n(0));
    max_r = std::max(max_r, std::abs(wrapAngle(next(5) - e(5))) / dt);
    max_th = std::max(max_th, std::abs(next(4)));
    max_zdot = std::max(max_zdot, std::abs(next(2) - e(2)) / dt);
    e = next;
  }
  EXPECT_LE(max_u, 1.5 + 1e-12);
  EXPECT_NEAR(max_u, 1.5, 1e-12);                      // it does reach the limit
  // turning radius binds before 0.3 rad/s (0.1% slack: the attitude moves inside a step)
  EXPECT_LE(max_r, 1.5 / 8.0 * 1.001);
  EXPECT_GT(max_r, 0.9 * 1.5 / 8.0);
  EXPECT_LE(max_th, 0.35 + 1e-12);
  EXPECT_NEAR(max_th, 0.35, 1e-3);
  EXPECT_LE(max_zdot, 0.5 + 1e-6);
  EXPECT_NEAR(max_zdot, 0.5, 1e-3);
  EXPECT_GE(e(2), -100.0);                             // stops at the seabed
  EXPECT_NEAR(e(2), -100.0, 1e-9);
}

TEST(Kinematics, NeverAboveTheSurfaceAndYawRateAtRest)
{
  KinematicLimits lim;
  WaterColumn water{-100.0, 0.0};
  Vector6 e = eta(0, 0, 0);
  e(2) = -1.0;
  KinematicCommand up;
  up.surge = 1.0;
  up.pitch = -1.0;  // nose up
  up.heave = 5.0;
  for (int k = 0; k < 400; ++k)
  {
    e = integrate(e, saturate(up, e, lim), 0.05, water, lim);
    ASSERT_LE(e(2), 0.0);
  }
  EXPECT_NEAR(e(2), 0.0, 1e-9);
  // reverse surge is not allowed; at rest the yaw rate limit is max_yaw_rate
  KinematicCommand spin;
  spin.surge = -1.0;
  spin.yaw_rate = -9.0;
  const Vector6 n = saturate(spin, e, lim);
  EXPECT_DOUBLE_EQ(n(0), 0.0);
  EXPECT_NEAR(etaDot(e, n)(5), -lim.max_yaw_rate, 1e-12);  // heading rate psi_dot
  // hover: surge and sway of either sign, |(u, v)| <= max_surge, heading rate up to
  // max_yaw_rate whatever the surge (no turning radius: the course is held by sway)
  KinematicCommand crab;
  crab.hover = true;
  crab.surge = -3.0;
  crab.sway = 4.0;
  crab.yaw_rate = 9.0;
  const Vector6 c = saturate(crab, e, lim);
  EXPECT_NEAR(c(0), -0.6 * lim.max_surge, 1e-12);
  EXPECT_NEAR(c(1), 0.8 * lim.max_surge, 1e-12);
  EXPECT_NEAR(etaDot(e, c)(5), lim.max_yaw_rate, 1e-12);
}

TEST(Kinematics, Rk4StraightLineIsExact)
{
  WaterColumn water{-100.0, 0.0};
  const KinematicLimits lim;
  Vector6 e = eta(0, 0, M_PI / 4);
  for (int k = 0; k < 100; ++k)
    e = integrate(e, nu(1, 0, 0, 0, 0, 0), 0.1, water, lim);
  EXPECT_NEAR(e(0), 10 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(e(1), 10 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(e(2), -10.0, 1e-9);
}

TEST(Kinematics, ConstantTurnFollowsACircle)
{
  // u = 1, r = 1/R: a circle of radius R = 10 about (0, 10); half a turn ends at (0, 20).
  WaterColumn water{-100.0, 0.0};
  const KinematicLimits lim;
  Vector6 e = eta(0, 0, 0);
  const int n = 600;
  const double dt = M_PI * 10.0 / n;
  for (int k = 0; k < n; ++k)
    e = integrate(e, nu(1, 0, 0, 0, 0, 0.1), dt, water, lim);
  EXPECT_NEAR(e(0), 0.0, 1e-3);
  EXPECT_NEAR(e(1), 20.0, 1e-3);
  EXPECT_NEAR(std::abs(e(5)), M_PI, 1e-3);
}
