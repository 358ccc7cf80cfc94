# A mission goal: one task at one waypoint needing one capability.
string name                    # unique goal id
string type                    # task type / goal predicate (informational)
string waypoint                # waypoint where the goal is achieved
geometry_msgs/Point position   # position of that waypoint
string capability              # required capability; empty = every robot can do it
float64 duration               # execution time of the task, s (>= 0)
float64 data                   # data units it records (robots with a data model), >= 0
