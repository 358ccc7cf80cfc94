; Tiny temporal domain for the planner-interface tests.
(define (domain tiny-auv)
  (:requirements :typing :durative-actions :fluents)
  (:types robot waypoint)
  (:predicates (at ?r - robot ?w - waypoint)
               (can-image ?r - robot)
               (imaged ?w - waypoint))
  (:functions (distance ?a ?b - waypoint) (speed ?r - robot))
  (:durative-action navigate
    :parameters (?r - robot ?from ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?r)))
    :condition (and (at start (at ?r ?from)))
    :effect (and (at start (not (at ?r ?from))) (at end (at ?r ?to))))
  (:durative-action take-image
    :parameters (?r - robot ?w - waypoint)
    :duration (= ?duration 10)
    :condition (and (at start (can-image ?r)) (over all (at ?r ?w)))
    :effect (and (at end (imaged ?w)))))
