; kilnworks: kilns fire for a fixed time and are hot only while they fire; a piece is baked
; inside a firing kiln (over all (hot ?k)), then treated, then assembled with its partner.
; Small kilns (kiln8) fire 8, large ones (kiln20) 20; a kiln may be both (an object with two
; types). Small pieces bake 5 (any kiln), large ones 12 (only a large kiln fits their time).
; A kiln holds one piece at a time (its slot) and fires once (as each kind, for a dual one).
(define (domain kilnworks)
  (:requirements :strips :typing :durative-actions)
  (:types kiln8 kiln20 piece)
  (:predicates (cold8 ?k - kiln8) (cold20 ?k - kiln20) (hot8 ?k - kiln8) (hot20 ?k - kiln20)
               (slot8 ?k - kiln8) (slot20 ?k - kiln20)
               (small ?p - piece) (large ?p - piece) (raw ?p - piece) (baked ?p - piece)
               (treated ?p - piece) (partner ?p ?q - piece) (assembled ?p - piece)
               (bench-free))
  (:durative-action fire-kiln8
    :parameters (?k - kiln8)
    :duration (= ?duration 8)
    :condition (at start (cold8 ?k))
    :effect (and (at start (not (cold8 ?k))) (at start (hot8 ?k)) (at end (not (hot8 ?k)))))
  (:durative-action fire-kiln20
    :parameters (?k - kiln20)
    :duration (= ?duration 20)
    :condition (at start (cold20 ?k))
    :effect (and (at start (not (cold20 ?k))) (at start (hot20 ?k)) (at end (not (hot20 ?k)))))
  (:durative-action bake-small8
    :parameters (?p - piece ?k - kiln8)
    :duration (= ?duration 5)
    :condition (and (at start (small ?p)) (at start (raw ?p)) (at start (slot8 ?k))
                    (over all (hot8 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot8 ?k))) (at end (slot8 ?k))
                 (at end (baked ?p))))
  (:durative-action bake-small20
    :parameters (?p - piece ?k - kiln20)
    :duration (= ?duration 5)
    :condition (and (at start (small ?p)) (at start (raw ?p)) (at start (slot20 ?k))
                    (over all (hot20 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot20 ?k))) (at end (slot20 ?k))
                 (at end (baked ?p))))
  (:durative-action bake-large
    :parameters (?p - piece ?k - kiln20)
    :duration (= ?duration 12)
    :condition (and (at start (large ?p)) (at start (raw ?p)) (at start (slot20 ?k))
                    (over all (hot20 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot20 ?k))) (at end (slot20 ?k))
                 (at end (baked ?p))))
  (:durative-action treat
    :parameters (?p - piece)
    :duration (= ?duration 3)
    :condition (and (at start (baked ?p)) (at start (bench-free)))
    :effect (and (at start (not (baked ?p))) (at start (not (bench-free))) (at end (bench-free))
                 (at end (treated ?p))))
  (:durative-action assemble
    :parameters (?p ?q - piece)
    :duration (= ?duration 2)
    :condition (and (at start (partner ?p ?q)) (at start (treated ?p)) (at start (treated ?q)))
    :effect (and (at start (not (treated ?p))) (at start (not (treated ?q)))
                 (at end (assembled ?p)) (at end (assembled ?q)))))
