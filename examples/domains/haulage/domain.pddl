; haulage: a driverlog-like temporal domain written for Sextant. Trucks need a driver to
; move; drivers walk along footpaths between places; crates are loaded and unloaded. Each
; truck has one driver seat (the seat is taken at the start of boarding), and a place can
; dispatch one truck at a time (the gate).
(define (domain haulage)
  (:requirements :strips :typing :durative-actions :equality)
  (:types place locatable - object
          driver truck crate - locatable)
  (:constants depot - place)
  (:predicates
    (at ?x - locatable ?p - place)
    (in ?c - crate ?t - truck)
    (driving ?d - driver ?t - truck)
    (seat-free ?t - truck)
    (road ?a ?b - place)
    (footpath ?a ?b - place)
    (gate-free ?p - place))
  (:functions (drive-time ?a ?b - place) (walk-time ?a ?b - place))

  (:durative-action load
    :parameters (?c - crate ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (at ?c ?p)))
    :effect (and (at start (not (at ?c ?p))) (at end (in ?c ?t))))

  (:durative-action unload
    :parameters (?c - crate ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (in ?c ?t)))
    :effect (and (at start (not (in ?c ?t))) (at end (at ?c ?p))))

  (:durative-action board
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (at ?d ?p)) (at start (seat-free ?t)))
    :effect (and (at start (not (at ?d ?p))) (at start (not (seat-free ?t)))
                 (at end (driving ?d ?t))))

  (:durative-action disembark
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (driving ?d ?t)))
    :effect (and (at start (not (driving ?d ?t))) (at end (seat-free ?t))
                 (at end (at ?d ?p))))

  (:durative-action drive
    :parameters (?t - truck ?a ?b - place ?d - driver)
    :duration (= ?duration (drive-time ?a ?b))
    :condition (and (at start (at ?t ?a)) (over all (driving ?d ?t)) (at start (road ?a ?b))
                    (at start (gate-free ?a)) (at start (not (= ?a ?b))))
    :effect (and (at start (not (at ?t ?a))) (at start (not (gate-free ?a)))
                 (at end (gate-free ?a)) (at end (at ?t ?b))))

  (:durative-action walk
    :parameters (?d - driver ?a ?b - place)
    :duration (= ?duration (walk-time ?a ?b))
    :condition (and (at start (at ?d ?a)) (at start (footpath ?a ?b)))
    :effect (and (at start (not (at ?d ?a))) (at end (at ?d ?b)))))
