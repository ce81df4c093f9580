/*  core.pl -- the plumbing between Python and the rules (loaded once into user).

    Every KnowledgeBase owns one module (kp_kb_<n>) that holds its facts and its
    own compiled copy of the rules of spatial.pl and hands.pl (read once by
    kp_load_rules/2, asserted into each new module, then compiled to static
    code), so a query M:on_physical(A, B) reads the facts of M only.  Python calls only the kp_*
    entry points below, with terms built through the foreign interface (never
    with text pasted into a goal), and gets one string back per call:

      kp_ask/5       "N<RS>row<RS>row..."  values of a row joined by <US>;
                     atoms as their text, numbers and compound terms tagged <GS>
      kp_ask_text/5  JSON list of {Variable: value} (for notebooks)
      kp_op/3        "" on success
    Any exception becomes "!<message>" (the Python side raises QueryError).
*/

:- use_module(library(lists)).
:- use_module(library(apply)).

%% Facts a knowledge-base module holds (all dynamic, asserted incrementally).
kp_fact(individual/2).        % individual(Id, DirectClass)
kp_fact(isa/2).               % isa(Class, Super): reflexive-transitive subclass closure
kp_fact(furniture/9).         % furniture(F, X, Y, Yaw, Cos, Sin, Depth, Width, Height)
kp_fact(level/3).             % level(F, Index, Z): support surfaces, lowest first
kp_fact(level_band/4).        % level_band(Band, F, Index, Z): index of levels by height band
kp_fact(pose/10).             % pose(O, X, Y, Z, Yaw, SX, SY, SZ, EX, EY): latest belief; EX/EY world AABB half extents
kp_fact(bottom_band/2).       % bottom_band(Band, O): index of item bottoms by height band
kp_fact(top_band/2).          % top_band(Band, O): index of item tops by height band
kp_fact(grasped/2).           % grasped(O, Hand)
kp_fact(hand/2).              % hand(Hand, Robot)
kp_fact(hand_state/3).        % hand_state(Hand, open|closed, Opening)
kp_fact(robot_base/4).        % robot_base(Robot, X, Y, Yaw)
kp_fact(stock/2).             % stock(O, F): a-priori place where O is stocked
kp_fact(item_size/4).         % item_size(O, SX, SY, SZ): a-priori size of an item
kp_fact(last_seen/2).         % last_seen(O, F): furniture O was last perceived on
kp_fact(told/1).              % told(Goal): a computed predicate told explicitly
kp_fact(not_found/2).         % told-only predicates
kp_fact(unreachable_from/2).
kp_fact(has_role/2).          % has_role(F, Role): what a furniture is for (home, display, storage)

%% kp_band(+M, +Z, -Band): height band of width z_tol (spatial.pl), so contacts
%% within the tolerance are found by looking up the band and its two neighbours.
kp_band(M, Z, Band) :- M:z_tol(T), Band is floor(Z / T).

/* ---------------------------------------------------------------- loading */

:- dynamic kp_rule_clause/2.   % kp_rule_clause(File, Clause)

%% kp_load_rules(+File, -Out): remember the clauses of a rules file (directives skipped).
kp_load_rules(File, Out) :-
    catch(( retractall(kp_rule_clause(File, _)),
            setup_call_cleanup(open(File, read, In), kp_read_clauses(File, In), close(In)),
            Out = "" ),
          E, kp_error_text(E, Out)).

kp_read_clauses(File, In) :-
    read_term(In, Term, []),
    (   Term == end_of_file -> true
    ;   ( Term = (:- _) -> true ; assertz(kp_rule_clause(File, Term)) ),
        kp_read_clauses(File, In)
    ).

%% kp_install_rules(+M): copy every remembered rule clause into M and compile it.
kp_install_rules(M) :-
    forall(kp_rule_clause(_, Clause), assertz(M:Clause)),
    findall(M:N/A,
            ( kp_rule_clause(_, Clause),
              ( Clause = (Head :- _) -> true ; Head = Clause ),
              functor(Head, N, A) ),
            Preds0),
    sort(Preds0, Preds),
    compile_predicates(Preds).

/* ----------------------------------------------------------------- errors */

kp_error_text(kp_unknown(N/A, Known), Out) :- !,
    maplist([P, T]>>format(atom(T), '~w', [P]), Known, Ts),
    atomic_list_concat(Ts, ', ', KnownText),
    format(string(Out), "!Unknown predicate ~w/~w; known: ~w", [N, A, KnownText]).
kp_error_text(kp_limit(inferences, N), Out) :- !,
    format(string(Out), "!query exceeded ~D inferences (inference_limit=~w)", [N, N]).
kp_error_text(kp_limit(seconds, S), Out) :- !,
    format(string(Out), "!query exceeded ~w s (time_limit_s=~w)", [S, S]).
kp_error_text(kp_reserved(N/A, Why), Out) :- !,
    format(string(Out), "!declare_told: ~q is ~w; choose another name", [N/A, Why]).
kp_error_text(E, Out) :-
    (   catch('$messages':translate_message(E, Lines, []), _, fail),
        catch(with_output_to(string(S0), print_message_lines(current_output, '', Lines)), _, fail)
    ->  split_string(S0, "", "\n ", [S])
    ;   term_string(E, S)
    ),
    string_concat("!", S, Out).

/* ---------------------------------------------------------------- queries */

%% kp_ask(+M, +Goal, +Vars, +limits(Inferences, Seconds), -Out): solved within
%% the limits (kp_bounded/2, raw_query.pl).
kp_ask(M, Goal, Vars, Limits, Out) :-
    catch(kp_ask_(M, Goal, Vars, Limits, Out), E, kp_error_text(E, Out)).

kp_ask_(M, Goal, v, Limits, Out) :- !,
    kp_bounded(Limits, aggregate_all(count, M:Goal, N)),
    atom_string(N, Out).
kp_ask_(M, Goal, Vars, Limits, Out) :-
    kp_bounded(Limits, findall(Vars, M:Goal, Rows)),
    length(Rows, N),
    maplist(kp_row, Rows, Texts),
    char_code(RS, 30),
    atomic_list_concat([N|Texts], RS, Out).

kp_row(Row, Text) :-
    Row =.. [_|Values],
    (   Values = [One]
    ->  kp_tag(One, Text)
    ;   maplist(kp_tag, Values, Tagged),
        char_code(US, 31),
        atomic_list_concat(Tagged, US, Text)
    ).

%% kp_tag(+Value, -Text): atoms pass through untouched (the common case).
kp_tag(V, T) :- atom(V), !, T = V.
kp_tag(V, T) :- integer(V), !, char_code(GS, 29), atomic_list_concat([GS, i, V], T).
kp_tag(V, T) :- float(V), !, char_code(GS, 29), atomic_list_concat([GS, f, V], T).
kp_tag(V, T) :- kp_json_text(V, J), char_code(GS, 29), atomic_list_concat([GS, j, J], T).

kp_json_text(V, Text) :- with_output_to(string(Text), kp_json(V)).

%% kp_json(+Term): write Term as JSON (atoms and strings as strings, lists as
%% arrays, unbound as null, other compounds as {"functor": F, "args": [...]}).
kp_json(V) :- var(V), !, write(null).
kp_json(V) :- float(V), kp_special_float(V, Text), !, write(Text).  % Python's json reads these
kp_json(V) :- number(V), !, write(V).
kp_json(V) :- ( atom(V) ; string(V) ), !, atom_codes(V, Cs), kp_json_string(Cs).
kp_json(V) :- is_list(V), !, put_char('['), kp_json_items(V), put_char(']').
kp_json(V) :-
    V =.. [F|Args],
    write('{"functor":'), kp_json(F), write(',"args":'), kp_json(Args), put_char('}').

kp_special_float(V, 'NaN') :- \+ V =:= V.
kp_special_float(V, 'Infinity') :- V =:= inf.
kp_special_float(V, '-Infinity') :- V =:= -inf.

kp_json_items([]).
kp_json_items([X|Xs]) :- kp_json(X), ( Xs == [] -> true ; put_char(',') ), kp_json_items(Xs).

kp_json_string(Cs) :- put_char('"'), maplist(kp_json_char, Cs), put_char('"').
kp_json_char(34) :- !, write('\\"').
kp_json_char(92) :- !, write('\\\\').
kp_json_char(C) :- C < 32, !, format("\\u~|~`0t~16r~4+", [C]).
kp_json_char(C) :- put_char(C).

kp_json_rows(Rows) :- put_char('['), kp_json_rows_(Rows), put_char(']').
kp_json_rows_([]).
kp_json_rows_([R|Rs]) :-
    put_char('{'), kp_json_pairs(R), put_char('}'),
    ( Rs == [] -> true ; put_char(',') ),
    kp_json_rows_(Rs).
kp_json_pairs([]).
kp_json_pairs([N=V|Ps]) :-
    kp_json(N), put_char(':'), kp_json(V),
    ( Ps == [] -> true ; put_char(',') ),
    kp_json_pairs(Ps).

/* ---------------------------------------------------------------- updates */

%% kp_reserved(+M, +Head, -Why): a told predicate may not shadow a built-in, library or
%% project predicate (e.g. call/1, retract/1, halt/0, or a helper of the rules).
kp_reserved(_, Head, 'a library predicate') :- functor(Head, N, A), '$in_library'(N, A, _).
kp_reserved(_, Head, 'a built-in predicate') :- predicate_property(system:Head, defined).
kp_reserved(_, Head, 'a built-in predicate') :- predicate_property(Head, built_in).
kp_reserved(_, Head, 'a project predicate') :- predicate_property(user:Head, defined).
kp_reserved(_, Head, 'a world-model fact of the KB') :- functor(Head, N, A), kp_fact(N/A), \+ kp_told_fact(N/A).
kp_reserved(M, Head, 'a predicate of the rules') :-
    predicate_property(M:Head, implementation_module(M)), predicate_property(M:Head, defined),
    \+ predicate_property(M:Head, dynamic).

kp_told_fact(not_found/2).
kp_told_fact(unreachable_from/2).
kp_told_fact(has_role/2).

kp_op(M, Op, Out) :-
    catch(( kp_do(M, Op) -> Out = "" ; format(string(Out), "!update ~q failed", [Op]) ),
          E, kp_error_text(E, Out)).

kp_ops(M, Ops, Out) :-
    catch(( forall(member(Op, Ops), ( kp_do(M, Op) -> true ; throw(kp_failed(Op)) )), Out = "" ),
          E, ( E = kp_failed(Op) -> format(string(Out), "!update ~q failed", [Op]) ; kp_error_text(E, Out) )).

kp_do(M, new_module) :-
    forall(kp_fact(N/A), dynamic(M:N/A)),
    kp_install_rules(M).
kp_do(M, clear) :-
    forall(kp_fact(N/A), ( functor(H, N, A), retractall(M:H) )).
kp_do(M, declare(N, A)) :-
    functor(Head, N, A),
    (   kp_reserved(M, Head, Why) -> throw(kp_reserved(N/A, Why)) ; true ),
    dynamic(M:N/A).
kp_do(M, individual(Id, Class)) :-
    retractall(M:individual(Id, _)),
    assertz(M:individual(Id, Class)).
kp_do(M, isa(Pairs)) :-
    retractall(M:isa(_, _)),
    forall(member(C-S, Pairs), assertz(M:isa(C, S))).
kp_do(M, furniture(F, X, Y, Yaw, D, W, H, Levels)) :-
    C is cos(Yaw), S is sin(Yaw),
    retractall(M:furniture(F, _, _, _, _, _, _, _, _)),
    retractall(M:level(F, _, _)),
    retractall(M:level_band(_, F, _, _)),
    assertz(M:furniture(F, X, Y, Yaw, C, S, D, W, H)),
    forall(nth0(I, Levels, Z),
           ( kp_band(M, Z, B), assertz(M:level(F, I, Z)), assertz(M:level_band(B, F, I, Z)) )).
kp_do(M, pose(O, X, Y, Z, Yaw, SX, SY, SZ)) :-
    AC is abs(cos(Yaw)), AS is abs(sin(Yaw)),
    EX is (AC * SX + AS * SY) / 2, EY is (AS * SX + AC * SY) / 2,
    kp_band(M, Z - SZ / 2, Bottom), kp_band(M, Z + SZ / 2, Top),
    kp_do(M, forget(O)),
    assertz(M:pose(O, X, Y, Z, Yaw, SX, SY, SZ, EX, EY)),
    assertz(M:bottom_band(Bottom, O)),
    assertz(M:top_band(Top, O)),
    (   \+ M:held(O), M:support(O, F, _)
    ->  retractall(M:last_seen(O, _)), assertz(M:last_seen(O, F))
    ;   true
    ).
kp_do(M, forget(O)) :-
    retractall(M:pose(O, _, _, _, _, _, _, _, _, _)),
    retractall(M:bottom_band(_, O)),
    retractall(M:top_band(_, O)).
kp_do(M, remove(O, Declared)) :-       % O left the world (a customer took it): every fact naming it goes
    kp_do(M, forget(O)),
    forall(( ( kp_fact(N/A) ; member(N/A, Declared) ), A > 0, functor(H, N, A), M:H, once(( arg(_, H, X), X == O )) ),
           retract(M:H)),
    forall(( M:told(G), once(( arg(_, G, X), X == O )) ), retract(M:told(G))).
kp_do(M, stock(O, F)) :-
    retractall(M:stock(O, _)),
    assertz(M:stock(O, F)).
kp_do(M, item_size(O, SX, SY, SZ)) :-
    retractall(M:item_size(O, _, _, _)),
    assertz(M:item_size(O, SX, SY, SZ)).
kp_do(M, grasp(O, H)) :-
    retractall(M:grasped(O, _)),
    assertz(M:grasped(O, H)).
kp_do(M, release(O, H)) :-
    retractall(M:grasped(O, H)).
kp_do(M, hand(H, R)) :-
    retractall(M:hand(H, _)),
    assertz(M:hand(H, R)).
kp_do(M, hand_state(H, State, Opening)) :-
    retractall(M:hand_state(H, _, _)),
    assertz(M:hand_state(H, State, Opening)).
kp_do(M, robot_base(R, X, Y, Yaw)) :-
    retractall(M:robot_base(R, _, _, _)),
    assertz(M:robot_base(R, X, Y, Yaw)).
kp_do(M, tell_computed(G)) :-
    ( M:told(G) -> true ; assertz(M:told(G)) ).
kp_do(M, tell_fact(G)) :-
    ( M:G -> true ; assertz(M:G) ).
kp_do(M, retract_computed(G)) :-
    retractall(M:told(G)).
kp_do(M, retract_fact(G)) :-
    retractall(M:G).
