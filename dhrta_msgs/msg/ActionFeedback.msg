# What an action interface reports about a dispatched action: ROSPlan's
# rosplan_dispatch_msgs/ActionFeedback, unchanged (same definition, same MD5).
# dhrta's dispatcher reads ENABLED (1): the action started, its at start effects
# hold; SUCCEEDED_TO_GOAL_STATE (2): it finished, its at end effects hold;
# FAILED (10) / PRECONDITION_FALSE (0): it did not, the dispatcher stops and
# reports the failure. The other values are informational.
int32 ACTION_PRECONDITION_FALSE = 0
int32 ACTION_ENABLED = 1
int32 ACTION_DISPATCHED_TO_GOAL_STATE = 1
int32 ACTION_SUCCEEDED_TO_GOAL_STATE = 2
int32 ACTION_DISPATCHED_TO_START_STATE = 3
int32 ACTION_SUCCEEDED_TO_START_STATE = 4
int32 ACTION_FAILED = 10

int32 action_id
int32 plan_id
int32 status
diagnostic_msgs/KeyValue[] information
