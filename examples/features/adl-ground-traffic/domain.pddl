; Ground traffic at a small airfield (ADL in durative actions, written for Sextant): a plane
; taxiing into a segment blocks the segments its jet blast reaches behind it (a conditional
; effect over every segment), and a plane may enter a segment only if no other plane blocks it
; (a negated existential). Conditions on static facts decide each `when` while grounding.
(define (domain adl-ground-traffic)
  (:requirements :typing :durative-actions :adl)
  (:types plane segment)
  (:predicates (at ?p - plane ?s - segment) (link ?a ?b - segment) (occupied ?s - segment)
               (blast ?from ?s - segment) (blocked ?s - segment ?p - plane)
               (gate ?s - segment) (parked ?p - plane))
  (:functions (length ?s - segment) - number)
  (:durative-action move
    :parameters (?p - plane ?from ?to - segment)
    :duration (= ?duration (length ?to))
    :condition (and (at start (at ?p ?from)) (at start (link ?from ?to))
                    (at start (not (occupied ?to)))
                    (at start (not (exists (?q - plane) (and (not (= ?q ?p)) (blocked ?to ?q))))))
    :effect (and (at start (occupied ?to)) (at start (not (at ?p ?from)))
                 (at end (at ?p ?to)) (at end (not (occupied ?from)))
                 (at start (forall (?s - segment) (when (blast ?to ?s) (blocked ?s ?p))))
                 (at end (forall (?s - segment)
                           (when (and (blast ?from ?s) (not (blast ?to ?s))) (not (blocked ?s ?p)))))))
  (:durative-action park
    :parameters (?p - plane ?s - segment)
    :duration (= ?duration 2)
    :condition (and (at start (at ?p ?s)) (over all (gate ?s)))
    :effect (and (at end (parked ?p))
                 (at end (forall (?x - segment) (not (blocked ?x ?p)))))))
