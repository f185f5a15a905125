; 5 rooms in a row, 6 balls to bring back, 2 robots.
(define (problem doorway-5-6-2)
  (:domain doorway)
  (:objects r0 r1 r2 r3 r4 - room
            door0 door1 door2 door3 - door
            bot0 bot1 - robot
            g0 g1 g2 g3 - gripper
            b0 b1 b2 b3 b4 b5 - ball)
  (:init
    (at-robot bot0 r0) (has bot0 g0) (has bot0 g1) (free g0) (free g1)
    (at-robot bot1 r0) (has bot1 g2) (has bot1 g3) (free g2) (free g3)
    (closed door0) (connects door0 r0 r1) (connects door0 r1 r0)
    (closed door1) (connects door1 r1 r2) (connects door1 r2 r1)
    (closed door2) (connects door2 r2 r3) (connects door2 r3 r2)
    (closed door3) (connects door3 r3 r4) (connects door3 r4 r3)
    (at b0 r4)
    (at b1 r3)
    (at b2 r4)
    (at b3 r3)
    (at b4 r4)
    (at b5 r3)
  )
  (:goal (and (at b0 r0) (at b1 r0) (at b2 r0) (at b3 r0) (at b4 r0) (at b5 r0)))
  (:metric minimize (total-time)))
