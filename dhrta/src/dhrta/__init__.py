"""dhrta: decentralised heterogeneous AUV missions (allocation + temporal planning).

The modules in this package are plain Python with no rospy import, except the
``*_ros`` modules that wrap them as nodes.
"""
