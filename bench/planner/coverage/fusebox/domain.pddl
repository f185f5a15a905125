; fusebox: required concurrency, several times over. A fuse can only be mended while a match
; burns (the match's light holds from its start to its end); one hand, so one fuse at a time.
(define (domain fusebox)
  (:requirements :strips :typing :durative-actions)
  (:types match fuse)
  (:predicates (unused ?m - match) (light ?m - match) (handfree) (mended ?f - fuse))
  (:durative-action light-match
    :parameters (?m - match)
    :duration (= ?duration 8)
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse
    :parameters (?f - fuse ?m - match)
    :duration (= ?duration 5)
    :condition (and (at start (handfree)) (over all (light ?m)))
    :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f)))))
