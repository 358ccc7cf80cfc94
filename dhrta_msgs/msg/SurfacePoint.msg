# A place where robots with a data model empty their buffer (a broadcast).
string name
geometry_msgs/Point position
float64 duration   # broadcast time, s (>= 0)
