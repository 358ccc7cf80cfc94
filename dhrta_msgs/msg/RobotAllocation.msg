# The goals allocated to one robot, in execution order.
string robot
int32 region          # Robot Distribution region of the robot, -1 if none (or GA only)
string first_goal     # goal given to it by Robot Distribution, "" if none
string[] goals        # ordered goal names (the first_goal first when the improvement phase kept it first)
float64 makespan      # estimated makespan of this robot: travel + execution time, s
float64 travel        # estimated travel time of this robot, s
