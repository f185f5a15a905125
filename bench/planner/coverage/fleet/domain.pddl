; fleet: a driverlog-like temporal domain, written to be large once ground (every truck can be
; driven by every driver on every road). Drivers walk footpaths, board and drive trucks;
; packages are loaded and unloaded.
(define (domain fleet)
  (:requirements :strips :typing :durative-actions)
  (:types place locatable - object
          driver truck package - locatable)
  (:predicates (at ?x - locatable ?p - place) (in ?k - package ?t - truck)
               (driving ?d - driver ?t - truck) (empty ?t - truck)
               (road ?a ?b - place) (path ?a ?b - place))
  (:functions (drive-time ?a ?b - place) (walk-time ?a ?b - place))
  (:durative-action load
    :parameters (?k - package ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (at ?k ?p)))
    :effect (and (at start (not (at ?k ?p))) (at end (in ?k ?t))))
  (:durative-action unload
    :parameters (?k - package ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (in ?k ?t)))
    :effect (and (at start (not (in ?k ?t))) (at end (at ?k ?p))))
  (:durative-action board
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (at ?d ?p)) (at start (empty ?t)))
    :effect (and (at start (not (at ?d ?p))) (at start (not (empty ?t)))
                 (at end (driving ?d ?t))))
  (:durative-action disembark
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (driving ?d ?t)))
    :effect (and (at start (not (driving ?d ?t))) (at end (empty ?t)) (at end (at ?d ?p))))
  (:durative-action drive
    :parameters (?t - truck ?a ?b - place ?d - driver)
    :duration (= ?duration (drive-time ?a ?b))
    :condition (and (at start (at ?t ?a)) (at start (road ?a ?b)) (over all (driving ?d ?t)))
    :effect (and (at start (not (at ?t ?a))) (at end (at ?t ?b))))
  (:durative-action walk
    :parameters (?d - driver ?a ?b - place)
    :duration (= ?duration (walk-time ?a ?b))
    :condition (and (at start (at ?d ?a)) (at start (path ?a ?b)))
    :effect (and (at start (not (at ?d ?a))) (at end (at ?d ?b)))))
