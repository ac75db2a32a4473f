(define (domain shape_sorter-domain)
 (:requirements :strips :typing :equality :action-costs)
 (:types robot pose shape klevel mlevel blob context step)
 (:constants
   catcher picker - robot
   neutral oversphere overtable show - pose
   k0 k1 k2 k3 k4 k5 k6 k7 k8 - klevel
   m0 m1 m2 m3 - mlevel
   t_blue_0 t_blue_1 t_blue_2 t_blue_3 t_green_0 t_green_1 t_green_2 t_green_3 t_red_0 t_red_1 t_red_10 t_red_11 t_red_2 t_red_3 t_red_4 t_red_5 t_red_6 t_red_7 t_red_8 t_red_9 - step
 )
 (:predicates 
             (robot_at ?r - robot ?o - pose)
             (move ?r - robot ?src - pose ?dst - pose)
             (cavity_of ?o - pose ?s - shape)
             (k_at ?k - klevel)
             (k_next ?k - klevel ?k2 - klevel)
             (pick_ok ?k - klevel)
             (m_at ?m - mlevel)
             (m_next ?m - mlevel ?m2 - mlevel)
             (rot_ok ?m - mlevel)
             (on_table ?d - blob)
             (holding ?d - blob)
             (inserted ?d - blob)
             (hand_empty)
             (committed ?d - blob ?s - shape)
             (cleared ?d - blob ?s - shape)
             (ctx ?c - context)
             (step_from ?t - step ?c - context)
             (step_to ?t - step ?c - context)
             (step_blob ?t - step ?d - blob)
             (step_shape ?t - step ?s - shape)
             (can_insert ?t - step)
             (can_ask ?t - step)
 )
 (:functions 
             (total-cost) - number
 )
 (:action assume_pose
  :parameters ( ?r - robot ?src - pose ?dst - pose)
  :precondition (and (robot_at ?r ?src) (move ?r ?src ?dst))
  :effect (and (not (robot_at ?r ?src)) (robot_at ?r ?dst) (increase (total-cost) 100000)))
 (:action observe_table__k0
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k0))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 100000)))
 (:action observe_table__k1
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k1))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 122158)))
 (:action observe_table__k2
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k2))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 155791)))
 (:action observe_table__k3
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k3))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 193745)))
 (:action observe_table__k4
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k4))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 234146)))
 (:action observe_table__k5
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k5))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 276144)))
 (:action observe_table__k6
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k6))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 319274)))
 (:action observe_table__k7
  :parameters ( ?k - klevel ?k2 - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (k_next ?k ?k2) (= ?k k7))
  :effect (and (not (k_at ?k)) (k_at ?k2) (increase (total-cost) 363251)))
 (:action pick__k8
  :parameters ( ?d - blob ?k - klevel)
  :precondition (and (robot_at picker neutral) (robot_at catcher neutral) (k_at ?k) (pick_ok ?k) (on_table ?d) (hand_empty) (= ?k k8))
  :effect (and (not (on_table ?d)) (holding ?d) (not (hand_empty)) (not (robot_at picker neutral)) (robot_at picker overtable) (increase (total-cost) 104710)))
 (:action show_blob__m0
  :parameters ( ?d - blob ?m - mlevel ?m2 - mlevel)
  :precondition (and (robot_at picker show) (robot_at catcher neutral) (holding ?d) (m_at ?m) (m_next ?m ?m2) (= ?m m0))
  :effect (and (not (m_at ?m)) (m_at ?m2) (increase (total-cost) 100000)))
 (:action show_blob__m1
  :parameters ( ?d - blob ?m - mlevel ?m2 - mlevel)
  :precondition (and (robot_at picker show) (robot_at catcher neutral) (holding ?d) (m_at ?m) (m_next ?m ?m2) (= ?m m1))
  :effect (and (not (m_at ?m)) (m_at ?m2) (increase (total-cost) 214787)))
 (:action show_blob__m2
  :parameters ( ?d - blob ?m - mlevel ?m2 - mlevel)
  :precondition (and (robot_at picker show) (robot_at catcher neutral) (holding ?d) (m_at ?m) (m_next ?m ?m2) (= ?m m2))
  :effect (and (not (m_at ?m)) (m_at ?m2) (increase (total-cost) 284961)))
 (:action show_blob__m3
  :parameters ( ?d - blob ?m - mlevel ?m2 - mlevel)
  :precondition (and (robot_at picker show) (robot_at catcher neutral) (holding ?d) (m_at ?m) (m_next ?m ?m2) (= ?m m3))
  :effect (and (not (m_at ?m)) (m_at ?m2) (increase (total-cost) 348573)))
 (:action receive_feedback__t_blue_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_0))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 68329)))
 (:action receive_feedback__t_blue_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_1))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 68329)))
 (:action receive_feedback__t_blue_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_2))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_blue_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_3))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_red_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_0))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 61836)))
 (:action receive_feedback__t_red_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_1))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 62818)))
 (:action receive_feedback__t_red_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_2))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 70826)))
 (:action receive_feedback__t_red_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_3))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 75518)))
 (:action receive_feedback__t_red_4
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_4))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 75518)))
 (:action receive_feedback__t_red_5
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_5))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 75237)))
 (:action receive_feedback__t_red_6
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_6))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 75237)))
 (:action receive_feedback__t_red_7
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_7))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 61344)))
 (:action receive_feedback__t_red_8
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_8))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 61344)))
 (:action receive_feedback__t_red_9
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_9))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_red_10
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_10))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_red_11
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_11))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_green_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_0))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 113605)))
 (:action receive_feedback__t_green_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_1))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 113605)))
 (:action receive_feedback__t_green_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_2))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action receive_feedback__t_green_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context)
  :precondition (and (robot_at picker show) (holding ?d) (ctx ?c) (can_ask ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_3))
  :effect (and (not (ctx ?c)) (ctx ?c2) (committed ?d ?s) (cleared ?d ?s) (increase (total-cost) 150000)))
 (:action insert__t_blue_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_0))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 181671)))
 (:action insert__t_blue_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_1))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 181671)))
 (:action insert__t_blue_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_2))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_blue_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_blue_3))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_red_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_0))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 188164)))
 (:action insert__t_red_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_1))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 187182)))
 (:action insert__t_red_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_2))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 179174)))
 (:action insert__t_red_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_3))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 174482)))
 (:action insert__t_red_4
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_4))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 174482)))
 (:action insert__t_red_5
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_5))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 174763)))
 (:action insert__t_red_6
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_6))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 174763)))
 (:action insert__t_red_7
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_7))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 188656)))
 (:action insert__t_red_8
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_8))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 188656)))
 (:action insert__t_red_9
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_9))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_red_10
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_10))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_red_11
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_red_11))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_green_0
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_0))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 136395)))
 (:action insert__t_green_1
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_1))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 136395)))
 (:action insert__t_green_2
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_2))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert__t_green_3
  :parameters ( ?d - blob ?s - shape ?t - step ?c - context ?c2 - context ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (ctx ?c) (can_insert ?t) (step_from ?t ?c) (step_to ?t ?c2) (step_blob ?t ?d) (step_shape ?t ?s) (= ?t t_green_3))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (not (ctx ?c)) (ctx ?c2) (increase (total-cost) 100000)))
 (:action insert_committed
  :parameters ( ?d - blob ?s - shape ?m - mlevel ?o - pose)
  :precondition (and (robot_at picker neutral) (robot_at catcher ?o) (cavity_of ?o ?s) (holding ?d) (m_at ?m) (rot_ok ?m) (cleared ?d ?s) (committed ?d ?s))
  :effect (and (not (holding ?d)) (not (committed ?d ?s)) (not (cleared ?d ?s)) (inserted ?d) (hand_empty) (not (robot_at picker neutral)) (robot_at picker oversphere) (not (m_at ?m)) (m_at m0) (increase (total-cost) 100000)))
)
