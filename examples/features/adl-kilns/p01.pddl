; kiln0 is declared twice, once per type, as the TMS problems do.
(define (problem adl-kilns-1)
  (:domain adl-kilns)
  (:objects kiln0 - kiln8 kiln0 - kiln20 pa pb - piece)
  (:init (small pa) (large pb))
  (:goal (and (baked pa) (baked pb)))
  (:metric minimize (total-time)))
