# Experiment 1 of Carreno et al., "A Decentralised Strategy for Heterogeneous
# AUV Missions via Goal Distribution and Temporal Planning" (ICAPS 2020):
# 4 AUVs (R1..R4 of Table 1) start at the centre of a 2.2 km x 2.2 km field
# (~5 km^2) with 5 blowout-preventer (BOP) structures; 17 goals in those 5
# regions need 4 capability types (take-image, take-rock-sample,
# inspect-valve, manipulate-valve).  Execution times are Table 1's.
#
#   rosrun dhrta dhrta_allocate --mission dhrta/config/experiment1.yaml --table
#
# Frame: ENU metres, z up (depth negative).  Travel is Euclidean / speed
# (no `travel:` matrix here; the navigation service can supply one).

robots:
  - name: auv1          # R1: all six capabilities
    capabilities: [take-image, take-rock-sample, take-soil-sample, identify-structure, inspect-valve, manipulate-valve]
    start: [1095.0, 1095.0, -2.0]
    speed: 1.5
  - name: auv2          # R2
    capabilities: [take-image, identify-structure, inspect-valve, manipulate-valve]
    start: [1105.0, 1095.0, -2.0]
    speed: 1.5
  - name: auv3          # R3
    capabilities: [take-image, take-soil-sample, inspect-valve, manipulate-valve]
    start: [1095.0, 1105.0, -2.0]
    speed: 1.5
  - name: auv4          # R4
    capabilities: [take-rock-sample, take-soil-sample, inspect-valve]
    start: [1105.0, 1105.0, -2.0]
    speed: 1.5

waypoints:
  # BOP 1 (south-west)
  bop1_cam:   [380.0, 420.0, -40.0]
  bop1_valve: [405.0, 395.0, -45.0]
  bop1_rock:  [430.0, 440.0, -48.0]
  # BOP 2 (south-east)
  bop2_cam:   [1790.0, 470.0, -40.0]
  bop2_valve: [1815.0, 445.0, -45.0]
  bop2_rock:  [1770.0, 420.0, -48.0]
  # BOP 3 (north-east)
  bop3_cam:   [1880.0, 1770.0, -40.0]
  bop3_valve: [1905.0, 1745.0, -45.0]
  bop3_rock:  [1935.0, 1790.0, -48.0]
  # BOP 4 (north-west)
  bop4_cam:   [480.0, 1870.0, -40.0]
  bop4_valve: [505.0, 1845.0, -45.0]
  # BOP 5 (north of the centre)
  bop5_cam:   [1130.0, 1520.0, -40.0]
  bop5_valve: [1155.0, 1495.0, -45.0]

goals:
  - {name: image_bop1,       type: image-taken,       waypoint: bop1_cam,   capability: take-image,       duration: 10}
  - {name: inspect_bop1,     type: valve-inspected,   waypoint: bop1_valve, capability: inspect-valve,    duration: 25}
  - {name: turn_valve_bop1,  type: valve-manipulated, waypoint: bop1_valve, capability: manipulate-valve, duration: 30}
  - {name: rock_bop1,        type: rock-sample-taken, waypoint: bop1_rock,  capability: take-rock-sample, duration: 30}
  - {name: image_bop2,       type: image-taken,       waypoint: bop2_cam,   capability: take-image,       duration: 10}
  - {name: inspect_bop2,     type: valve-inspected,   waypoint: bop2_valve, capability: inspect-valve,    duration: 25}
  - {name: rock_bop2,        type: rock-sample-taken, waypoint: bop2_rock,  capability: take-rock-sample, duration: 30}
  - {name: image_bop3,       type: image-taken,       waypoint: bop3_cam,   capability: take-image,       duration: 10}
  - {name: inspect_bop3,     type: valve-inspected,   waypoint: bop3_valve, capability: inspect-valve,    duration: 25}
  - {name: turn_valve_bop3,  type: valve-manipulated, waypoint: bop3_valve, capability: manipulate-valve, duration: 30}
  - {name: rock_bop3,        type: rock-sample-taken, waypoint: bop3_rock,  capability: take-rock-sample, duration: 30}
  - {name: image_bop4,       type: image-taken,       waypoint: bop4_cam,   capability: take-image,       duration: 10}
  - {name: inspect_bop4,     type: valve-inspected,   waypoint: bop4_valve, capability: inspect-valve,    duration: 25}
  - {name: turn_valve_bop4,  type: valve-manipulated, waypoint: bop4_valve, capability: manipulate-valve, duration: 30}
  - {name: image_bop5,       type: image-taken,       waypoint: bop5_cam,   capability: take-image,       duration: 10}
  - {name: inspect_bop5,     type: valve-inspected,   waypoint: bop5_valve, capability: inspect-valve,    duration: 25}
  - {name: turn_valve_bop5,  type: valve-manipulated, waypoint: bop5_valve, capability: manipulate-valve, duration: 30}

settings:
  gamma: 0.45                 # Eq. 5 weight (the paper's value)
  k: 0                        # RD regions; 0 = number of robots (the paper's choice); --k 5 = one per BOP
  seed: 1                     # k-means++ seed
  improve: true               # our improvement phase (never worsens the estimate)
  improve_time_budget_s: 0.05
  improve_max_iterations: 1000
