#!/usr/bin/env python3
"""Fake action executor for the rosplan stack rostest: answers every
ActionDispatch with ACTION_ENABLED at once and ACTION_SUCCEEDED_TO_GOAL_STATE after the
action's duration (divided by ~speed_factor), or ACTION_FAILED for the
dispatch number ~fail_on (0-based; -1: never)."""
import threading

import rospy
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import ActionDispatch, ActionFeedback


def main():
    rospy.init_node("fake_executor")
    fail_on = int(rospy.get_param("~fail_on", -1))
    speed = float(rospy.get_param("~speed_factor", 1.0))
    pub = rospy.Publisher(rospy.get_param("~feedback_topic", "plan_dispatcher/action_feedback"),
                          ActionFeedback, queue_size=100)
    lock = threading.Lock()
    count = [0]

    def reply(msg, status, info=()):
        pub.publish(ActionFeedback(action_id=msg.action_id, plan_id=msg.plan_id, status=status,
                                   information=[KeyValue(k, v) for k, v in info]))

    def on_dispatch(msg):
        if msg.name == "cancel_action":
            return
        with lock:
            n = count[0]
            count[0] += 1
        reply(msg, ActionFeedback.ACTION_ENABLED)
        if n == fail_on:
            reply(msg, ActionFeedback.ACTION_FAILED, [("reason", "fake failure of dispatch %d" % n)])
            return
        t = threading.Timer(max(0.0, msg.duration / speed),
                            lambda: reply(msg, ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE))
        t.daemon = True
        t.start()

    rospy.Subscriber(rospy.get_param("~dispatch_topic", "plan_dispatcher/action_dispatch"), ActionDispatch,
                     on_dispatch, queue_size=100)
    rospy.spin()


if __name__ == "__main__":
    main()
