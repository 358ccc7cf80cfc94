#!/usr/bin/env python3
"""rostest: two simulated vehicles; auv1 follows a path planned by navigation_node
around a structure, auv2 stays put.  Checks the pose_gt auv1 ends at, that auv2 did
not move, the battery drawn, a timed action's world effect, and failure injection."""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from dhrta_msgs.msg import (FollowPathAction, FollowPathGoal, PerformActionAction,
                            PerformActionGoal, VehicleStatus)
from dhrta_msgs.srv import PlanPath, PlanPathRequest, SimFailVehicle, SimGetWorldState
from geometry_msgs.msg import Pose, PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import BatteryState

WAIT = 60.0  # wall-clock bound on each wait (a hang fails; no timing is asserted)


def pose(x, y, z, yaw=0.0):
    p = Pose()
    p.position.x, p.position.y, p.position.z = x, y, z
    p.orientation.z, p.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
    return p


class Latest:
    """The last message of a topic."""

    def __init__(self, topic, cls):
        self.msg = None
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=10)

    def _cb(self, msg):
        self.msg = msg

    def wait(self):
        deadline = _wall() + WAIT
        while self.msg is None and _wall() < deadline and not rospy.is_shutdown():
            _wall_sleep(0.05)
        return self.msg


def _wall():
    return time.monotonic()


def _wall_sleep(s):
    time.sleep(s)


class TwoVehicles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_two_vehicles_test")
        cls.odom1 = Latest("/auv1/pose_gt", Odometry)
        cls.odom2 = Latest("/auv2/pose_gt", Odometry)
        cls.status2 = Latest("/auv2/status", VehicleStatus)
        cls.battery1 = Latest("/auv1/battery", BatteryState)
        cls.clock = Latest("/clock", Clock)
        for s in ("/plan_path", "/sim/fail_vehicle", "/sim/get_world_state"):
            rospy.wait_for_service(s, timeout=WAIT)
        cls.follow1 = actionlib.SimpleActionClient("/auv1/follow_path", FollowPathAction)
        cls.act1 = actionlib.SimpleActionClient("/auv1/perform_action", PerformActionAction)
        cls.follow2 = actionlib.SimpleActionClient("/auv2/follow_path", FollowPathAction)
        # wall-clock bound: in fast_as_possible mode a sim-time timeout passes in milliseconds
        deadline = _wall() + WAIT
        for c in (cls.follow1, cls.act1, cls.follow2):
            while not c.wait_for_server(rospy.Duration(1.0)):
                assert _wall() < deadline, "action server missing"
                _wall_sleep(0.05)

    def wait_result(self, client):
        deadline = _wall() + WAIT
        while _wall() < deadline and not rospy.is_shutdown():
            # the goal's status and its result come on two topics: wait for both
            if client.get_state() not in (actionlib.GoalStatus.PENDING, actionlib.GoalStatus.ACTIVE) \
                    and client.get_result() is not None:
                return client.get_result()
            _wall_sleep(0.05)
        self.fail("no action result within %.0f wall seconds" % WAIT)

    def test_scenario(self):
        """One sequential scenario (each step builds on the previous vehicle state)."""
        self.step_follow_planned_path()
        self.step_action_effect()
        self.step_failure_injection()

    def step_follow_planned_path(self):
        start1 = self.odom1.wait()
        start2 = self.odom2.wait()
        self.assertIsNotNone(start1)
        self.assertIsNotNone(start2)
        self.assertEqual(start1.header.frame_id, "world")
        self.assertEqual(start1.child_frame_id, "auv1/base_link")
        self.assertAlmostEqual(start1.pose.pose.position.x, 0.0, places=6)
        b = self.battery1.wait()
        battery0 = b.charge
        self.assertAlmostEqual(battery0, 1000.0, delta=1e-3)
        self.assertAlmostEqual(b.capacity, 1000.0, delta=1e-3)
        self.assertAlmostEqual(b.percentage, 1.0, delta=1e-6)
        t0 = self.clock.wait().clock.to_sec()

        plan = rospy.ServiceProxy("/plan_path", PlanPath)(PlanPathRequest(
            vehicle="auv1", start=pose(0, 0, -10, 0.0), goal=pose(70, 5, -20, 0.0), time_budget=2.0))
        self.assertTrue(plan.success, plan.message)
        self.assertGreater(len(plan.path.poses), 2)
        end = plan.path.poses[-1].pose.position
        # the planned path goes around bop1 (x 35, y 0, r 3 + margin 2): never through it
        for p in plan.path.poses:
            self.assertGreater(math.hypot(p.pose.position.x - 35.0, p.pose.position.y), 3.0)

        goal = FollowPathGoal(path=plan.path, acceptance_radius=1.5)
        self.follow1.send_goal(goal)
        result = self.wait_result(self.follow1)
        self.assertEqual(self.follow1.get_state(), actionlib.GoalStatus.SUCCEEDED, result.message)
        self.assertTrue(result.success)
        self.assertEqual(result.message, "arrived")
        self.assertGreater(result.duration, 0.0)

        _wall_sleep(0.5)  # a few pose_gt periods after arrival
        p1 = self.odom1.msg.pose.pose.position
        dist = math.sqrt((p1.x - end.x) ** 2 + (p1.y - end.y) ** 2 + (p1.z - end.z) ** 2)
        self.assertLessEqual(dist, 1.5 + 1e-6, "auv1 ended %.2f m from the path's end" % dist)
        self.assertGreater(result.distance_travelled, 0.95 * plan.length - 3.0)
        # energy: 0.1 per metre travelled
        self.assertAlmostEqual(self.battery1.msg.charge, battery0 - 0.1 * result.distance_travelled, delta=0.05)
        # sim time advanced at least the travel time
        self.assertGreaterEqual(self.clock.msg.clock.to_sec() - t0, result.duration)

        # auv2 did not move
        p2 = self.odom2.msg.pose.pose.position
        q2 = start2.pose.pose.position
        self.assertAlmostEqual(p2.x, q2.x, places=6)
        self.assertAlmostEqual(p2.y, q2.y, places=6)
        self.assertAlmostEqual(p2.z, q2.z, places=6)
        self.assertEqual(self.status2.wait().odometer, 0.0)
        self.assertEqual(self.status2.msg.mode, "idle")

    def step_action_effect(self):
        self.act1.send_goal(PerformActionGoal(action_type="take-image", target="wp_goal", duration=10.0))
        result = self.wait_result(self.act1)
        self.assertTrue(result.success, result.message)
        self.assertAlmostEqual(result.energy_delta, -0.5, delta=0.01)
        world = rospy.ServiceProxy("/sim/get_world_state", SimGetWorldState)().state
        self.assertIn("wp_goal", world.imaged)
        # out of reach: refused with a reason
        self.act1.send_goal(PerformActionGoal(action_type="take-image", target="wp_start", duration=1.0))
        result = self.wait_result(self.act1)
        self.assertFalse(result.success)
        self.assertIn("not at wp_start", result.message)

    def step_failure_injection(self):
        res = rospy.ServiceProxy("/sim/fail_vehicle", SimFailVehicle)(vehicle="auv2", reason="test")
        self.assertTrue(res.success, res.message)
        path = FollowPathGoal()
        path.path.header.frame_id = "world"
        ps = PoseStamped()
        ps.header.frame_id = "world"
        ps.pose = pose(-30, 40, -15)
        path.path.poses = [ps]
        self.follow2.send_goal(path)
        result = self.wait_result(self.follow2)
        self.assertEqual(self.follow2.get_state(), actionlib.GoalStatus.ABORTED)
        self.assertEqual(result.message, "vehicle failed: test")
        _wall_sleep(0.5)
        self.assertTrue(self.status2.msg.failed)
        self.assertEqual(self.status2.msg.mode, "failed")
        bad = rospy.ServiceProxy("/sim/fail_vehicle", SimFailVehicle)(vehicle="nobody", reason="x")
        self.assertFalse(bad.success)


if __name__ == "__main__":
    rostest.rosrun("auv_sim", "sim_two_vehicles", TwoVehicles)
