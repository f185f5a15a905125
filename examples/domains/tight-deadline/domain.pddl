; Deadlines by timed initial literals: a parcel can only be delivered while the office is
; open, and the office closes at a fixed time.
(define (domain deadline)
  (:requirements :strips :typing :durative-actions :timed-initial-literals)
  (:types place parcel)
  (:predicates (van-at ?p - place) (loaded ?x - parcel) (waiting ?x - parcel ?p - place)
               (delivered ?x - parcel) (office-open ?p - place) (road ?a ?b - place))
  (:functions (drive-time ?a ?b - place))
  (:durative-action drive
    :parameters (?a ?b - place)
    :duration (= ?duration (drive-time ?a ?b))
    :condition (and (at start (van-at ?a)) (at start (road ?a ?b)))
    :effect (and (at start (not (van-at ?a))) (at end (van-at ?b))))
  (:durative-action load
    :parameters (?x - parcel ?p - place)
    :duration (= ?duration 1)
    :condition (and (at start (waiting ?x ?p)) (over all (van-at ?p)))
    :effect (and (at start (not (waiting ?x ?p))) (at end (loaded ?x))))
  (:durative-action deliver
    :parameters (?x - parcel ?p - place)
    :duration (= ?duration 2)
    :condition (and (at start (loaded ?x)) (over all (van-at ?p))
                    (over all (office-open ?p)) (at end (office-open ?p)))
    :effect (and (at start (not (loaded ?x))) (at end (delivered ?x)))))
