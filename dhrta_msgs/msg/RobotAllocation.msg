# The goals allocated to one robot, in execution order.
string robot
int32 region          # Robot Distribution region of the robot, -1 if none (or GA only)
string first_goal     # goal given to it by Robot Distribution, "" if none
string[] goals        # ordered goal names (the first_goal first when the improvement phase kept it first)
float64 makespan      # estimated makespan of this robot: travel + execution time, s
float64 travel        # estimated travel time of this robot, s
# Energy model only (robots with energy_capacity > 0; whole-DHRTA requests):
int32 recharges          # recharge detours in the estimate
float64 recharge_time    # time spent recharging in the estimate, s
bool energy_feasible     # false: some goal cannot be reached even after recharging
# Data model only (robots with data_capacity > 0; whole-DHRTA requests):
int32 broadcasts         # buffer-emptying detours in the estimate
float64 broadcast_time   # time spent broadcasting in the estimate, s
