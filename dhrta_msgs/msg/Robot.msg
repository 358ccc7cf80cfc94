# A robot of the fleet, as the DHRTA allocation sees it (Carreno et al., ICAPS 2020).
string name                 # unique, a valid PDDL identifier
string[] capabilities       # capability names, e.g. "take-image"; at least one
geometry_msgs/Point start   # start position, mission frame (ENU metres)
string start_waypoint       # optional: start waypoint name (looked up in a distance matrix)
float64 speed               # cruise speed, m/s (> 0)
