/*  hands.pl -- robot, hand and belief predicates COMPUTED from the world model.

    robot_at_dist 1.0 m: robot_at(R, F) holds when R's base position is on F's
    front side (local x >= depth/2) and at most this far from F's front face
    (the segment x = depth/2, |y| <= width/2 in F's frame).

    Every predicate also holds when told explicitly (told/1).
*/

robot_at_dist(1.0).

%% instance_of(X, C): X's class is C or a subclass of C (ontology closure).
instance_of(X, C) :- told(instance_of(X, C)).
instance_of(X, C) :- individual(X, D), isa(D, C), \+ told(instance_of(X, C)).

%% grasped_by(O, H): the last grasp event on O was by H and no release followed.
grasped_by(O, H) :- told(grasped_by(O, H)).
grasped_by(O, H) :- grasped(O, H), \+ told(grasped_by(O, H)).

%% empty_hand(H): H holds nothing.
empty_hand(H) :- told(empty_hand(H)).
empty_hand(H) :- hand(H, _), \+ grasped_by(_, H), \+ told(empty_hand(H)).

%% open_hand(H) / close_hand(H): the gripper joint state last reported is open / closed.
open_hand(H) :- told(open_hand(H)).
open_hand(H) :- hand_state(H, open, _), \+ told(open_hand(H)).

close_hand(H) :- told(close_hand(H)).
close_hand(H) :- hand_state(H, closed, _), \+ told(close_hand(H)).

robot_at(R, F) :- told(robot_at(R, F)).
robot_at(R, F) :-
    robot_base(R, X, Y, _),
    furniture(F, FX, FY, _, C, S, Depth, Width, _),
    to_local(C, S, FX, FY, X, Y, LX, LY),
    LX >= Depth / 2,
    DX is LX - Depth / 2, DY is max(0.0, abs(LY) - Width / 2),
    robot_at_dist(Max),
    DX * DX + DY * DY =< Max * Max,
    \+ told(robot_at(R, F)).

%% located(O): O has a current pose belief (perceived and not forgotten since).
located(O) :- told(located(O)).
located(O) :- pose(O, _, _, _, _, _, _, _, _, _), \+ told(located(O)).

%% believed_at(O, F): one place per object: the furniture carrying it now (if located
%% and not held), else the furniture it was last seen on, else its a-priori stock place.
believed_at(O, F) :- told(believed_at(O, F)).
believed_at(O, F) :-
    ( nonvar(O) -> true ; individual(O, _) ),
    believed_place(O, F0),
    \+ told(believed_at(O, F0)),
    F = F0.

believed_place(O, F) :- free_item(O), support(O, F, _), !.
believed_place(O, F) :- last_seen(O, F), !.
believed_place(O, F) :- stock(O, F).
