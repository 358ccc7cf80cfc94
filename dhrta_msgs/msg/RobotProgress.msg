# One robot's plan and how far its execution got (MissionStatus).
string name
string[] goals                # allocated to it, in order
uint32 goals_achieved
string plan_status            # none | planned | failed | no-goals
int32 plan_id                 # the plan it executes, -1 before the first dispatch
uint32 replans
bool lost
uint32 actions_planned        # in its current plan
uint32 actions_dispatched
uint32 actions_achieved
uint32 actions_failed
string current_action         # e.g. "navigation auv1 wp0 wp1", "" when idle
float64 planned_makespan      # s, its current plan as planned (-1 without a plan)
float64 executed_end          # mission s its last achieved action ended, -1 before
string dispatch_result        # "" while running; succeeded | failed
