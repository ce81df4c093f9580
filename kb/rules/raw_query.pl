/*  raw_query.pl -- bounded queries and the sandbox of ask_raw (loaded once into user, after core.pl).

    kp_bounded/2 runs a goal under call_with_inference_limit/3 (counts work: the
    real budget) inside call_with_time_limit/2 (wall clock: only a safety net);
    exceeding either throws kp_limit(inferences, N) / kp_limit(seconds, S).

    kp_ask_text/5 reads a goal typed in a notebook and checks it before running:
      - the text holds exactly one term (nothing after the first full stop);
      - calls of the KB's own predicates (computed rules and told facts, the
        Known list from Python) are allowed without looking inside them;
      - control constructs and the usual all-solutions predicates are walked;
      - every other call must pass SWI-Prolog's library(sandbox) safe_goal/1,
        which refuses shell, file I/O, halt, consult, foreign calls, call/N of
        an unknown goal, cross-module calls, ...;
      - the names below that safe_goal accepts in some cases (assert into the
        current module, some flags, global variables) are refused anywhere in
        the goal, so ask_raw never changes the world model: updates go only
        through tell/retract.
    Output the goal writes (format/2) goes to a null stream. An answer binding a
    variable to a cyclic term (X = f(X)) is refused before it is written out.
*/

:- use_module(library(sandbox)).
:- use_module(library(time)).

/* ---------------------------------------------------------------- limits */

%% kp_bounded(+limits(Inferences, Seconds), :Goal): Goal once, within both budgets.
kp_bounded(limits(Inferences, Seconds), Goal) :-
    catch(call_with_time_limit(Seconds, kp_counted(Inferences, Goal)),
          Error, kp_time_error(Error, Seconds)).

kp_counted(Inferences, Goal) :-
    call_with_inference_limit(Goal, Inferences, Result),
    (   Result == inference_limit_exceeded
    ->  throw(kp_limit(inferences, Inferences))
    ;   true
    ).

kp_time_error(time_limit_exceeded, Seconds) :- !, throw(kp_limit(seconds, Seconds)).
kp_time_error(time_limit_exceeded(_), Seconds) :- !, throw(kp_limit(seconds, Seconds)).
kp_time_error(Error, _) :- throw(Error).

/* ----------------------------------------------------------------- ask_raw */

%% kp_ask_text(+M, s(+Text), +Known, +Limits, -Out): parse Text, check it, solve it, answer JSON rows.
kp_ask_text(M, s(Text), Known, Limits, Out) :-
    catch(kp_ask_text_(M, Text, Known, Limits, Out), E, kp_raw_error_text(E, Known, Out)).

kp_ask_text_(M, Text, Known, Limits, Out) :-
    kp_read_goal(Text, Goal, Bindings),
    kp_check_query(Goal, M, Known),
    exclude([Name=_]>>sub_atom(Name, 0, 1, _, '_'), Bindings, Named),
    kp_bounded(Limits, kp_silent(findall(Named, M:Goal, Rows))),
    kp_check_acyclic(Rows),
    with_output_to(string(Out), kp_json_rows(Rows)).

%% kp_check_acyclic(+Rows): throws kp_raw(cyclic(Name)) when an answer binds Name to a cyclic
%% term (X = f(X)): written out it never ends, so kp_json/1 would run until the stack is full.
kp_check_acyclic(Rows) :-
    (   member(Row, Rows), member(Name=Value, Row), \+ acyclic_term(Value)
    ->  throw(kp_raw(cyclic(Name)))
    ;   true
    ).

%% kp_silent(:Goal): what Goal writes to the current output goes to a null stream (kept nowhere).
kp_silent(Goal) :-
    setup_call_cleanup(open_null_stream(Null), with_output_to(Null, Goal), close(Null)).

%% kp_read_goal(+Text, -Goal, -Bindings): exactly one term; a final full stop is optional.
kp_read_goal(Text, Goal, Bindings) :-
    split_string(Text, "", " \t\r\n", [Trimmed]),
    (   sub_string(Trimmed, _, 1, 0, ".") -> Full = Trimmed ; string_concat(Trimmed, " .", Full) ),
    setup_call_cleanup(open_string(Full, In),
                       kp_read_one(In, Goal, Bindings),
                       close(In)).

kp_read_one(In, Goal, Bindings) :-
    read_term(In, Goal, [variable_names(Bindings), syntax_errors(error)]),
    (   Goal == end_of_file -> throw(kp_raw(empty)) ; true ),
    catch(read_term(In, Rest, [syntax_errors(error)]), error(syntax_error(_), _), Rest = garbage),
    (   Rest == end_of_file -> true ; throw(kp_raw(trailing)) ).

%% kp_check_query(+Goal, +M, +Known): throws unless Goal is safe to run in M.
kp_check_query(Goal, M, Known) :-
    (   sub_term(Sub, Goal), callable(Sub), functor(Sub, Name, Arity), kp_mutator(Name)
    ->  throw(kp_unsafe(Name/Arity))
    ;   kp_check(Goal, M, Known)
    ).

%% Names safe_goal/1 may accept (assert into the context module, some flags, global
%% variables): refused wherever they occur, even as a closure.
kp_mutator(assert).      kp_mutator(asserta).     kp_mutator(assertz).
kp_mutator(retract).     kp_mutator(retractall).  kp_mutator(abolish).
kp_mutator(b_setval).    kp_mutator(nb_setval).   kp_mutator(set_prolog_flag).
kp_mutator(create_prolog_flag).

kp_check(G, _, _) :- var(G), !, throw(kp_raw(variable_goal)).
kp_check(Q:G, _, _) :- !, ( callable(G) -> functor(G, N, A), PI = Q:N/A ; PI = Q:G ), throw(kp_qualified(PI)).
kp_check(G, M, K) :- kp_meta(G, Goals), !, forall(member(S, Goals), kp_check(S, M, K)).
kp_check(G, M, K) :-
    functor(G, N, A),
    (   memberchk(N/A, K) -> true
    ;   predicate_property(M:G, implementation_module(M)) -> throw(kp_unknown(N/A, K))
    ;   catch(safe_goal(M:G), E, throw(kp_sandbox(N/A, E)))
    ).

%% kp_meta(+Goal, -SubGoals): control constructs and all-solutions predicates walked here,
%% so the KB predicates inside them are recognised.
kp_meta((A, B), [A, B]).
kp_meta((A ; B), [A, B]).
kp_meta((A -> B), [A, B]).
kp_meta((A *-> B), [A, B]).
kp_meta(\+ A, [A]).
kp_meta(not(A), [A]).
kp_meta(call(A), [A]).
kp_meta(once(A), [A]).
kp_meta(ignore(A), [A]).
kp_meta(forall(A, B), [A, B]).
kp_meta(findall(_, A, _), [A]).
kp_meta(findall(_, A, _, _), [A]).
kp_meta(aggregate_all(_, A, _), [A]).
kp_meta(bagof(_, A, _), [G]) :- kp_strip_carets(A, G).
kp_meta(setof(_, A, _), [G]) :- kp_strip_carets(A, G).

kp_strip_carets(A, A) :- var(A), !.
kp_strip_carets(_^A, G) :- !, kp_strip_carets(A, G).
kp_strip_carets(A, A).

/* ----------------------------------------------------------------- errors */

kp_raw_error_text(E, Known, Out) :-
    (   kp_raw_message(E, Known, Text)
    ->  string_concat("!", Text, Out)
    ;   kp_error_text(E, Out)
    ).

kp_raw_message(kp_raw(empty), _, "the text holds no goal").
kp_raw_message(kp_raw(trailing), _,
               "text after the first full stop is not allowed (ask one goal; join goals with ',')").
kp_raw_message(kp_raw(cyclic(Name)), _, Text) :-
    format(string(Text), "the answer binds ~w to a cyclic term (like X = f(X)), which has no finite form to return", [Name]).
kp_raw_message(kp_raw(variable_goal), _, "a goal is a variable (call(G) with G unknown before running is not allowed)").
kp_raw_message(kp_unsafe(PI), _, Text) :- kp_unsafe_text(PI, Text).
kp_raw_message(kp_qualified(PI), _, Text) :-
    format(string(Text), "module-qualified goal (~q) is not allowed (unsafe)", [PI]).
kp_raw_message(kp_sandbox(PI, error(permission_error(call, sandboxed, G), _)), _, Text) :-
    kp_indicator(G, Inner),
    kp_unsafe_text(PI, Text0),
    (   Inner == PI -> Text = Text0 ; format(string(Text), "~w; it calls ~q", [Text0, Inner]) ).
kp_raw_message(kp_sandbox(_, error(existence_error(procedure, PI), _)), Known, Text) :-
    kp_error_text(kp_unknown(PI, Known), Out), sub_string(Out, 1, _, 0, Text).
kp_raw_message(kp_sandbox(PI, error(instantiation_error, _)), _, Text) :-
    format(string(Text), "~q is not allowed: the goal it calls is only known at run time (e.g. call(G), maplist(G, L))", [PI]).
kp_raw_message(kp_sandbox(_, E), Known, Text) :- kp_raw_message(E, Known, Text).
kp_raw_message(error(syntax_error(What), stream(_, _, _, Char)), _, Text) :-
    format(string(Text), "syntax error: ~w (at character ~w)", [What, Char]).

kp_unsafe_text(PI, Text) :-
    format(string(Text), "~q is not allowed (unsafe: only the KB predicates and side-effect-free builtins may be called)", [PI]).

kp_indicator(_:G, PI) :- nonvar(G), !, kp_indicator(G, PI).
kp_indicator(N/A, N/A) :- !.
kp_indicator(G, N/A) :- callable(G), !, functor(G, N, A).
kp_indicator(G, G).
