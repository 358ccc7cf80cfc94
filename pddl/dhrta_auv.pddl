;; dhrta_auv: inspection and intervention of offshore structures (BOPs) by a
;; fleet of heterogeneous AUVs, after Carreno et al., ICAPS 2020.
;;
;; Capabilities are static predicates over the robot and one of its sensor or
;; actuator objects (equipped_for_* ?auv ?device); the six task actions carry
;; the durations of Table 1 of the paper.  Navigation takes distance/speed and
;; uses distance*energy_per_metre of energy, and may start only if the robot
;; keeps enough energy to reach a dock from its destination (dock_distance, a
;; return-to-dock reserve); refuel at a dock fills the battery;
;; every sensing action records one unit of data, bounded by data_capacity, and
;; broadcast_data at a surface point empties the buffer.  A valve can be turned
;; only after it was inspected.  poi_available lets problems give a point a time
;; window with timed initial literals.  A robot does one thing at a time
;; (available).  See pddl/README.md.
(define (domain dhrta_auv)
  (:requirements :strips :typing :durative-actions :numeric-fluents
                 :timed-initial-literals)
  (:types
    auv waypoint robot_sensor robot_actuator valve_state - object)

  (:predicates
    (at ?auv - auv ?wp - waypoint)
    (available ?auv - auv)
    (poi_available ?poi - waypoint)
    (recharge_at ?wp - waypoint)
    (surface_at ?wp - waypoint)
    (valve_at ?poi - waypoint)
    (valve_in_state ?poi - waypoint ?s - valve_state)
    (valve_transition ?s1 - valve_state ?s2 - valve_state)
    ;; capabilities (static)
    (equipped_for_imaging ?auv - auv ?camera - robot_sensor)
    (equipped_for_rock_sampling ?auv - auv ?s_rock - robot_sensor)
    (equipped_for_soil_sampling ?auv - auv ?s_soil - robot_sensor)
    (equipped_for_structure_id ?auv - auv ?sonar - robot_sensor)
    (equipped_for_valve_inspection ?auv - auv ?cad_model - robot_sensor)
    (equipped_for_valve_turning ?auv - auv ?arm - robot_actuator)
    ;; goals
    (image_taken ?poi - waypoint)
    (rock_sampled ?poi - waypoint)
    (soil_sampled ?poi - waypoint)
    (structure_identified ?poi - waypoint)
    (valve_inspected ?poi - waypoint)
    (valve_turned ?poi - waypoint))

  (:functions
    (distance ?from - waypoint ?to - waypoint)   ; metres
    (speed ?auv - auv)                           ; metres per second
    (energy ?auv - auv)                          ; energy units
    (energy_capacity ?auv - auv)
    (energy_per_metre ?auv - auv)
    (recharge_rate ?auv - auv)                   ; energy units per second
    (data ?auv - auv)                            ; recorded data sets
    (data_capacity ?auv - auv)
    (dock_distance ?wp - waypoint))              ; metres to the nearest recharge point

  (:durative-action navigation
    :parameters (?auv - auv ?from - waypoint ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?auv)))
    :condition (and (at start (at ?auv ?from))
                    (at start (available ?auv))
                    ;; keep the reserve to reach a dock from ?to: no dead ends
                    (at start (>= (energy ?auv)
                                  (* (+ (distance ?from ?to) (dock_distance ?to))
                                     (energy_per_metre ?auv)))))
    :effect (and (at start (not (at ?auv ?from)))
                 (at start (not (available ?auv)))
                 (at start (decrease (energy ?auv)
                                     (* (distance ?from ?to) (energy_per_metre ?auv))))
                 (at end (at ?auv ?to))
                 (at end (available ?auv))))

  (:durative-action refuel
    :parameters (?auv - auv ?wp - waypoint)
    :duration (= ?duration 60)
    :condition (and (at start (at ?auv ?wp))
                    (at start (available ?auv))
                    (at start (recharge_at ?wp))
                    (over all (at ?auv ?wp)))
    :effect (and (at start (not (available ?auv)))
                 (at end (assign (energy ?auv) (energy_capacity ?auv)))
                 (at end (available ?auv))))

  (:durative-action broadcast_data
    :parameters (?auv - auv ?wp - waypoint)
    :duration (= ?duration 10)
    :condition (and (at start (at ?auv ?wp))
                    (at start (available ?auv))
                    (at start (surface_at ?wp))
                    (over all (at ?auv ?wp)))
    :effect (and (at start (not (available ?auv)))
                 (at end (assign (data ?auv) 0))
                 (at end (available ?auv))))

  (:durative-action take_image
    :parameters (?auv - auv ?poi - waypoint ?camera - robot_sensor)
    :duration (= ?duration 10)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (equipped_for_imaging ?auv ?camera))
                    (at start (< (data ?auv) (data_capacity ?auv)))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at end (increase (data ?auv) 1))
                 (at end (image_taken ?poi))
                 (at end (available ?auv))))

  (:durative-action rock_inspection
    :parameters (?auv - auv ?poi - waypoint ?s_rock - robot_sensor)
    :duration (= ?duration 30)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (equipped_for_rock_sampling ?auv ?s_rock))
                    (at start (< (data ?auv) (data_capacity ?auv)))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at end (increase (data ?auv) 1))
                 (at end (rock_sampled ?poi))
                 (at end (available ?auv))))

  (:durative-action soil_inspection
    :parameters (?auv - auv ?poi - waypoint ?s_soil - robot_sensor)
    :duration (= ?duration 30)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (equipped_for_soil_sampling ?auv ?s_soil))
                    (at start (< (data ?auv) (data_capacity ?auv)))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at end (increase (data ?auv) 1))
                 (at end (soil_sampled ?poi))
                 (at end (available ?auv))))

  (:durative-action structure_id
    :parameters (?auv - auv ?poi - waypoint ?sonar - robot_sensor)
    :duration (= ?duration 20)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (equipped_for_structure_id ?auv ?sonar))
                    (at start (< (data ?auv) (data_capacity ?auv)))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at end (increase (data ?auv) 1))
                 (at end (structure_identified ?poi))
                 (at end (available ?auv))))

  (:durative-action valve_inspection
    :parameters (?auv - auv ?poi - waypoint ?cad_model - robot_sensor)
    :duration (= ?duration 25)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (valve_at ?poi))
                    (at start (equipped_for_valve_inspection ?auv ?cad_model))
                    (at start (< (data ?auv) (data_capacity ?auv)))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at end (increase (data ?auv) 1))
                 (at end (valve_inspected ?poi))
                 (at end (available ?auv))))

  (:durative-action turn_valve
    :parameters (?auv - auv ?poi - waypoint ?arm - robot_actuator
                 ?s1 - valve_state ?s2 - valve_state)
    :duration (= ?duration 30)
    :condition (and (at start (at ?auv ?poi))
                    (at start (available ?auv))
                    (at start (equipped_for_valve_turning ?auv ?arm))
                    (at start (valve_inspected ?poi))
                    (at start (valve_in_state ?poi ?s1))
                    (at start (valve_transition ?s1 ?s2))
                    (over all (at ?auv ?poi))
                    (over all (poi_available ?poi)))
    :effect (and (at start (not (available ?auv)))
                 (at start (not (valve_in_state ?poi ?s1)))
                 (at end (valve_in_state ?poi ?s2))
                 (at end (valve_turned ?poi))
                 (at end (available ?auv))))
)
