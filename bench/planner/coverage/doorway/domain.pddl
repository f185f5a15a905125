; doorway: required concurrency with resources. A door opens only while a gripper keeps its
; knob turned; the robot then carries balls through open doors between rooms.
(define (domain doorway)
  (:requirements :strips :typing :durative-actions)
  (:types room door robot gripper ball)
  (:predicates (at-robot ?r - robot ?x - room) (at ?b - ball ?x - room)
               (connects ?d - door ?x ?y - room) (open ?d - door) (closed ?d - door)
               (turned ?d - door) (free ?g - gripper) (has ?r - robot ?g - gripper)
               (carry ?g - gripper ?b - ball))
  (:durative-action turn-knob
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 3)
    :condition (and (at start (free ?g)) (at start (has ?r ?g)) (over all (at-robot ?r ?x))
                    (at start (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (free ?g))) (at start (turned ?d))
                 (at end (not (turned ?d))) (at end (free ?g))))
  (:durative-action open-door
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 2)
    :condition (and (over all (turned ?d)) (over all (at-robot ?r ?x))
                    (at start (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (closed ?d))) (at end (open ?d))))
  (:durative-action move
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (at-robot ?r ?x)) (at start (connects ?d ?x ?y))
                    (over all (open ?d)))
    :effect (and (at start (not (at-robot ?r ?x))) (at end (at-robot ?r ?y))))
  (:durative-action pick
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (at ?b ?x)) (over all (at-robot ?r ?x)) (at start (free ?g))
                    (at start (has ?r ?g)))
    :effect (and (at start (not (at ?b ?x))) (at start (not (free ?g))) (at end (carry ?g ?b))))
  (:durative-action drop
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (carry ?g ?b)) (over all (at-robot ?r ?x)) (at start (has ?r ?g)))
    :effect (and (at start (not (carry ?g ?b))) (at end (free ?g)) (at end (at ?b ?x)))))
