#!/usr/bin/env python3
"""rostest (executor_sim.test): dispatches actions to auv1's action_executor and
checks its ActionFeedback, the vehicle's final pose and the simulator's world.

navigation to wp1, a long take_image there cancelled (ENABLED then FAILED, nothing
imaged), take_image, then to the waypoint beside valve v1 and valve_inspection
(only v1 inspected): ENABLED then ACHIEVED; navigation into
bop1 (no path) and a rock sample auv1 has no sampler for: FAILED with a reason;
an action of auv2 and a repeated action id: no feedback at all; an unknown action
of auv1: FAILED naming it. Waits are bounded by wall time; no timing is asserted."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import ActionDispatch, ActionFeedback
from dhrta_msgs.srv import SimGetWorldState
from nav_msgs.msg import Odometry

WAIT = 90.0  # wall s bound on each wait (a hang fails; no timing is asserted)
PLAN = 7
WP1 = (60.0, 0.0, -20.0)
TERMINAL = (ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE, ActionFeedback.ACTION_FAILED,
            ActionFeedback.ACTION_PRECONDITION_FALSE)


def dispatch(action_id, name, params, duration):
    return ActionDispatch(action_id=action_id, plan_id=PLAN, name=name,
                          parameters=[KeyValue(key=k, value=v) for k, v in params], duration=duration,
                          dispatch_time=0.0)


class ExecutorSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("executor_sim_check")
        cls.check_cancel = rospy.get_param("~check_cancel", True)
        cls.lock = threading.Lock()
        cls.feedback = {}  # action_id -> [(status, {key: value})]
        cls.pose = None
        cls.pub = rospy.Publisher("/auv1/plan_dispatcher/action_dispatch", ActionDispatch, queue_size=10)
        cls.sub = rospy.Subscriber("/auv1/plan_dispatcher/action_feedback", ActionFeedback, cls.on_feedback,
                                   queue_size=100)
        cls.odom = rospy.Subscriber("/auv1/pose_gt", Odometry, cls.on_pose, queue_size=1)
        rospy.wait_for_service("/sim/get_world_state", timeout=WAIT)  # wall time
        rospy.wait_for_service("/navigation/plan_path", timeout=WAIT)
        cls.world = rospy.ServiceProxy("/sim/get_world_state", SimGetWorldState)
        deadline = time.monotonic() + WAIT
        while (cls.pub.get_num_connections() == 0 or cls.sub.get_num_connections() == 0 or cls.pose is None):
            assert time.monotonic() < deadline, "executor topics or pose_gt not connected"
            time.sleep(0.05)

    @classmethod
    def on_feedback(cls, msg):
        with cls.lock:
            cls.feedback.setdefault(msg.action_id, []).append(
                (msg.status, {kv.key: kv.value for kv in msg.information}))

    @classmethod
    def on_pose(cls, msg):
        cls.pose = msg.pose.pose.position

    def statuses(self, action_id):
        with self.lock:
            return list(self.feedback.get(action_id, []))

    def run_action(self, msg):
        self.pub.publish(msg)
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and not rospy.is_shutdown():
            fb = self.statuses(msg.action_id)
            if fb and fb[-1][0] in TERMINAL:
                return fb
            time.sleep(0.02)
        self.fail("no final feedback for action %d (%s): %s" % (msg.action_id, msg.name,
                                                                 self.statuses(msg.action_id)))

    def assert_near_wp1(self):
        """pose_gt comes at ~10 wall Hz, tens of sim metres apart at this speed factor:
        the vehicle has stopped, so its newest pose settles where it ended."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            p = self.pose
            if math.dist((p.x, p.y, p.z), WP1) < 3.0:
                return
            time.sleep(0.05)
        self.fail("auv1 ended at %s, not at wp1 %s" % (p, WP1))

    def test_sequence(self):
        E, A, F = (ActionFeedback.ACTION_ENABLED, ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE,
                   ActionFeedback.ACTION_FAILED)
        # 1. navigation to wp1
        fb = self.run_action(dispatch(0, "navigation", [("auv", "auv1"), ("from", "wp0"), ("to", "wp1")], 40.6))
        self.assertEqual([s for s, _ in fb], [E, A], fb)
        self.assert_near_wp1()

        # 1b. a long action cancelled by the dispatcher (ROSPlan's "cancel_action"): FAILED, no effect
        if self.check_cancel:
            long_image = dispatch(8, "take_image", [("auv", "auv1"), ("poi", "wp1"), ("camera", "cam1")], 4000.0)
            self.pub.publish(long_image)
            deadline = time.monotonic() + WAIT
            while not self.statuses(8) and time.monotonic() < deadline:
                time.sleep(0.01)
            self.assertEqual([s for s, _ in self.statuses(8)], [E])
            cancel = dispatch(8, "cancel_action", [], 0.0)
            fb = self.run_action(cancel)
            self.assertEqual([s for s, _ in fb], [E, F], fb)
            self.assertIn("cancelled", fb[-1][1].get("reason", ""))
            self.assertNotIn("wp1", self.world().state.imaged)

        # 2. take_image there: recorded in the world
        fb = self.run_action(dispatch(1, "take_image", [("auv", "auv1"), ("poi", "wp1"), ("camera", "cam1")], 10.0))
        self.assertEqual([s for s, _ in fb], [E, A], fb)
        self.assertIn("wp1", self.world().state.imaged)

        # 2b. to the waypoint beside valve v1 and inspect it: only v1 (not bop1's v2) is inspected
        fb = self.run_action(dispatch(6, "navigation", [("auv", "auv1"), ("from", "wp1"), ("to", "v1wp")], 40.0))
        self.assertEqual([s for s, _ in fb], [E, A], fb)
        fb = self.run_action(dispatch(7, "valve_inspection", [("auv", "auv1"), ("poi", "v1wp"), ("cad_model", "m")],
                                      25.0))
        self.assertEqual(fb[-1][0], A, fb)
        world = self.world().state
        self.assertIn("v1", world.inspected)
        self.assertNotIn("v2", world.inspected)

        # 3. navigation into a structure: no path, FAILED with the reason, never enabled
        fb = self.run_action(dispatch(2, "navigation", [("auv", "auv1"), ("from", "wp1"), ("to", "in_bop1")], 30.0))
        self.assertEqual([s for s, _ in fb], [F], fb)
        self.assertIn("no path to in_bop1", fb[-1][1].get("reason", ""))

        # 4. the simulator refuses: auv1 has no rock sampler
        fb = self.run_action(dispatch(3, "rock_inspection", [("auv", "auv1"), ("poi", "wp1"), ("s_rock", "s")], 30.0))
        self.assertEqual(fb[-1][0], F, fb)
        self.assertIn("lacks the capability take-rock-sample", fb[-1][1].get("reason", ""))
        self.assertNotIn("wp1", self.world().state.rock_sampled)

        # 5. another robot's action and a repeated id are not executed; an unknown action fails
        self.pub.publish(dispatch(4, "take_image", [("auv", "auv2"), ("poi", "wp1"), ("camera", "c2")], 10.0))
        self.pub.publish(dispatch(1, "take_image", [("auv", "auv1"), ("poi", "wp1"), ("camera", "cam1")], 10.0))
        fb = self.run_action(dispatch(5, "dance", [("auv", "auv1")], 5.0))
        self.assertEqual([s for s, _ in fb], [F], fb)
        self.assertIn("unknown action 'dance'", fb[-1][1].get("reason", ""))
        # the executor handles dispatches in order, so 4 and the repeat of 1 were seen before 5
        self.assertEqual(self.statuses(4), [])
        self.assertEqual([s for s, _ in self.statuses(1)], [E, A])


if __name__ == "__main__":
    rostest.rosrun("dhrta", "executor_sim", ExecutorSim)
