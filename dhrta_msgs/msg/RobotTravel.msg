# One robot's own travel times over the waypoints of the request's distances
# (e.g. read off a domain's movement actions): they override distance / speed.
string robot
float64[] seconds   # n*n row-major over distances.names; negative = unreachable for this robot
