# One action of a plan sent to its executor (ROSPlan's
# rosplan_dispatch_msgs/ActionDispatch). A dispatch named "cancel_action"
# with the id of a running action asks its executor to stop it.
int32 action_id
int32 plan_id
string name
# key = the domain's parameter name (without '?'), value = object
diagnostic_msgs/KeyValue[] parameters
# planned duration, s
float32 duration
# planned start, s after the start of the plan
float32 dispatch_time
