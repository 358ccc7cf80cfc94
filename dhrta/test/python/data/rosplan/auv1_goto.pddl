;; auv1 of auv_sim/config/test_mission.yaml at wp0, to reach wp2 through wp1 (no
;; direct wp0-wp2 leg): two navigation actions, for the ROSPlan-protocol rostest
;; (dhrta/test/rosplan_protocol.test). Distances are the straight-line ones.
(define (problem goto_auv1)
  (:domain dhrta_auv)
  (:objects
    auv1 - auv
    wp0 wp1 wp2 wp5 - waypoint
    valve_open valve_closed - valve_state)
  (:init
    (at auv1 wp0) (available auv1)
    (= (speed auv1) 1.5)
    (= (energy auv1) 1000)
    (= (energy_capacity auv1) 1000)
    (= (energy_per_metre auv1) 0.1)
    (= (recharge_rate auv1) 5)
    (= (data auv1) 0)
    (= (data_capacity auv1) 10)
    (recharge_at wp5)
    (= (dock_distance wp0) 20)
    (= (dock_distance wp1) 64.03)
    (= (dock_distance wp2) 101.1)
    (= (dock_distance wp5) 0)
    (= (distance wp0 wp1) 60.83)
    (= (distance wp1 wp0) 60.83)
    (= (distance wp1 wp2) 60.21)
    (= (distance wp2 wp1) 60.21)
    (= (distance wp0 wp5) 20)
    (= (distance wp5 wp0) 20)
  )
  (:goal (and (at auv1 wp2)))
  (:metric minimize (total-time))
)
