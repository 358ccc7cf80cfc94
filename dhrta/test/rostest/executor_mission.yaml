# Waypoints for the action executor's rostest (executor_sim.test): those of
# auv_sim/config/test_mission.yaml, which the simulator and navigation load, plus
# `in_bop1`, a point inside structure bop1 that no path can reach.
waypoints:
  - {name: wp0, x: 0, y: 0, z: -10}
  - {name: wp1, x: 60, y: 0, z: -20}
  - {name: wp2, x: 60, y: 60, z: -25}
  - {name: wp3, x: 95, y: 40, z: -50}
  - {name: wp4, x: -40, y: 50, z: -45}
  - {name: wp5, x: 0, y: -20, z: -10}
  - {name: wp6, x: 30, y: 30, z: 0}
  - {name: in_bop1, x: 100, y: 40, z: -55}
  - {name: v1wp, x: 100, y: 47.5, z: -44}   # beside bop1 4 m above its top: valve v1
# the valve beside v1wp (auv_sim's bop1 has v1 and v2): valve actions there act on v1 only
structures:
  - {name: bop1, valves: [{name: v1, waypoint: v1wp}]}
