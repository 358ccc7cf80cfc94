# A robot of the fleet, as the DHRTA allocation sees it (Carreno et al., ICAPS 2020).
string name                 # unique, a valid PDDL identifier
string[] capabilities       # capability names, e.g. "take-image"; at least one
geometry_msgs/Point start   # start position, mission frame (ENU metres)
string start_waypoint       # optional: start waypoint name (looked up in a distance matrix)
float64 speed               # cruise speed, m/s (> 0)
# Optional energy model (ours, beyond the paper: only the makespan estimate and
# the improvement phase of GoalAllocation see it; RD and GA are the paper's).
float64 energy_capacity           # battery capacity (any unit, e.g. Wh), >= 0; 0 = no energy limit
float64 energy_used               # already used at the start, in [0, energy_capacity]; 0 = full
float64 energy_per_metre          # consumption per metre travelled, >= 0
float64 energy_per_action_second  # consumption per second of goal execution, >= 0
# Optional data-buffer model (ours): goals add Goal.data units, emptied at a surface point.
float64 data_capacity             # buffer capacity, units, >= 0; 0 = no data limit
float64 data_initial              # units in the buffer at the start, >= 0
