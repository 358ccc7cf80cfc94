;; Style variant B: unary capabilities (can_x ?r), plain (non-durative) actions,
;; no navigation, imply and negation in preconditions.
(define (domain workshop)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions)
  (:types robot joint - object)
  (:predicates (can_weld ?r - robot) (can_paint ?r - robot) (strong ?r - robot)
               (heavy ?j - joint) (broken ?r - robot)
               (welded ?j - joint) (painted ?j - joint))
  (:action weld
    :parameters (?r - robot ?j - joint)
    :precondition (and (can_weld ?r) (not (broken ?r)) (imply (heavy ?j) (strong ?r)))
    :effect (welded ?j))
  (:action paint
    :parameters (?r - robot ?j - joint)
    :precondition (and (can_paint ?r) (welded ?j))
    :effect (painted ?j)))
