; 1 depots, 2 distributors, 2 trucks, 3 hoists, 4 pallets, 6 crates (4 with a goal).
(define (problem depots-p01)
  (:domain depots)
  (:objects
    depot0 - depot
    distributor0 distributor1 - distributor
    truck0 truck1 - truck
    hoist0 hoist1 hoist2 - hoist
    pallet0 pallet1 pallet2 pallet3 - pallet
    crate0 crate1 crate2 crate3 crate4 crate5 - crate)
  (:init
    (= (drive-time depot0 distributor0) 9)
    (= (drive-time depot0 distributor1) 5)
    (= (drive-time distributor0 depot0) 7)
    (= (drive-time distributor0 distributor1) 4)
    (= (drive-time distributor1 depot0) 10)
    (= (drive-time distributor1 distributor0) 11)
    (at truck0 distributor0)
    (at truck1 depot0)
    (at hoist0 depot0) (available hoist0)
    (at hoist1 distributor0) (available hoist1)
    (at hoist2 distributor1) (available hoist2)
    (at pallet0 depot0)
    (at pallet1 distributor0)
    (at pallet2 distributor1)
    (at pallet3 depot0)
    (at crate0 depot0) (on crate0 pallet3)
    (at crate1 distributor1) (on crate1 pallet2)
    (at crate2 depot0) (on crate2 crate0)
    (at crate3 distributor1) (on crate3 crate1)
    (at crate4 distributor0) (on crate4 pallet1)
    (at crate5 depot0) (on crate5 crate2)
    (clear pallet0)
    (clear crate4)
    (clear crate3)
    (clear crate5)
  )
  (:goal (and
    (on crate3 pallet3)
    (on crate1 pallet2)
    (on crate2 crate1)
    (on crate0 pallet1)
  ))
  (:metric minimize (total-time)))
