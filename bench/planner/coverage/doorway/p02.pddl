; 4 rooms in a row, 4 balls to bring back, 1 robots.
(define (problem doorway-4-4-1)
  (:domain doorway)
  (:objects r0 r1 r2 r3 - room
            door0 door1 door2 - door
            bot0 - robot
            g0 g1 - gripper
            b0 b1 b2 b3 - ball)
  (:init
    (at-robot bot0 r0) (has bot0 g0) (has bot0 g1) (free g0) (free g1)
    (closed door0) (connects door0 r0 r1) (connects door0 r1 r0)
    (closed door1) (connects door1 r1 r2) (connects door1 r2 r1)
    (closed door2) (connects door2 r2 r3) (connects door2 r3 r2)
    (at b0 r3)
    (at b1 r2)
    (at b2 r3)
    (at b3 r2)
  )
  (:goal (and (at b0 r0) (at b1 r0) (at b2 r0) (at b3 r0)))
  (:metric minimize (total-time)))
