"""``skip_numpy()``: a ROS node that never uses numpy starts without it.

genpy imports numpy (about 0.08 s of CPU, a fifth of such a node's start-up) only
so that a message's float fields also take numpy scalars. The AUV stacks' nodes
(knowledge base, problem, planner and parsing interfaces, dispatcher, executor)
fill their messages with Python numbers; a mission starts some 30 of them at
once on two cores. Called before rospy is imported, this makes genpy's
``import numpy`` fail, so genpy takes Python's number types alone. A node that
imported numpy after it would get an ImportError naming numpy.
"""
import sys


def skip_numpy() -> None:
    if "numpy" not in sys.modules:
        sys.modules["numpy"] = None    # "import numpy" raises ImportError
