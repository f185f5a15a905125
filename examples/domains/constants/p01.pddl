; DOCK is declared again in :objects, upper-case: real problem files do that.
(define (problem constants-p01)
  (:domain constants)
  (:objects R1 - robot hall DOCK - room)
  (:init (in r1 hall) (door hall dock) (door dock hall))
  (:goal (and (charged r1) (in r1 hall))))
