# Mission of the action executor's rostest (executor_sim.test): the world of
# auv_sim/config/test_mission.yaml, which the simulator and navigation load, plus
# `in_bop1`, a point inside structure bop1 that no path can reach, and `v1wp`
# beside bop1 4 m above its top, the waypoint of valve v1 (valve actions there act
# on v1 only). The executor reads it with the mission loader, as in a real run.
mission: {name: sim-test, seabed_z: -60.0, safety_margin: 2.0}
vehicles:
  - name: auv1
    capabilities: [take-image, inspect-valve, identify-structure]
    start: {x: 0, y: 0, z: -10, yaw: 0}
    speed: 1.5
    max_yaw_rate: 0.3
    turning_radius: 8.0
    max_pitch: 0.35
    max_depth_rate: 0.5
    energy: {capacity: 1000, initial: 1000, per_metre: 0.1, per_action_second: 0.05}
  - name: auv2
    capabilities: [take-rock-sample, take-soil-sample, manipulate-valve, inspect-valve]
    start: {x: 0, y: 30, z: -15, yaw: 1.5708}
    speed: 1.0
    max_yaw_rate: 0.25
    turning_radius: 6.0
    max_pitch: 0.3
    max_depth_rate: 0.4
    energy: {capacity: 800, initial: 600, per_metre: 0.12, per_action_second: 0.08}
  - name: auv3
    capabilities: [take-image, take-soil-sample]
    start: {x: -20, y: -10, z: -5, yaw: 3.1416}
    speed: 2.0
    energy: {capacity: 500, per_metre: 0.08}
waypoints:
  - {name: wp0, x: 0, y: 0, z: -10}
  - {name: wp1, x: 60, y: 0, z: -20}
  - {name: wp2, x: 60, y: 60, z: -25}
  - {name: wp3, x: 95, y: 40, z: -50}   # beside bop1
  - {name: wp4, x: -40, y: 50, z: -45}  # beside bop2
  - {name: wp5, x: 0, y: -20, z: -10}   # dock
  - {name: wp6, x: 30, y: 30, z: 0}     # surface
  - {name: in_bop1, x: 100, y: 40, z: -55}
  - {name: v1wp, x: 100, y: 47.5, z: -44}
structures:
  - {name: bop1, x: 100, y: 40, radius: 3.0, height: 12.0, valves: [{name: v1, state: closed, waypoint: v1wp}, {name: v2, state: open}]}
  - {name: bop2, x: -40, y: 56, radius: 2.5, height: 10.0, valves: [{name: v3}]}
docks:
  - {name: dock1, waypoint: wp5, rate: 5.0}
surface_points:
  - {name: sp1, waypoint: wp6}
goals:   # ignored by auv_sim
  - {type: take-image, waypoint: wp2}
