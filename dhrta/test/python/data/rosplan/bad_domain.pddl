;; A domain with an error on line 8 (an effect on an undeclared predicate):
;; the knowledge base must refuse to start and name the file and line.
(define (domain broken)
  (:requirements :strips :typing)
  (:types robot)
  (:predicates (at ?r - robot))
  (:action go :parameters (?r - robot)
    :effect (and (not (at ?r)) (moved ?r)))
)
