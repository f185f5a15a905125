; Orders and stacks (ADL in durative actions, written for Sextant): a product is made only once
; every order that includes it is started (forall / imply on a static fact), an order ships
; once every product it includes is made, and shipping frees whichever stack holds the order
; (an existential condition, and a conditional effect on a fluent: the action is split into
; one variant per stack).
(define (domain adl-order-stacks)
  (:requirements :typing :durative-actions :adl)
  (:types order product stack)
  (:predicates (includes ?o - order ?p - product) (started ?o - order) (made ?p - product)
               (shipped ?o - order) (free ?s - stack) (holds ?s - stack ?o - order) (machine-idle))
  (:functions (make-time ?p - product) - number)
  (:durative-action start-order
    :parameters (?o - order ?s - stack)
    :duration (= ?duration 1)
    :condition (and (at start (free ?s)) (at start (not (started ?o))) (at start (not (shipped ?o))))
    :effect (and (at start (not (free ?s))) (at end (holds ?s ?o)) (at end (started ?o))))
  (:durative-action make-product
    :parameters (?p - product)
    :duration (= ?duration (make-time ?p))
    :condition (and (at start (machine-idle)) (at start (not (made ?p)))
                    (at start (forall (?o - order) (imply (includes ?o ?p) (started ?o)))))
    :effect (and (at start (not (machine-idle))) (at end (machine-idle)) (at end (made ?p))))
  (:durative-action ship-order
    :parameters (?o - order)
    :duration (= ?duration 1)
    :condition (and (at start (started ?o))
                    (at start (forall (?p - product) (imply (includes ?o ?p) (made ?p))))
                    (at start (exists (?s - stack) (holds ?s ?o))))
    :effect (and (at end (shipped ?o)) (at end (not (started ?o)))
                 (forall (?s - stack) (when (at start (holds ?s ?o))
                                            (at end (and (not (holds ?s ?o)) (free ?s))))))))
