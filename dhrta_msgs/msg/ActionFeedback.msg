# What an executor reports about a dispatched action (ROSPlan's
# rosplan_dispatch_msgs/ActionFeedback). ENABLED: it started (at start effects
# hold); ACHIEVED: it finished (at end effects hold); FAILED /
# PRECONDITION_FALSE: it did not, the dispatcher stops and reports failure.
uint8 ACTION_ENABLED = 0
uint8 ACTION_DISPATCHED_TO_GOAL_STATE = 1
uint8 ACTION_SUCCEEDED_TO_GOAL_STATE = 2
uint8 ACTION_ACHIEVED = 3
uint8 ACTION_FAILED = 4
uint8 ACTION_PRECONDITION_FALSE = 5

int32 action_id
int32 plan_id
uint8 status
diagnostic_msgs/KeyValue[] information
