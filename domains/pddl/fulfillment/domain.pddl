; Grocery fulfillment for a mobile manipulator (paper, section IV.C.3 / Figure 17).
;
; Typed STRIPS only (no negative preconditions) so every UP engine, pyperplan
; included, can plan with it; negation is expressed with complementary facts.
;
; targets are what the base can stand at: a furniture front (place) or a
; viewpoint close to an item ("moved closer to the target").
; The problem (objects, initial state) is generated from knowledge-base queries
; by planners/state.py; nothing here names an individual.
(define (domain fulfillment)
  (:requirements :strips :typing)
  (:types
    target - object
    place item - target
    robot - object)

  (:predicates
    ; base of ?r stands at furniture front or close to an item
    (robot_at ?r - robot ?t - target)
    ; the hand of ?r holds nothing
    (hand_empty ?r - robot)
    ; ?i is held (single-hand robot)
    (holding ?i - item)
    ; ?i stands on ?p and its pose is believed current (KB on_physical + located): the
    ; goals' predicate, made true only by setting the item down (or true at the start)
    (on ?i - item ?p - place)
    ; ?i was seen at ?p (its pose is believed current): what looking achieves, what a
    ; pick needs; distinct from on, so looking never achieves a goal
    (located ?i - item ?p - place)
    ; ?i may be found at ?p (KB believed_at, minus told not_found) -> FindObj
    (candidate ?i - item ?p - place)
    ; occlusion chain: ?x is the first object in the way of ?i; (next_in_way ?i ?i) = ?i is clear
    (next_in_way ?x - item ?i - item)
    ; once ?o is relocated, ?next is the next object in the way of ?i (?next = ?i: clear)
    (then_in_way ?o - item ?next - item ?i - item)
    ; with the base at ?t the hand can set a held item down on ?p: every furniture
    ; from its own front, and the furniture ?p an item was picked from with the base
    ; still close to that item (minus told no_release(?t, ?p): tried and failed)
    (release_from ?t - target ?p - place)
    ; the base can go to ?t: any furniture front, or close to an item whose pose is known
    (can_approach ?t - target)
    ; the base is not known to be unable to reach ?t (minus told base_blocked(robot, ?t))
    (approach_open ?t - target)
    ; ?p has an empty slot to release an item on (KB empty_slot)
    (has_space ?p - place)
    ; ?d is a docking station (KB: a furniture of the ontology class Dock)
    (dock_at ?d - place)
    ; the charging contacts of ?d touch those of ?r (KB told docked: the Dock action's contact switch)
    (docked ?r - robot ?d - place))

  ; Move the base from one target to another (place front or close to an item).
  (:action MoveBase
    :parameters (?r - robot ?from - target ?to - target)
    :precondition (and (robot_at ?r ?from) (can_approach ?to) (approach_open ?to))
    :effect (and (robot_at ?r ?to) (not (robot_at ?r ?from))))

  ; Look for an item at a furniture it may be on; afterwards its pose is known (seen
  ; there: located, not on: looking achieves no goal). Nothing may be in its way: an
  ; item that may hide it is moved aside first. The base may then go close to it,
  ; unless that was told blocked (approach_open).
  (:action FindObj
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?p) (candidate ?i ?p) (next_in_way ?i ?i))
    :effect (and (located ?i ?p) (can_approach ?i)))

  ; Pick a located, unoccluded item with the base close to it.
  (:action PickObject
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?i) (located ?i ?p) (hand_empty ?r) (next_in_way ?i ?i))
    :effect (and (holding ?i) (release_from ?i ?p)
                 (not (on ?i ?p)) (not (located ?i ?p)) (not (hand_empty ?r))))

  ; Release the held item on a furniture the base stands at.
  (:action ReleaseObject
    :parameters (?r - robot ?i - item ?p - place)
    :precondition (and (robot_at ?r ?p) (holding ?i) (has_space ?p))
    :effect (and (on ?i ?p) (located ?i ?p) (hand_empty ?r) (not (holding ?i))))

  ; Move an occluder out of the way of ?i: release it on ?p, an empty slot of the
  ; furniture it came from (base still close to it, the usual relocation, IV.D.1)
  ; or of any furniture the base stands at (another slot, another level, the storage,
  ; the counter) when that failed. The executive gets (?r ?o ?p ?i ?next) (annotations).
  (:action ReleaseAside
    :parameters (?r - robot ?o - item ?t - target ?p - place ?i - item ?next - item)
    :precondition (and (robot_at ?r ?t) (release_from ?t ?p) (holding ?o) (has_space ?p)
                       (next_in_way ?o ?i) (then_in_way ?o ?next ?i))
    :effect (and (on ?o ?p) (located ?o ?p) (hand_empty ?r) (next_in_way ?next ?i)
                 (not (holding ?o)) (not (next_in_way ?o ?i))))

  ; Dock at a charging station the base stands at (seed 001): servo from its fiducial
  ; marker to the charging contacts, then charge (tmi/actions/dock.py).
  (:action Dock
    :parameters (?r - robot ?d - place)
    :precondition (and (robot_at ?r ?d) (dock_at ?d))
    :effect (docked ?r ?d))
)
