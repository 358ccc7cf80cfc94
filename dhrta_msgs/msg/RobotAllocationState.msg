# Where a robot is now and what it has done/been given so far: the starting
# state of a Goal Allocation run (e.g. reallocating a lost robot's goals from
# the other robots' current positions).
string robot                    # name of a robot of the request
geometry_msgs/Point position    # current position
string waypoint                 # optional: current waypoint name (for a distance matrix)
float64 makespan                # accumulated makespan so far, s (>= 0)
float64 travel                  # accumulated travel time so far, s (>= 0)
string[] goals                  # goals already assigned to it, in order (names of request goals); not reallocated
