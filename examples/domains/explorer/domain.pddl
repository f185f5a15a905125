; explorer: a rovers-like temporal domain written for Sextant. Rovers drive between
; waypoints, collect soil samples, calibrate and use cameras, and must transmit what they
; gathered to the lander while it is in view. Transmissions use the single radio channel,
; so they cannot overlap; a camera loses calibration when it takes an image.
(define (domain explorer)
  (:requirements :strips :typing :durative-actions :negative-preconditions)
  (:types rover waypoint camera target)
  (:predicates
    (rover-at ?r - rover ?w - waypoint)
    (path ?r - rover ?from ?to - waypoint)
    (soil-at ?w - waypoint)
    (has-soil ?r - rover ?w - waypoint)
    (store-free ?r - rover)
    (on-board ?c - camera ?r - rover)
    (calibrated ?c - camera)
    (calibration-target ?c - camera ?t - target)
    (visible-from ?t - target ?w - waypoint)
    (has-image ?r - rover ?t - target)
    (lander-in-view ?w - waypoint)
    (channel-free)
    (soil-reported ?w - waypoint)
    (image-reported ?t - target))
  (:functions (drive-time ?r - rover ?from ?to - waypoint)
              (sample-time ?r - rover)
              (transmit-time))

  (:durative-action drive
    :parameters (?r - rover ?from ?to - waypoint)
    :duration (= ?duration (drive-time ?r ?from ?to))
    :condition (and (at start (rover-at ?r ?from)) (at start (path ?r ?from ?to)))
    :effect (and (at start (not (rover-at ?r ?from))) (at end (rover-at ?r ?to))))

  (:durative-action collect-soil
    :parameters (?r - rover ?w - waypoint)
    :duration (= ?duration (sample-time ?r))
    :condition (and (over all (rover-at ?r ?w)) (at start (soil-at ?w))
                    (at start (store-free ?r)))
    :effect (and (at start (not (store-free ?r))) (at end (not (soil-at ?w)))
                 (at end (has-soil ?r ?w))))

  (:durative-action empty-store
    :parameters (?r - rover ?w - waypoint)
    :duration (= ?duration 1)
    :condition (and (at start (has-soil ?r ?w)) (at start (soil-reported ?w)))
    :effect (and (at end (not (has-soil ?r ?w))) (at end (store-free ?r))))

  (:durative-action calibrate
    :parameters (?r - rover ?c - camera ?t - target ?w - waypoint)
    :duration (= ?duration 5)
    :condition (and (at start (on-board ?c ?r)) (at start (calibration-target ?c ?t))
                    (at start (visible-from ?t ?w)) (over all (rover-at ?r ?w)))
    :effect (at end (calibrated ?c)))

  (:durative-action take-image
    :parameters (?r - rover ?c - camera ?t - target ?w - waypoint)
    :duration (= ?duration 7)
    :condition (and (at start (on-board ?c ?r)) (at start (calibrated ?c))
                    (at start (visible-from ?t ?w)) (over all (rover-at ?r ?w)))
    :effect (and (at start (not (calibrated ?c))) (at end (has-image ?r ?t))))

  (:durative-action transmit-soil
    :parameters (?r - rover ?from - waypoint ?w - waypoint)
    :duration (= ?duration (transmit-time))
    :condition (and (over all (rover-at ?r ?from)) (at start (lander-in-view ?from))
                    (at start (has-soil ?r ?w)) (at start (channel-free))
                    (at start (not (soil-reported ?w))))
    :effect (and (at start (not (channel-free))) (at end (channel-free))
                 (at end (soil-reported ?w))))

  (:durative-action transmit-image
    :parameters (?r - rover ?from - waypoint ?t - target)
    :duration (= ?duration (transmit-time))
    :condition (and (over all (rover-at ?r ?from)) (at start (lander-in-view ?from))
                    (at start (has-image ?r ?t)) (at start (channel-free)))
    :effect (and (at start (not (channel-free))) (at end (channel-free))
                 (at end (image-reported ?t)))))
