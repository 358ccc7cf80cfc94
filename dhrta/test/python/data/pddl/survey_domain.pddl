; Style variant A (not ours): capabilities as (equipped_for_x ?r ?device) with
; device objects, a type hierarchy, a constant, MIXED case, ?duration inside
; effects, :duration-inequalities, disjunctive and numeric preconditions, a
; capability precondition reached through another action (calibrate).
(define (domain Survey)
  (:requirements :typing :durative-actions :numeric-fluents
                 :duration-inequalities :disjunctive-preconditions)
  (:types vehicle place equipment - object
          Rover - vehicle
          Camera Drill - equipment)
  (:constants Base - place)
  (:predicates (At ?v - vehicle ?p - place)
               (equipped_for_imaging ?r - Rover ?c - Camera)
               (equipped_for_drilling ?r - Rover ?d - Drill)
               (calibrated ?c - Camera)
               (Photo ?p - place) (drilled ?p - place)
               (hard_ground ?p - place) (soft_ground ?p - place))
  (:functions (dist ?a ?b - place) (speed ?r - Rover) (battery ?r - Rover)
              (photo_time ?c - Camera) (drill_depth ?d - Drill) (photos_taken))
  (:durative-action Move
    :parameters (?r - Rover ?from ?to - place)
    :duration (= ?duration (/ (dist ?from ?to) (speed ?r)))
    :condition (and (at start (At ?r ?from)) (at start (>= (battery ?r) 1)))
    :effect (and (at start (not (At ?r ?from))) (at end (At ?r ?to))
                 (at end (decrease (battery ?r) (* 0.01 ?duration)))))
  (:durative-action Calibrate
    :parameters (?r - Rover ?c - Camera)
    :duration (= ?duration 5)
    :condition (at start (equipped_for_imaging ?r ?c))
    :effect (at end (calibrated ?c)))
  (:durative-action Take_Photo   ; duration read from a function of the camera
    :parameters (?r - Rover ?p - place ?c - Camera)
    :duration (= ?duration (photo_time ?c))
    :condition (and (over all (At ?r ?p))
                    (at start (equipped_for_imaging ?r ?c))
                    (at start (calibrated ?c)))
    :effect (and (at end (Photo ?p)) (at end (increase (photos_taken) 1))))
  (:durative-action DRILL
    :parameters (?r - Rover ?p - place ?d - Drill)
    :duration (and (>= ?duration 20) (<= ?duration 40))
    :condition (and (over all (At ?r ?p))
                    (at start (equipped_for_drilling ?r ?d))
                    (at start (or (hard_ground ?p) (soft_ground ?p)))
                    (at start (>= (drill_depth ?d) 2))
                    (at start (> (battery ?r) 10)))
    :effect (and (at end (drilled ?p))
                 (at end (decrease (battery ?r) (* 0.5 ?duration))))))
