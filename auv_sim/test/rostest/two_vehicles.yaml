# Two-vehicle mission of the rostest sim_two_vehicles.test: auv1 goes around bop1
# to wp_goal; auv2 must stay where it is.
mission: {name: two-vehicles, seabed_z: -50.0, safety_margin: 2.0}
vehicles:
  - name: auv1
    capabilities: [take-image]
    start: {x: 0, y: 0, z: -10, yaw: 0}
    speed: 1.5
    max_yaw_rate: 0.3
    turning_radius: 8.0
    max_pitch: 0.35
    max_depth_rate: 0.5
    energy: {capacity: 1000, initial: 1000, per_metre: 0.1, per_action_second: 0.05}
  - name: auv2
    capabilities: [inspect-valve]
    start: {x: -30, y: 20, z: -15, yaw: 1.0}
    speed: 1.0
waypoints:
  - {name: wp_start, x: 0, y: 0, z: -10}
  - {name: wp_goal, x: 70, y: 5, z: -20}
structures:
  - {name: bop1, x: 35, y: 0, radius: 3.0, height: 45.0, valves: [{name: v1, state: closed}]}
