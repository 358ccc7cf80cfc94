; One robot on a line: wb at -11, w0 (start) at 0, wa at +10, wc at +30.
; Nearest-first visits wa, wb, wc (travel 72); the listed order wb, wa, wc is
; shorter (travel 52).
(define (problem tiny-order) (:domain tiny-auv)
  (:objects r1 - robot w0 wa wb wc - waypoint)
  (:init (at r1 w0) (can-image r1) (= (speed r1) 1)
    (= (distance w0 wa) 10) (= (distance wa w0) 10)
    (= (distance w0 wb) 11) (= (distance wb w0) 11)
    (= (distance w0 wc) 30) (= (distance wc w0) 30)
    (= (distance wa wb) 21) (= (distance wb wa) 21)
    (= (distance wa wc) 20) (= (distance wc wa) 20)
    (= (distance wb wc) 41) (= (distance wc wb) 41))
  (:goal (and (imaged wb) (imaged wa) (imaged wc))))
