; cellar: required concurrency, many times over, with a scarce resource. A fuse is mended only
; while a match burns (light holds from the match's start to its end); one free hand, taken
; by a mend at its start and given back at its end; each match burns once, some long enough
; for several mends in a row.
(define (domain cellar)
  (:requirements :strips :typing :durative-actions)
  (:types match fuse)
  (:predicates (unused ?m - match) (light ?m - match) (handfree) (mended ?f - fuse))
  (:functions (burn-time ?m - match) (mend-time ?f - fuse))
  (:durative-action light-match
    :parameters (?m - match)
    :duration (= ?duration (burn-time ?m))
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse
    :parameters (?f - fuse ?m - match)
    :duration (= ?duration (mend-time ?f))
    :condition (and (at start (handfree)) (over all (light ?m)))
    :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f)))))
