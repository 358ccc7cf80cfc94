# Default mission (make demo): five AUVs with the capabilities of Table 1 of
# Carreno et al. (ICAPS 2020) deployed from a support ship, six BOP regions
# about 1.6-2.2 km away, 40 goals of the six task types, two docks, two
# surface points.  Schema: auv_sim's mission file (auv_sim/include/auv_sim/
# mission.h) + goals/planning (dhrta/src/dhrta/mission.py).  ENU frame
# `world`, z up, surface z = 0, seabed z = -100.
mission: {name: default, seabed_z: -100.0, safety_margin: 2.0}
vehicles:
  - name: auv1   # R1
    capabilities: [take-image, take-rock-sample, take-soil-sample, identify-structure, inspect-valve, manipulate-valve]
    start: {x: 0, y: -30, z: -10, yaw: 0}
    speed: 1.5
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.05, per_action_second: 0.05}
    data_capacity: 20
  - name: auv2   # R2
    capabilities: [take-image, identify-structure, inspect-valve, manipulate-valve]
    start: {x: 0, y: -15, z: -10, yaw: 0}
    speed: 1.4
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.05, per_action_second: 0.05}
    data_capacity: 20
  - name: auv3   # R3
    capabilities: [take-image, take-soil-sample, inspect-valve, manipulate-valve]
    start: {x: 0, y: 0, z: -10, yaw: 0}
    speed: 1.3
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.05, per_action_second: 0.05}
    data_capacity: 20
  - name: auv4   # R4
    capabilities: [take-rock-sample, take-soil-sample, inspect-valve]
    start: {x: 0, y: 15, z: -10, yaw: 0}
    speed: 1.2
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.05, per_action_second: 0.05}
    data_capacity: 20
  - name: auv5   # R5
    capabilities: [take-rock-sample, take-soil-sample, identify-structure]
    start: {x: 0, y: 30, z: -10, yaw: 0}
    speed: 1.2
    turning_radius: 8.0
    energy: {capacity: 1000, initial: 1000, per_metre: 0.05, per_action_second: 0.05}
    data_capacity: 20
waypoints:
  - {name: deploy1, x: 0, y: -30, z: -10}   # start of auv1
  - {name: deploy2, x: 0, y: -15, z: -10}   # start of auv2
  - {name: deploy3, x: 0, y: 0, z: -10}   # start of auv3
  - {name: deploy4, x: 0, y: 15, z: -10}   # start of auv4
  - {name: deploy5, x: 0, y: 30, z: -10}   # start of auv5
  - {name: bop1_v1, x: 2041.2, y: 133.1, z: -82.5}   # beside bop1, valve bop1_1
  - {name: bop1_id, x: 2048.7, y: 125.6, z: -82.5}   # beside bop1
  - {name: pipe1, x: 2084.4, y: -22.5, z: -95}   # pipeline, region 1
  - {name: rock1, x: 2032.8, y: -6.4, z: -97}   # seabed, region 1
  - {name: soil1, x: 2126.3, y: 141.3, z: -97}   # seabed, region 1
  - {name: bop2_v1, x: 591.6, y: 1906.9, z: -82.5}   # beside bop2, valve bop2_1
  - {name: bop2_id, x: 599.1, y: 1899.4, z: -82.5}   # beside bop2
  - {name: pipe2, x: 649.5, y: 1857.8, z: -95}   # pipeline, region 2
  - {name: rock2, x: 528.2, y: 1911.9, z: -97}   # seabed, region 2
  - {name: soil2, x: 497.9, y: 1873.0, z: -97}   # seabed, region 2
  - {name: bop3_v1, x: -478.4, y: 1670.1, z: -82.5}   # beside bop3, valve bop3_1
  - {name: bop3_v2, x: -478.4, y: 1655.1, z: -82.5}   # beside bop3, valve bop3_2
  - {name: bop3_id, x: -470.9, y: 1662.6, z: -82.5}   # beside bop3
  - {name: pipe3, x: -506.3, y: 1811.6, z: -95}   # pipeline, region 3
  - {name: rock3, x: -472.9, y: 1606.9, z: -97}   # seabed, region 3
  - {name: soil3, x: -462.7, y: 1611.1, z: -97}   # seabed, region 3
  - {name: bop4_v1, x: -1673.1, y: -90.9, z: -82.5}   # beside bop4, valve bop4_1
  - {name: bop4_id, x: -1665.6, y: -98.4, z: -82.5}   # beside bop4
  - {name: pipe4, x: -1526.0, y: -96.8, z: -95}   # pipeline, region 4
  - {name: rock4, x: -1657.6, y: -38.8, z: -97}   # seabed, region 4
  - {name: soil4, x: -1546.6, y: -112.4, z: -97}   # seabed, region 4
  - {name: bop5_v1, x: -1280.6, y: -1752.8, z: -82.5}   # beside bop5, valve bop5_1
  - {name: bop5_id, x: -1273.1, y: -1760.3, z: -82.5}   # beside bop5
  - {name: pipe5, x: -1404.5, y: -1791.5, z: -95}   # pipeline, region 5
  - {name: rock5, x: -1243.0, y: -1631.6, z: -97}   # seabed, region 5
  - {name: soil5, x: -1330.4, y: -1887.6, z: -97}   # seabed, region 5
  - {name: bop6_v1, x: 1173.9, y: -1329.6, z: -82.5}   # beside bop6, valve bop6_1
  - {name: bop6_v2, x: 1173.9, y: -1344.6, z: -82.5}   # beside bop6, valve bop6_2
  - {name: bop6_id, x: 1181.4, y: -1337.1, z: -82.5}   # beside bop6
  - {name: pipe6, x: 1124.6, y: -1278.4, z: -95}   # pipeline, region 6
  - {name: rock6, x: 1202.2, y: -1300.2, z: -97}   # seabed, region 6
  - {name: soil6, x: 1142.1, y: -1242.0, z: -97}   # seabed, region 6
  - {name: dock1_wp, x: 900, y: 500, z: -98}   # dock
  - {name: dock2_wp, x: -900, y: -500, z: -98}   # dock
  - {name: surf1_wp, x: 600, y: -700, z: -1}   # surface
  - {name: surf2_wp, x: -600, y: 700, z: -1}   # surface
structures:
  - name: bop1
    x: 2041.2
    y: 125.6
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop1_1, state: closed, waypoint: bop1_v1}
  - name: bop2
    x: 591.6
    y: 1899.4
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop2_1, state: open, waypoint: bop2_v1}
  - name: bop3
    x: -478.4
    y: 1662.6
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop3_1, state: closed, waypoint: bop3_v1}
      - {name: bop3_2, state: closed, waypoint: bop3_v2}
  - name: bop4
    x: -1673.1
    y: -98.4
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop4_1, state: closed, waypoint: bop4_v1}
  - name: bop5
    x: -1280.6
    y: -1760.3
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop5_1, state: open, waypoint: bop5_v1}
  - name: bop6
    x: 1173.9
    y: -1337.1
    radius: 3.0
    height: 15.0
    valves:
      - {name: bop6_1, state: closed, waypoint: bop6_v1}
      - {name: bop6_2, state: closed, waypoint: bop6_v2}
docks:
  - {name: dock1, waypoint: dock1_wp, rate: 5.0}
  - {name: dock2, waypoint: dock2_wp, rate: 5.0}
surface_points:
  - {name: sp1, waypoint: surf1_wp}
  - {name: sp2, waypoint: surf2_wp}
goals:
  - {name: g1, type: identify-structure, waypoint: bop1_id, structure: bop1}
  - {name: g2, type: take-image, waypoint: pipe1}
  - {name: g3, type: inspect-valve, valve: bop1_1}
  - {name: g4, type: manipulate-valve, valve: bop1_1, state: open}
  - {name: g5, type: take-rock-sample, waypoint: rock1}
  - {name: g6, type: take-soil-sample, waypoint: soil1}
  - {name: g7, type: identify-structure, waypoint: bop2_id, structure: bop2}
  - {name: g8, type: take-image, waypoint: pipe2}
  - {name: g9, type: take-image, waypoint: bop2_id}
  - {name: g10, type: inspect-valve, valve: bop2_1}
  - {name: g11, type: manipulate-valve, valve: bop2_1, state: closed}
  - {name: g12, type: take-rock-sample, waypoint: rock2}
  - {name: g13, type: take-soil-sample, waypoint: soil2}
  - {name: g14, type: identify-structure, waypoint: bop3_id, structure: bop3}
  - {name: g15, type: take-image, waypoint: pipe3}
  - {name: g16, type: inspect-valve, valve: bop3_1}
  - {name: g17, type: manipulate-valve, valve: bop3_1, state: open}
  - {name: g18, type: inspect-valve, valve: bop3_2}
  - {name: g19, type: take-rock-sample, waypoint: rock3}
  - {name: g20, type: take-soil-sample, waypoint: soil3}
  - {name: g21, type: identify-structure, waypoint: bop4_id, structure: bop4}
  - {name: g22, type: take-image, waypoint: pipe4}
  - {name: g23, type: inspect-valve, valve: bop4_1}
  - {name: g24, type: manipulate-valve, valve: bop4_1, state: open}
  - {name: g25, type: take-rock-sample, waypoint: rock4}
  - {name: g26, type: take-soil-sample, waypoint: soil4}
  - {name: g27, type: identify-structure, waypoint: bop5_id, structure: bop5}
  - {name: g28, type: take-image, waypoint: pipe5}
  - {name: g29, type: take-image, waypoint: bop5_id}
  - {name: g30, type: inspect-valve, valve: bop5_1}
  - {name: g31, type: manipulate-valve, valve: bop5_1, state: closed}
  - {name: g32, type: take-rock-sample, waypoint: rock5}
  - {name: g33, type: take-soil-sample, waypoint: soil5}
  - {name: g34, type: identify-structure, waypoint: bop6_id, structure: bop6}
  - {name: g35, type: take-image, waypoint: pipe6}
  - {name: g36, type: inspect-valve, valve: bop6_1}
  - {name: g37, type: manipulate-valve, valve: bop6_1, state: open}
  - {name: g38, type: inspect-valve, valve: bop6_2}
  - {name: g39, type: take-rock-sample, waypoint: rock6}
  - {name: g40, type: take-soil-sample, waypoint: soil6}
planning: {planner: kairos-fast, timeout: 20, gamma: 0.45}
