# Travel distances between named waypoints, e.g. the names + lengths of the
# navigation service DistanceMatrix.srv response (same layout, -1 = unreachable).
# Empty names = no matrix (allocation uses Euclidean distance).
# A leg whose end is a waypoint not named here (a robot start without a
# start_waypoint) falls back to Euclidean distance; every goal waypoint must be named.
string[] names      # n waypoint names, unique
float64[] metres    # n*n row-major: metres[i*n + j] = distance names[i] -> names[j]; negative = unreachable
