; Kilns of two sizes (written for Sextant, in the manner of the TMS domain): an object may be
; declared with several types, and then belongs to each: kiln0 fires as an 8-hour kiln and as a
; 20-hour kiln. Pieces bake only while a kiln of their size is firing (required concurrency).
(define (domain adl-kilns)
  (:requirements :typing :durative-actions :negative-preconditions)
  (:types kiln8 kiln20 piece)
  (:predicates (firing8 ?k - kiln8) (fired8 ?k - kiln8) (firing20 ?k - kiln20) (fired20 ?k - kiln20)
               (small ?p - piece) (large ?p - piece) (baked ?p - piece))
  (:durative-action fire-kiln8
    :parameters (?k - kiln8)
    :duration (= ?duration 8)
    :condition (at start (not (fired8 ?k)))
    :effect (and (at start (firing8 ?k)) (at start (fired8 ?k)) (at end (not (firing8 ?k)))))
  (:durative-action fire-kiln20
    :parameters (?k - kiln20)
    :duration (= ?duration 20)
    :condition (at start (not (fired20 ?k)))
    :effect (and (at start (firing20 ?k)) (at start (fired20 ?k)) (at end (not (firing20 ?k)))))
  (:durative-action bake-small
    :parameters (?p - piece ?k - kiln8)
    :duration (= ?duration 5)
    :condition (and (at start (small ?p)) (over all (firing8 ?k)))
    :effect (at end (baked ?p)))
  (:durative-action bake-large
    :parameters (?p - piece ?k - kiln20)
    :duration (= ?duration 12)
    :condition (and (at start (large ?p)) (over all (firing20 ?k)))
    :effect (at end (baked ?p))))
