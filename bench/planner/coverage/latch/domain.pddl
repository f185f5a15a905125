; latch: required concurrency with two grippers. A door opens only while the same robot's
; gripper keeps its knob turned (open-door needs (turned ?d ?g) over all, with ?g one of the
; robot's grippers), so a robot opening a door has one gripper left for balls; robots carry
; balls through the open doors between rooms.
(define (domain latch)
  (:requirements :strips :typing :durative-actions)
  (:types room door robot gripper ball)
  (:predicates (at-robot ?r - robot ?x - room) (at ?b - ball ?x - room)
               (connects ?d - door ?x ?y - room) (open ?d - door) (closed ?d - door)
               (turned ?d - door ?g - gripper) (free ?g - gripper) (has ?r - robot ?g - gripper)
               (carry ?g - gripper ?b - ball))
  (:durative-action turn-knob
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 3)
    :condition (and (at start (free ?g)) (over all (has ?r ?g)) (over all (at-robot ?r ?x))
                    (over all (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (free ?g))) (at start (turned ?d ?g))
                 (at end (not (turned ?d ?g))) (at end (free ?g))))
  (:durative-action open-door
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 2)
    :condition (and (over all (turned ?d ?g)) (over all (has ?r ?g)) (over all (at-robot ?r ?x))
                    (over all (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (closed ?d))) (at end (open ?d))))
  (:durative-action move
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (at-robot ?r ?x)) (over all (connects ?d ?x ?y))
                    (over all (open ?d)))
    :effect (and (at start (not (at-robot ?r ?x))) (at end (at-robot ?r ?y))))
  (:durative-action pick
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (at ?b ?x)) (over all (at-robot ?r ?x)) (at start (free ?g))
                    (over all (has ?r ?g)))
    :effect (and (at start (not (at ?b ?x))) (at start (not (free ?g))) (at end (carry ?g ?b))))
  (:durative-action drop
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (carry ?g ?b)) (over all (at-robot ?r ?x)) (over all (has ?r ?g)))
    :effect (and (at start (not (carry ?g ?b))) (at end (free ?g)) (at end (at ?b ?x)))))
