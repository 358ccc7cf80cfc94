"""Per-AUV ROSPlan-style stack: knowledge base, problem interface, plan parser and
dispatcher.

The modules without ``_ros`` in their name are plain Python (no rospy): they hold
every decision and are unit-tested directly. ``*_ros`` modules wrap them into
nodes (parameters read once into a checked config, services, topics) and the
scripts in ``dhrta/scripts`` only call their ``main()``.
"""
