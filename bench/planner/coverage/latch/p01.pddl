; 3 rooms in a row, every door closed, 2 balls to move, 1 robots with two grippers each.
(define (problem latch-3-2-1)
  (:domain latch)
  (:objects r0 r1 r2 - room
            door0 door1 - door
            bot0 - robot
            g0 g1 - gripper
            b0 b1 - ball)
  (:init
    (at-robot bot0 r0) (has bot0 g0) (has bot0 g1) (free g0) (free g1)
    (closed door0) (connects door0 r0 r1) (connects door0 r1 r0)
    (closed door1) (connects door1 r1 r2) (connects door1 r2 r1)
    (at b0 r1)
    (at b1 r1)
  )
  (:goal (and (at b0 r2) (at b1 r2)))
  (:metric minimize (total-time)))
