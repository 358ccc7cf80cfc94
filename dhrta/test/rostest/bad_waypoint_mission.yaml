# The small mission (pddl/missions/small.yaml) with one bad waypoint: soil1 lies
# inside the BOP structure, so no vehicle can reach it.  Only its goal (g7) must be
# lost, named, while every other goal is planned and achieved (dhrta/test/bad_waypoint.test).
# ENU frame `world`, z up, surface z = 0.
mission: {name: small, seabed_z: -60.0, safety_margin: 2.0}
vehicles:
  - name: auv1
    capabilities: [take-image, identify-structure, inspect-valve, manipulate-valve]   # R2
    start: {x: 0, y: 0, z: -10, yaw: 0}
    speed: 1.5
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.1, per_action_second: 0.05}
    data_capacity: 10
  - name: auv2
    capabilities: [take-rock-sample, take-soil-sample, inspect-valve]                  # R4
    start: {x: 0, y: 12, z: -10, yaw: 0}
    speed: 1.2
    turning_radius: 6.0
    energy: {capacity: 800, initial: 800, per_metre: 0.1, per_action_second: 0.05}
    data_capacity: 10
  - name: auv3
    capabilities: [take-image, take-soil-sample, inspect-valve, manipulate-valve]      # R3
    start: {x: 0, y: -12, z: -10, yaw: 0}
    speed: 1.5
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 900, per_metre: 0.1, per_action_second: 0.05}
    data_capacity: 10
waypoints:
  - {name: deploy1, x: 0, y: 0, z: -10}       # starts
  - {name: deploy2, x: 0, y: 12, z: -10}
  - {name: deploy3, x: 0, y: -12, z: -10}
  - {name: bop1_n, x: 100, y: 47.5, z: -45.5}   # beside bop1 (2.5 m above its top), valve v1
  - {name: bop1_s, x: 100, y: 32.5, z: -45.5}   # beside bop1, valve v2
  - {name: bop1_e, x: 107.5, y: 40, z: -45.5}   # beside bop1
  - {name: pipe1, x: 60, y: 70, z: -25}
  - {name: rock1, x: 80, y: -25, z: -55}
  - {name: soil1, x: 101, y: 41, z: -50}   # inside bop1 (radius 3 + margin 2): no path reaches it
  - {name: dock_wp, x: 20, y: -25, z: -30}
  - {name: surf_wp, x: 50, y: 20, z: -1}
structures:
  - name: bop1
    x: 100
    y: 40
    radius: 3.0
    height: 12.0
    valves:
      - {name: v1, state: closed, waypoint: bop1_n}
      - {name: v2, state: open, waypoint: bop1_s}
docks:
  - {name: dock1, waypoint: dock_wp, rate: 5.0}
surface_points:
  - {name: sp1, waypoint: surf_wp}
goals:
  - {name: g1, type: take-image, waypoint: pipe1}
  - {name: g2, type: identify-structure, waypoint: bop1_e, structure: bop1}
  - {name: g3, type: inspect-valve, valve: v1}
  - {name: g4, type: manipulate-valve, valve: v1, state: open}
  - {name: g5, type: inspect-valve, valve: v2}
  - {name: g6, type: take-rock-sample, waypoint: rock1}
  - {name: g7, type: take-soil-sample, waypoint: soil1}
  - {name: g8, type: take-image, waypoint: bop1_e}
planning: {planner: kairos-fast, timeout: 20, gamma: 0.45}
