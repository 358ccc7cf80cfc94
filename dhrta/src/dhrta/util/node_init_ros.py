"""``init_node``: rospy.init_node for dhrta's nodes, with a shutdown that does not idle.

rospy's ``signal_shutdown`` joins its registration thread, which sleeps in
0.5 s waits. Its cleanup wakes it as a pre-shutdown hook, before the shutdown
flag is up, so the thread sleeps once more: every node exit took 0.6 s, a
mission's coordinator included. A shutdown hook (run once the flag is up) wakes
it again, so it ends at once. The manager is found through that pre-shutdown
hook, the one reference rospy keeps to it (Noetic's rospy).
"""
from __future__ import annotations

import rospy
import rospy.core
from rospy.impl import registration


def _registration_managers():
    hooks = getattr(rospy.core, "_preshutdown_hooks", [])
    return [h.__self__ for h in hooks if isinstance(getattr(h, "__self__", None), registration.RegManager)]


def init_node(name: str, **kwargs) -> None:
    """``rospy.init_node(name, **kwargs)``, then the hook above."""
    rospy.init_node(name, **kwargs)
    managers = _registration_managers()

    def wake(_reason: str = "") -> None:
        for m in managers:
            with m.cond:
                m.cond.notify_all()

    rospy.core.add_shutdown_hook(wake)
