# A running mission, as the mission coordinator tracks it: latched on
# /mission_status, republished on every change (a goal's state, an action's
# feedback, a robot's plan). Times are mission seconds (the simulator's clock
# times the speed factor), -1 when not known yet.
Header header                 # stamp: ROS time of the change
string mission
string coordination           # decentralised | centralised
float64 mission_time
bool started                  # execution started (allocation and planning done)
bool finished
bool complete                 # finished with every goal achieved
uint32 goals_achieved
uint32 goals_failed           # failed, unallocated or unachievable
MissionGoalState[] goals
RobotProgress[] robots
