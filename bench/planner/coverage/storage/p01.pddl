; 1 depots (2x2, access point area 1-1), 1 hoists, 2 crates, 3 free depot areas; lower bound of the makespan: 9
(define (problem storage-p01)
  (:domain storage)
  (:objects depot0-1-1 depot0-1-2 depot0-2-1 depot0-2-2 container-0-0 container-0-1 - storearea
            loadarea - transitarea
            hoist0 - hoist
            crate0 crate1 - crate
            container0 - container
            depot0 - depot)
  (:init
    (area-in depot0-1-1 depot0)
    (area-in depot0-1-2 depot0)
    (area-in depot0-2-1 depot0)
    (area-in depot0-2-2 depot0)
    (at hoist0 depot0-2-2) (available hoist0)
    (clear depot0-2-1)
    (clear depot0-1-2)
    (clear depot0-1-1)
    (area-in container-0-0 container0) (on crate0 container-0-0) (crate-in crate0 container0)
    (area-in container-0-1 container0) (on crate1 container-0-1) (crate-in crate1 container0)
    (connected depot0-1-1 depot0-1-2)
    (connected depot0-1-2 depot0-1-1)
    (connected depot0-1-1 depot0-2-1)
    (connected depot0-2-1 depot0-1-1)
    (connected depot0-1-2 depot0-2-2)
    (connected depot0-2-2 depot0-1-2)
    (connected depot0-2-1 depot0-2-2)
    (connected depot0-2-2 depot0-2-1)
    (connected depot0-1-1 loadarea)
    (connected loadarea depot0-1-1)
    (connected container-0-0 loadarea)
    (connected loadarea container-0-0)
    (connected container-0-1 loadarea)
    (connected loadarea container-0-1))
  (:goal (and (crate-in crate0 depot0) (crate-in crate1 depot0)))
  (:metric minimize (total-time)))
