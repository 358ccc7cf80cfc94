# A mission with one bad field (for the tests): goals[2].waypoint names a
# waypoint that does not exist.  The coordinator must stop at once naming it.
mission: {name: bad_goal_waypoint, seabed_z: -60.0}
vehicles:
  - name: auv1
    capabilities: [take-image, take-soil-sample]
    start: {x: 0, y: 0, z: -10}
waypoints:
  - {name: wp1, x: 10, y: 0, z: -20}
  - {name: wp2, x: 20, y: 10, z: -20}
goals:
  - {name: g1, type: take-image, waypoint: wp1}
  - {name: g2, type: take-soil-sample, waypoint: wp2}
  - {name: g3, type: take-image, waypoint: wp99}
