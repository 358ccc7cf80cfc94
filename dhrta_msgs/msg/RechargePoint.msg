# A place where robots with an energy model recharge (e.g. a docking station).
string name
geometry_msgs/Point position
float64 rate    # energy per second, > 0
