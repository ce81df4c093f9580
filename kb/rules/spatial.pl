/*  spatial.pl -- spatial relations COMPUTED at query time from the metric world model.

    Geometry (docs/INTERFACES.md): furniture pose = centre of its footprint on the
    floor + yaw, size (depth, width, height) along local x, y, z, front = local +x
    face; item pose = centre of its bounding cuboid + yaw, size = full extents.
    Only the latest pose belief of each object (pose/10) is seen here.

    Thresholds (metres):
      z_tol          0.02  bottom of an item within this of a support surface (a
                           furniture level or the top of another item) = contact
      support_tol    0.05  an item nothing carries within z_tol stands on the nearest
                           level within this of its bottom, over whose footprint it
                           is: how far perception may place an item whose bottom it
                           does not see (hidden by a board edge, the robot's hand)
      overlap_eps    1e-6  footprints must overlap by more than this on both axes:
                           boxes that only touch at a boundary are not "on"
      dir_tol        0.01  in_front_of/left_of allow this much interpenetration
      near_dist      0.25  near/2: centre distance at most this
      finger_gap     0.03  occludes/2: the side-approach corridor of a target is its
                           lateral extent widened by this on each side (fingers)
      block_min      0.02  occludes/2: lateral overlap with that corridor of at
                           least this blocks the approach
      slot_clearance 0.02  empty_slot/3: gap to every believed object
      slot_margin    0.02  empty_slot/3: gap to the edges of the surface
      slot_step      0.05  empty_slot/3: grid step of the candidate centres

    Every predicate also holds when told explicitly (told/1 in the KB module);
    told answers come first and are not repeated by the computed clause.
*/

z_tol(0.02).
support_tol(0.05).
overlap_eps(1.0e-6).
dir_tol(0.01).
near_dist(0.25).
finger_gap(0.03).
block_min(0.02).
slot_clearance(0.02).
slot_margin(0.02).
slot_step(0.05).

%% overlap_1d(+C1, +E1, +C2, +E2): intervals [C-E, C+E] overlap by more than overlap_eps.
overlap_1d(C1, E1, C2, E2) :-
    overlap_eps(Eps),
    min(C1 + E1, C2 + E2) - max(C1 - E1, C2 - E2) > Eps.

%% to_local(+Cos, +Sin, +OX, +OY, +X, +Y, -LX, -LY): world point into a frame at (OX, OY, yaw).
to_local(C, S, OX, OY, X, Y, LX, LY) :-
    DX is X - OX, DY is Y - OY,
    LX is C * DX + S * DY,
    LY is C * DY - S * DX.

%% half_extents(+Yaw, +SX, +SY, -EX, -EY): half extents of a rotated footprint along the frame axes.
half_extents(Yaw, SX, SY, EX, EY) :-
    AC is abs(cos(Yaw)), AS is abs(sin(Yaw)),
    EX is (AC * SX + AS * SY) / 2,
    EY is (AS * SX + AC * SY) / 2.

/* ------------------------------------------------------------ on_physical */

on_physical(A, B) :- told(on_physical(A, B)).
on_physical(A, B) :- on_computed(A, B), \+ told(on_physical(A, B)).

on_computed(A, B) :- nonvar(A), !, free_item(A), ( rests_on_level(A, B, _) ; rests_on_item(A, B) ).
on_computed(A, B) :- nonvar(B), !,
    (   furniture(B, _, _, _, _, _, _, _, _)
    ->  level(B, I, _), items_on_level(B, I, A)
    ;   items_on_item(B, A)
    ).
on_computed(A, B) :-
    pose(A, _, _, _, _, _, _, _, _, _), \+ held(A),
    ( rests_on_level(A, B, _) ; rests_on_item(A, B) ).

on_level(A, F, I) :- told(on_level(A, F, I)).
on_level(A, F, I) :-
    (   nonvar(A) -> free_item(A), rests_on_level(A, F, I)
    ;   nonvar(F) -> level(F, I, _), items_on_level(F, I, A)
    ;   pose(A, _, _, _, _, _, _, _, _, _), \+ held(A), rests_on_level(A, F, I)
    ),
    \+ told(on_level(A, F, I)).

%% An item held by a hand rests on nothing (and nothing rests on it).
free_item(A) :- pose(A, _, _, _, _, _, _, _, _, _), \+ held(A).
held(A) :- grasped_by(A, _), !.

%% rests_on_level(+A, ?F, ?I): A's bottom touches level I of F and the footprints
%% overlap; or nothing carries A within z_tol and I is the nearest level of those within
%% support_tol of A's bottom over whose footprint A stands (near_level/3).
rests_on_level(A, F, I) :- touches_level(A, F, I).
rests_on_level(A, F, I) :- loose_item(A), near_level(A, F, I).

%% touches_level(+A, ?F, ?I): A's bottom is within z_tol of level I of F, footprints overlap.
touches_level(A, F, I) :-
    pose(A, X, Y, Z, Yaw, SX, SY, SZ, _, _),
    Bottom is Z - SZ / 2,
    z_tol(T), Band0 is floor(Bottom / T),
    between(-1, 1, D), Band is Band0 + D,
    level_band(Band, F, I, LZ),
    abs(Bottom - LZ) =< T,
    footprint_on_furniture(X, Y, Yaw, SX, SY, F).

%% loose_item(+A): no level and no item carries A within z_tol.
loose_item(A) :- \+ touches_level(A, _, _), \+ rests_on_item(A, _).

%% near_level(+A, -F, -I): the level nearest A's bottom within support_tol (ties: the
%% lower level, then by name) over whose footprint A stands.
near_level(A, F, I) :-
    pose(A, X, Y, Z, Yaw, SX, SY, SZ, _, _),
    Bottom is Z - SZ / 2,
    support_tol(Tol), z_tol(T), Band0 is floor(Bottom / T), N is ceiling(Tol / T), Lo is -N,
    findall(Dist-l(LZ, F0, I0),
            ( between(Lo, N, D), Band is Band0 + D,
              level_band(Band, F0, I0, LZ),
              Dist is abs(Bottom - LZ), Dist =< Tol,
              footprint_on_furniture(X, Y, Yaw, SX, SY, F0) ),
            Near),
    msort(Near, [_-l(_, F1, I1)|_]),
    F = F1, I = I1.

%% rests_on_item(+A, ?B): A's bottom touches B's top and their world footprints overlap.
rests_on_item(A, B) :-
    pose(A, X, Y, Z, _, _, _, SZ, EX, EY),
    Bottom is Z - SZ / 2,
    z_tol(T), Band0 is floor(Bottom / T),
    between(-1, 1, D), Band is Band0 + D,
    top_band(Band, B), B \== A,
    pose(B, XB, YB, ZB, _, _, _, SZB, EXB, EYB),
    abs(Bottom - (ZB + SZB / 2)) =< T,
    overlap_1d(X, EX, XB, EXB), overlap_1d(Y, EY, YB, EYB),
    \+ held(B).

%% items_on_level(+F, +I, -A): the free items resting directly on level I of F
%% (touching it, or loose and nearest to it: rests_on_level/3).
items_on_level(F, I, A) :-
    level(F, I, LZ),
    z_tol(T), Band0 is floor(LZ / T),
    between(-1, 1, D), Band is Band0 + D,
    bottom_band(Band, A),
    pose(A, X, Y, Z, Yaw, SX, SY, SZ, _, _),
    abs(Z - SZ / 2 - LZ) =< T,
    footprint_on_furniture(X, Y, Yaw, SX, SY, F),
    \+ held(A).
items_on_level(F, I, A) :-
    level(F, I, LZ),
    support_tol(Tol), z_tol(T), Band0 is floor(LZ / T), N is ceiling(Tol / T) + 1, Lo is -N,
    between(Lo, N, D), Band is Band0 + D,
    bottom_band(Band, A),
    \+ held(A),
    loose_item(A),
    near_level(A, F, I).

%% items_on_item(+B, -A): the free items resting directly on item B.
items_on_item(B, A) :-
    pose(B, XB, YB, ZB, _, _, _, SZB, EXB, EYB),
    \+ held(B),
    Top is ZB + SZB / 2,
    z_tol(T), Band0 is floor(Top / T),
    between(-1, 1, D), Band is Band0 + D,
    bottom_band(Band, A), A \== B,
    pose(A, X, Y, Z, _, _, _, SZ, EX, EY),
    abs(Z - SZ / 2 - Top) =< T,
    overlap_1d(X, EX, XB, EXB), overlap_1d(Y, EY, YB, EYB),
    \+ held(A).

footprint_on_furniture(X, Y, Yaw, SX, SY, F) :-
    furniture(F, FX, FY, FYaw, C, S, Depth, Width, _),
    to_local(C, S, FX, FY, X, Y, LX, LY),
    half_extents(Yaw - FYaw, SX, SY, EX, EY),
    overlap_1d(LX, EX, 0.0, Depth / 2),
    overlap_1d(LY, EY, 0.0, Width / 2).

/* -------------------------------------------------------------- supports */

%% support(+A, -F, -I): the furniture level that carries A, directly or through a stack.
support(A, F, I) :- rests_on_level(A, F, I), !.
support(A, F, I) :- rests_on_item(A, B), !, support(B, F, I).

%% support_group(+F, +I, -Items): free items carried by level I of F (stacks included), sorted.
support_group(F, I, Items) :-
    findall(A, ( items_on_level(F, I, A0), stack_up(A0, A) ), Found),
    sort(Found, Items).

stack_up(A, A).
stack_up(A, C) :- items_on_item(A, B), stack_up(B, C).

%% same_support_pair(?A, ?B, -F, -I): distinct free items carried by the same level.
same_support_pair(A, B, F, I) :-
    (   nonvar(A) -> free_item(A), support(A, F, I), support_group(F, I, G), member(B, G), B \== A
    ;   nonvar(B) -> free_item(B), support(B, F, I), support_group(F, I, G), member(A, G), A \== B
    ;   findall(F0-I0, level(F0, I0, _), Levels),
        member(F-I, Levels),
        support_group(F, I, G), G = [_, _|_],
        member(A, G), member(B, G), A \== B
    ).

%% local_box(+A, +F, -LX, -LY, -EX, -EY): A's footprint in F's frame (centre, half extents).
local_box(A, F, LX, LY, EX, EY) :-
    pose(A, X, Y, _, Yaw, SX, SY, _, _, _),
    furniture(F, FX, FY, FYaw, C, S, _, _, _),
    to_local(C, S, FX, FY, X, Y, LX, LY),
    half_extents(Yaw - FYaw, SX, SY, EX, EY).

/* ----------------------------------------------------- directional relations */

%% in_front_of(A, B): same level, A wholly nearer the front (local +x) than B, lateral overlap.
in_front_of(A, B) :- told(in_front_of(A, B)).
in_front_of(A, B) :- in_front_computed(A, B), \+ told(in_front_of(A, B)).

in_front_computed(A, B) :-
    same_support_pair(A, B, F, _),
    local_box(A, F, AX, AY, AEX, AEY),
    local_box(B, F, BX, BY, BEX, BEY),
    dir_tol(T),
    AX - AEX >= BX + BEX - T,
    overlap_1d(AY, AEY, BY, BEY).

behind(A, B) :- told(behind(A, B)).
behind(A, B) :- in_front_computed(B, A), \+ told(behind(A, B)).

%% left_of(A, B): same level, A wholly at the left of B as seen facing the front
%% (a viewer on the +x side looking along -x has local -y on the left).
left_of(A, B) :- told(left_of(A, B)).
left_of(A, B) :- left_computed(A, B), \+ told(left_of(A, B)).

left_computed(A, B) :-
    same_support_pair(A, B, F, _),
    local_box(A, F, _, AY, _, AEY),
    local_box(B, F, _, BY, _, BEY),
    dir_tol(T),
    AY + AEY =< BY - BEY + T.

right_of(A, B) :- told(right_of(A, B)).
right_of(A, B) :- left_computed(B, A), \+ told(right_of(A, B)).

/* ------------------------------------------------------------------ near */

%% near(A, B): two located items (not held) whose centres are at most near_dist apart.
near(A, B) :- told(near(A, B)).
near(A, B) :-
    free_item(A), free_item(B), A \== B,
    pose(A, XA, YA, ZA, _, _, _, _, _, _),
    pose(B, XB, YB, ZB, _, _, _, _, _, _),
    near_dist(Max),
    (XA - XB) ** 2 + (YA - YB) ** 2 + (ZA - ZB) ** 2 =< Max ** 2,
    \+ told(near(A, B)).

/* ---------------------------------------------------------------- inside */

%% inside(A, B): B is a Basket; A's centre is strictly within B's footprint and A's
%% bottom between B's floor (lowest level, else 0) minus z_tol and B's rim (height).
inside(A, B) :- told(inside(A, B)).
inside(A, B) :-
    individual(B, Class), isa(Class, 'Basket'),
    furniture(B, FX, FY, _, C, S, Depth, Width, Height),
    ( level(B, 0, Floor) -> true ; Floor = 0.0 ),
    free_item(A),
    pose(A, X, Y, Z, _, _, _, SZ, _, _),
    to_local(C, S, FX, FY, X, Y, LX, LY),
    abs(LX) < Depth / 2, abs(LY) < Width / 2,
    Bottom is Z - SZ / 2, z_tol(T),
    Bottom >= Floor - T, Bottom < Height,
    \+ told(inside(A, B)).

%% heaped_over(A, B): B is a Basket; A's centre is within B's footprint and A's bottom at
%% or above B's rim (height) minus z_tol: A rests on what lies in B (a drop that ended on
%% a heap), not inside it. Such a basket is full: a next drop there lands on A and falls.
heaped_over(A, B) :- told(heaped_over(A, B)).
heaped_over(A, B) :-
    individual(B, Class), isa(Class, 'Basket'),
    furniture(B, FX, FY, _, C, S, Depth, Width, Height),
    free_item(A),
    pose(A, X, Y, Z, _, _, _, SZ, _, _),
    to_local(C, S, FX, FY, X, Y, LX, LY),
    abs(LX) < Depth / 2, abs(LY) < Width / 2,
    Bottom is Z - SZ / 2, z_tol(T),
    Bottom >= Height - T,
    \+ told(heaped_over(A, B)).

/* -------------------------------------------------------------- occludes */

%% occludes(O, T): on the same level O stands wholly in front of T (as in_front_of)
%% and overlaps laterally by at least block_min the corridor a side grasp of T from
%% the front needs: T's lateral extent widened by finger_gap on each side.
occludes(O, T) :- told(occludes(O, T)).
occludes(O, T) :- occludes_computed(O, T), \+ told(occludes(O, T)).

occludes_computed(O, T) :-
    same_support_pair(O, T, F, _),
    local_box(O, F, OX, OY, OEX, OEY),
    local_box(T, F, TX, TY, TEX, TEY),
    dir_tol(Tol), finger_gap(Gap), block_min(Min),
    OX - OEX >= TX + TEX - Tol,
    Overlap is min(OY + OEY, TY + TEY + Gap) - max(OY - OEY, TY - TEY - Gap),
    Overlap >= Min.

/* ------------------------------------------------------------ empty_slot */

%% empty_slot(+F, +[SX, SY, SZ], -[X, Y, Z]): a world point on a support surface of F
%% (Z = surface height) where a cuboid of that size, aligned with F, fits: at least
%% slot_margin inside the surface edges, slot_clearance from every believed object
%% whose height span meets the cuboid's, and below the next level up.  Candidates
%% on a slot_step grid, front-most first, then lowest level, then nearest the centre line.
empty_slot(F, Size, Point) :- told(empty_slot(F, Size, Point)).
empty_slot(F, [SX, SY, SZ], Point) :-
    furniture(F, FX, FY, _, C, S, Depth, Width, _),
    findall(k(IX, I, AY)-[X, Y, Z],
            ( slot_candidate(F, Depth, Width, SX, SY, SZ, IX, I, LX, LY, Z),
              AY is abs(LY),
              X is FX + C * LX - S * LY,
              Y is FY + S * LX + C * LY ),
            Candidates),
    msort(Candidates, Sorted),
    member(_-Point, Sorted),
    \+ told(empty_slot(F, [SX, SY, SZ], Point)).

slot_candidate(F, Depth, Width, SX, SY, SZ, IX, I, LX, LY, Z) :-
    level(F, I, Z),
    (   I1 is I + 1, level(F, I1, Next) -> Next - Z >= SZ ; true ),
    slot_obstacles(F, Z, SZ, Obstacles),
    slot_margin(Margin), slot_step(Step),
    XMax is Depth / 2 - Margin - SX / 2, XMin is -XMax,
    YMax is Width / 2 - Margin - SY / 2,
    XMax >= XMin - 1.0e-9, YMax >= -1.0e-9,
    NX is floor((XMax - XMin) / Step + 1.0e-9),
    NY is floor(YMax / Step + 1.0e-9),
    between(0, NX, IX), LX is XMax - IX * Step,
    between(0, NY, IY), Half is IY * Step,
    ( Half =:= 0 -> LY = 0.0 ; ( LY is -Half ; LY is Half ) ),
    slot_free(LX, LY, SX, SY, Obstacles).

%% slot_obstacles(+F, +Z, +SZ, -Boxes): local footprints b(LX, LY, EX, EY) of located
%% items whose height span meets [Z, Z + SZ] (held items are in the hand, not here).
slot_obstacles(F, Z, SZ, Boxes) :-
    findall(b(LX, LY, EX, EY),
            ( pose(A, _, _, AZ, _, _, _, ASZ, _, _),
              AZ - ASZ / 2 < Z + SZ, AZ + ASZ / 2 > Z + 1.0e-3,
              \+ held(A),
              local_box(A, F, LX, LY, EX, EY) ),
            Boxes).

slot_free(LX, LY, SX, SY, Obstacles) :-
    slot_clearance(G),
    HX is SX / 2 + G, HY is SY / 2 + G,
    \+ ( member(b(OX, OY, OEX, OEY), Obstacles),
         abs(LX - OX) < HX + OEX,
         abs(LY - OY) < HY + OEY ).

/* -------------------------------------------------------------- may_hide */

%% may_hide(X, T): T is not located (not seen where it is believed), and the located
%% item X may hide it from the camera: on a level of T's believed place there is a
%% free position (no located item overlaps T's a-priori footprint there) that the
%% items standing wholly in front of it cover, seen from the front, over at least
%% 1 - hide_visible of T's width, and X is one of those items.  Perception detects an
%% object when hide_visible of it shows (sim/perception.py), so such a position is
%% one T may stand at unseen.  Answers come best first, without repeats, ranked along
%% the line of sight from the viewpoint the robot looks from (sight_rank/3): the item
%% the line passes through first (the one directly between the viewpoint and where T
%% is believed), the one nearest the viewpoint among those; then the others by how far
%% they stand off that line.  Every item covering a hidden position is ranked, also
%% one that shares the cover with another (a row behind a row): its removal is what
%% uncovers the spot after the front one's.
%%
%%   hide_visible 0.3    share of T's width that must show for a detection
%%   hide_height  0.5    an item lower than this share of T's height hides nothing
%%   hide_step    0.025  grid step of the candidate positions of T (its centre)
%%
%% T's footprint is taken as a square of its smaller side (its yaw is unknown), so
%% the rule errs towards "may hide" (a removal too many, never a region missed).

hide_visible(0.3).
hide_height(0.5).
hide_step(0.025).

may_hide(X, T) :- told(may_hide(X, T)).
may_hide(X, T) :-
    hide_target(T),
    hiders(T, Ranked),
    member(X, Ranked),
    \+ told(may_hide(X, T)).

hide_target(T) :- nonvar(T), !, item_size(T, _, _, _), \+ located(T), \+ held(T).
hide_target(T) :- item_size(T, _, _, _), \+ located(T), \+ held(T).

%% hiders(+T, -Xs): the items that may hide T at its believed place, best first.
hiders(T, Xs) :-
    believed_place(T, F),
    item_size(T, SX, SY, SZ),
    H is min(SX, SY) / 2,
    findall(X, ( hidden_position(F, H, SZ, Cs), member(c(X, _, _), Cs) ), Pool0),
    sort(Pool0, Pool),
    Pool \== [],
    sight_rank(F, Pool, Xs).

%% sight_rank(+F, +Items, -Ranked): Items by the line of sight from the viewpoint on F
%% (viewpoint/5): how far each footprint stands off the line (0 when the line passes
%% through it), then how far along the line (nearest the viewpoint first), then the id.
sight_rank(F, Items, Ranked) :-
    viewpoint(F, VX, VY, DX, DY),
    findall(k(Off, Along, X),
            ( member(X, Items),
              local_box(X, F, CX, CY, CEX, CEY),
              RX is CX - VX, RY is CY - VY,
              Along is RX * DX + RY * DY,
              Perp is abs(RX * DY - RY * DX),
              Half is abs(DY) * CEX + abs(DX) * CEY,
              Off is max(0.0, Perp - Half) ),
            Keys),
    msort(Keys, Sorted),
    findall(X, member(k(_, _, X), Sorted), Ranked).

%% viewpoint(+F, -VX, -VY, -DX, -DY): where the robot looks at F from, in F's frame, and
%% the direction it looks in: its base and heading when it stands at F (it looked from
%% there), else straight on from the middle of F's front (FindObj's first viewpoint).
viewpoint(F, VX, VY, DX, DY) :-
    robot_at(R, F), robot_base(R, X, Y, Yaw), !,
    furniture(F, FX, FY, FYaw, C, S, _, _, _),
    to_local(C, S, FX, FY, X, Y, VX, VY),
    DX is cos(Yaw - FYaw), DY is sin(Yaw - FYaw).
viewpoint(F, VX, 0.0, -1.0, 0.0) :-
    furniture(F, _, _, _, _, _, Depth, _, _),
    VX is Depth / 2.

%% hidden_position(+F, +H, +SZ, -Cs): a free centre (local PX, PY) on a level of F for a
%% footprint of half side H and height SZ, covered enough from the front; Cs lists the
%% covering items c(X, Lo, Hi) with the lateral interval each covers of [PY - H, PY + H].
hidden_position(F, H, SZ, Cs) :-
    furniture(F, _, _, _, _, _, Depth, Width, _),
    level(F, I, Z),
    (   I1 is I + 1, level(F, I1, Next) -> Next - Z >= SZ ; true ),
    hide_height(HR), MinTop is Z + HR * SZ,
    findall(c(X, CX, CY, CEX, CEY),
            ( support_group(F, I, Group), member(X, Group),
              pose(X, _, _, XZ, _, _, _, XSZ, _, _), XZ + XSZ / 2 >= MinTop,
              local_box(X, F, CX, CY, CEX, CEY) ),
            Casters),
    Casters \== [],
    slot_obstacles(F, Z, SZ, Obstacles),
    hide_step(Step), dir_tol(Tol), hide_visible(V),
    XMax is Depth / 2 - H, YMax is Width / 2 - H,
    XMax >= 0, YMax >= 0,
    NX is floor(2 * XMax / Step + 1.0e-9), NY is floor(2 * YMax / Step + 1.0e-9),
    between(0, NX, IX), PX is -XMax + IX * Step,
    between(0, NY, IY), PY is -YMax + IY * Step,
    \+ ( member(b(OX, OY, OEX, OEY), Obstacles),
         abs(PX - OX) < H + OEX, abs(PY - OY) < H + OEY ),
    findall(c(X, Lo, Hi),
            ( member(c(X, CX, CY, CEX, CEY), Casters),
              CX - CEX >= PX + H - Tol,
              Lo is max(CY - CEY, PY - H), Hi is min(CY + CEY, PY + H), Hi > Lo ),
            Cs),
    Cs \== [],
    covered_length(Cs, Len),
    Len >= (1 - V) * 2 * H.

%% covered_length(+Cs, -Len): length of the union of the intervals of Cs.
covered_length(Cs, Len) :-
    findall(Lo-Hi, member(c(_, Lo, Hi), Cs), Intervals),
    msort(Intervals, Sorted),
    union_length(Sorted, Len).

union_length([], 0.0).
union_length([Lo-Hi|Rest], Len) :- union_length_(Rest, Lo, Hi, 0.0, Len).
union_length_([], Lo, Hi, Acc, Len) :- Len is Acc + Hi - Lo.
union_length_([L2-H2|Rest], Lo, Hi, Acc, Len) :-
    (   L2 =< Hi
    ->  H3 is max(Hi, H2), union_length_(Rest, Lo, H3, Acc, Len)
    ;   Acc2 is Acc + Hi - Lo, union_length_(Rest, L2, H2, Acc2, Len)
    ).
