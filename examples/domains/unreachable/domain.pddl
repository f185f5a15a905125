; Unsolvable: the goal (open vault) needs a key that no action can produce.
(define (domain unreachable)
  (:requirements :strips :typing :durative-actions)
  (:types door)
  (:predicates (has-key) (closed ?d - door) (open ?d - door) (knocked ?d - door))
  (:durative-action knock
    :parameters (?d - door)
    :duration (= ?duration 1)
    :condition (at start (closed ?d))
    :effect (at end (knocked ?d)))
  (:durative-action unlock
    :parameters (?d - door)
    :duration (= ?duration 2)
    :condition (at start (has-key))
    :effect (at end (open ?d))))
