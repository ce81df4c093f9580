; Fixed-base clutter scene: remove the objects in the way of a target into the
; basket until the target can be picked (paper, Figure 19b). Typed STRIPS only.
; The base does not move: the robot reaches the table and the basket from where it stands.
(define (domain tabletop)
  (:requirements :strips :typing)
  (:types target - object  place item - target  robot - object)

  (:predicates
    (robot_at ?r - robot ?t - target)
    (hand_empty ?r - robot)
    (holding ?i - item)
    (on ?i - item ?p - place)
    ; ?i was seen at ?p: what looking achieves and a pick needs (never the goal's on)
    (located ?i - item ?p - place)
    (candidate ?i - item ?p - place)
    (next_in_way ?x - item ?i - item)
    (then_in_way ?o - item ?next - item ?i - item)
    (picked_from ?i - item ?p - place)
    (has_space ?p - place)
    ; ?dest is where objects cleared off ?p go (the basket beside the table)
    (clear_into ?p - place ?dest - place)
    ; ?i's contents are out: shaken out and seen out (the learned ShakeOut skill, seed 001)
    (emptied ?i - item)
    ; learned tasks (learn/, seed 003): ?i stands on top of the item ?b
    (on_item ?i - item ?b - item)
    ; learned tasks (learn/, seed 003): ?i hangs by an aperture on a peg of the item ?b
    (hung_on ?i - item ?b - item))

  ; Look for an item (nothing that may hide it left in its way); afterwards its pose is
  ; known: it is located there, which achieves no goal (see fulfillment).
  (:action FindObj
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?p) (candidate ?i ?p) (next_in_way ?i ?i))
    :effect (located ?i ?p))

  (:action PickObject
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?p) (located ?i ?p) (hand_empty ?r) (next_in_way ?i ?i))
    :effect (and (holding ?i) (picked_from ?i ?p) (not (on ?i ?p)) (not (located ?i ?p)) (not (hand_empty ?r))))

  (:action ReleaseObject
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?p) (holding ?i) (has_space ?p))
    :effect (and (on ?i ?p) (located ?i ?p) (hand_empty ?r) (not (holding ?i))))

  ; Drop an object that is in the way of ?i into the basket.
  (:action ReleaseAside
    :parameters (?r - robot ?o - item ?p - place ?dest - place ?i - item ?next - item)
    :precondition (and (holding ?o) (picked_from ?o ?p) (clear_into ?p ?dest)
                       (next_in_way ?o ?i) (then_in_way ?o ?next ?i))
    :effect (and (on ?o ?dest) (located ?o ?dest) (hand_empty ?r) (next_in_way ?next ?i)
                 (not (holding ?o)) (not (next_in_way ?o ?i))))

  ; Grasp a container standing on ?p, lift it over ?p, shake its contents out with the
  ; learned shaking policy and look that they are all out (seed 001). The skill keeps it
  ; lifted (the KB is told it is held), but the operator does not say (holding ?c): a
  ; planner must never take ShakeOut for a cheap pick of an item it wants elsewhere.
  (:action ShakeOut
    :parameters (?r - robot ?c - item ?p - place)
    :precondition (and (robot_at ?r ?p) (candidate ?c ?p) (hand_empty ?r))
    :effect (and (emptied ?c) (not (hand_empty ?r))))

  ; Put the held item on top of another item that was seen on ?p (a learned stacking
  ; task's goal, learn/goals.yaml); the release pose comes from the learned relations.
  (:action PlaceOn
    :parameters (?r - robot ?i - item ?b - item ?p - place)
    :precondition (and (robot_at ?r ?p) (holding ?i) (located ?b ?p))
    :effect (and (on_item ?i ?b) (hand_empty ?r) (not (holding ?i))))

  ; Hang the held item by its aperture on a peg of an item seen on ?p (a learned hanging
  ; task's goal); the pose comes from the learned relations and the pegs perception saw.
  (:action HangOn
    :parameters (?r - robot ?i - item ?b - item ?p - place)
    :precondition (and (robot_at ?r ?p) (holding ?i) (located ?b ?p))
    :effect (and (hung_on ?i ?b) (hand_empty ?r) (not (holding ?i))))
)
