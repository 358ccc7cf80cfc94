# A parsed plan (ROSPlan's rosplan_dispatch_msgs/CompletePlan), actions by
# dispatch_time.
ActionDispatch[] plan
