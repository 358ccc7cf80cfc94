/// \file nav_service_test.cpp
/// \brief rostest of navigation_node's services (see auv_sim/test/nav_service.test).
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <dhrta_msgs/DistanceMatrix.h>
#include <dhrta_msgs/PlanPath.h>

#include "auv_sim/mission.h"

namespace
{
auv_sim::Mission g_mission;

geometry_msgs::Pose pose(double x, double y, double z, double yaw)
{
  geometry_msgs::Pose p;
  p.position.x = x;
  p.position.y = y;
  p.position.z = z;
  p.orientation.z = std::sin(yaw / 2);
  p.orientation.w = std::cos(yaw / 2);
  return p;
}

double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}
}  // namespace

TEST(NavService, PlanPathAvoidsStructuresAndReportsLengthAndDuration)
{
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("plan_path", ros::Duration(20.0)));
  dhrta_msgs::PlanPath srv;
  srv.request.vehicle = "auv1";
  // wp2 -> wp3 passes bop1 (wp3 stands beside it, below its top).
  srv.request.start = pose(60, 60, -25, 0.0);
  srv.request.goal = pose(95, 40, -50, 0.0);
  ASSERT_TRUE(ros::service::call("plan_path", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const auto& poses = srv.response.path.poses;
  ASSERT_GE(poses.size(), 2u);
  EXPECT_EQ(srv.response.path.header.frame_id, "world");
  EXPECT_NEAR(poses.front().pose.position.x, 60.0, 1e-3);
  EXPECT_NEAR(poses.back().pose.position.x, 95.0, 1e-3);
  EXPECT_NEAR(poses.back().pose.position.z, -50.0, 1e-3);
  EXPECT_NEAR(yawOf(poses.back().pose.orientation), 0.0, 1e-3);
  const double straight = std::sqrt(35.0 * 35.0 + 20.0 * 20.0 + 25.0 * 25.0);
  EXPECT_GE(srv.response.length, straight - 1e-9);
  EXPECT_NEAR(srv.response.duration, srv.response.length / g_mission.findVehicle("auv1")->speed, 1e-9);
  double along = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i)
  {
    const auto& p = poses[i].pose.position;
    for (const auv_sim::Structure& s : g_mission.structures)
    {
      if (p.z < g_mission.seabed_z + s.height + g_mission.safety_margin)
      {
        EXPECT_GE(std::hypot(p.x - s.x, p.y - s.y), s.radius + g_mission.safety_margin - 1e-6) << "pose " << i;
      }
    }
    EXPECT_LE(p.z, 0.0);
    EXPECT_GE(p.z, g_mission.seabed_z);
    if (i > 0)
    {
      const auto& q = poses[i - 1].pose.position;
      along += std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) + (p.z - q.z) * (p.z - q.z));
    }
  }
  EXPECT_LE(along, srv.response.length + 1e-6);
  EXPECT_GE(along, srv.response.length * 0.99);
}

TEST(NavService, UnreachableAndBadRequestsFailCleanly)
{
  ASSERT_TRUE(ros::service::waitForService("plan_path", ros::Duration(20.0)));
  dhrta_msgs::PlanPath srv;
  srv.request.vehicle = "auv1";
  srv.request.start = pose(0, 0, -10, 0);
  srv.request.goal = pose(100, 40, -55, 0);  // inside bop1
  ASSERT_TRUE(ros::service::call("plan_path", srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("bop1"), std::string::npos) << srv.response.message;
  EXPECT_EQ(srv.response.length, -1.0);
  EXPECT_TRUE(srv.response.path.poses.empty());
  srv.request.goal = pose(10, 0, -70, 0);  // below the seabed
  ASSERT_TRUE(ros::service::call("plan_path", srv));
  EXPECT_FALSE(srv.response.success);
  srv.request.vehicle = "nobody";
  srv.request.goal = pose(10, 0, -10, 0);
  ASSERT_TRUE(ros::service::call("plan_path", srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("unknown vehicle"), std::string::npos);
}

TEST(NavService, DistanceMatrixOverTheMissionWaypoints)
{
  ASSERT_TRUE(ros::service::waitForService("distance_matrix", ros::Duration(20.0)));
  dhrta_msgs::DistanceMatrix srv;
  srv.request.vehicle = "auv2";
  for (const auv_sim::Waypoint& w : g_mission.waypoints)
  {
    srv.request.names.push_back(w.name);
    geometry_msgs::Point p;
    p.x = w.x;
    p.y = w.y;
    p.z = w.z;
    srv.request.points.push_back(p);
  }
  srv.request.names.push_back("under");
  geometry_msgs::Point under;
  under.x = 10;
  under.z = -80;  // below the seabed
  srv.request.points.push_back(under);
  ASSERT_TRUE(ros::service::call("distance_matrix", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const std::size_t n = srv.request.points.size();
  ASSERT_EQ(srv.response.names, srv.request.names);
  ASSERT_EQ(srv.response.durations.size(), n * n);
  ASSERT_EQ(srv.response.lengths.size(), n * n);
  EXPECT_EQ(srv.response.unreachable, static_cast<int>(2 * (n - 1)));
  const double speed = g_mission.findVehicle("auv2")->speed;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
    {
      const double l = srv.response.lengths[i * n + j];
      if (i == n - 1 || j == n - 1)
      {
        EXPECT_EQ(l, -1.0);
        EXPECT_EQ(srv.response.durations[i * n + j], -1.0);
        continue;
      }
      const auto &a = srv.request.points[i], &b = srv.request.points[j];
      const double straight = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
      EXPECT_GE(l, straight - 1e-9) << i << "->" << j;
      EXPECT_NEAR(srv.response.durations[i * n + j], l / speed, 1e-9);
    }
  // Bad request: names not one per point.
  srv.request.names.pop_back();
  ASSERT_TRUE(ros::service::call("distance_matrix", srv));
  EXPECT_FALSE(srv.response.success);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "nav_service_test");
  ros::NodeHandle priv("~");
  std::string path;
  if (!priv.getParam("mission", path))
  {
    std::fprintf(stderr, "nav_service_test: ~mission parameter missing\n");
    return 1;
  }
  g_mission = auv_sim::loadMission(path);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
