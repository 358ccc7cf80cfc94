# Parameters of the DHRTA allocation services (dhrta/launch/allocation.launch
# loads this file into the allocation node's private namespace).  Read once at
# start-up and checked: a value out of range stops the node with a message
# naming the parameter.
#
# Every parameter is optional: an absent one takes the core's default
# (AllocationConfig in dhrta/include/dhrta/allocation.h, the one place they are
# written).  A mission's own gamma reaches the node with each GoalAllocation
# request (use_gamma, gamma).
#
# gamma: Eq. 5 of Carreno et al. (ICAPS 2020): cost_r(g) = gamma*M_r + (1-gamma)*d.
# In [0, 1]; the paper's value (the default) weighs distance a little above makespan.
# Robot Distribution regions (k-means clusters); 0 = one per robot.  >= 0.
k: 0
# k-means++ seed: the same request always gives the same answer.  >= 0.
seed: 1
# Lloyd iterations of k-means at most.  >= 1.
kmeans_max_iterations: 100
# Improvement phase after Goal Allocation (ours, not the paper's): lowers the
# estimated mission makespan, never raises it.
improve: true
# improve_time_budget_s: wall-clock safety net of the improvement phase, s.  >= 0.
# Cap on accepted improvement moves (the phase also stops at a local optimum),
# so the result does not depend on machine speed.  >= 0.
improve_max_iterations: 1000
