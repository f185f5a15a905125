; 8 rooms in a row, every door closed, 10 balls to move, 2 robots with two grippers each.
(define (problem latch-8-10-2)
  (:domain latch)
  (:objects r0 r1 r2 r3 r4 r5 r6 r7 - room
            door0 door1 door2 door3 door4 door5 door6 - door
            bot0 bot1 - robot
            g0 g1 g2 g3 - gripper
            b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 - ball)
  (:init
    (at-robot bot0 r0) (has bot0 g0) (has bot0 g1) (free g0) (free g1)
    (at-robot bot1 r7) (has bot1 g2) (has bot1 g3) (free g2) (free g3)
    (closed door0) (connects door0 r0 r1) (connects door0 r1 r0)
    (closed door1) (connects door1 r1 r2) (connects door1 r2 r1)
    (closed door2) (connects door2 r2 r3) (connects door2 r3 r2)
    (closed door3) (connects door3 r3 r4) (connects door3 r4 r3)
    (closed door4) (connects door4 r4 r5) (connects door4 r5 r4)
    (closed door5) (connects door5 r5 r6) (connects door5 r6 r5)
    (closed door6) (connects door6 r6 r7) (connects door6 r7 r6)
    (at b0 r1)
    (at b1 r4)
    (at b2 r7)
    (at b3 r2)
    (at b4 r5)
    (at b5 r0)
    (at b6 r3)
    (at b7 r6)
    (at b8 r1)
    (at b9 r4)
  )
  (:goal (and (at b0 r6) (at b1 r3) (at b2 r0) (at b3 r5) (at b4 r2) (at b5 r7) (at b6 r4) (at b7 r1) (at b8 r6) (at b9 r3)))
  (:metric minimize (total-time)))
