"""The one SWI-Prolog engine of the process, shared by every KnowledgeBase.

pyswip initialises a single global engine and its Python wrappers are not
thread-safe, so every call goes through ``PrologEngine.call`` under one process
lock; a thread that has no Prolog engine attached gets one on first use.

Terms are built through the foreign-language interface (``PL_put_*``,
``PL_cons_functor_v``), never by pasting text: an object id such as
``x'), halt, ('`` arrives in Prolog as one ordinary atom. Answers come back as one
string per call (rows joined by control characters, see ``rules/core.pl``), which
keeps the Python <-> Prolog marshalling to a couple of ctypes calls per query.

Each KnowledgeBase gets its own Prolog module (``kp_kb_<n>``) holding its facts;
the rule files are read once and compiled into each module, so the rules of a
module read only its own facts.
"""

from __future__ import annotations

import itertools
import json
import threading
from ctypes import POINTER, byref, c_char, c_char_p, c_double, c_int, c_int64, c_size_t, c_void_p, string_at
from dataclasses import dataclass
from typing import Any, Sequence

import pyswip  # noqa: F401  (importing pyswip initialises the engine)
from pyswip import core as _core

from core.errors import QueryError, shown
from core.paths import RULES_DIR

_lib = _core._lib

_term_t = c_size_t
_atom_t = c_size_t
_functor_t = c_size_t

def _bind(name: str, restype, *argtypes):
    """A typed handle on a SWI-Prolog C function (ctypes needs both to pass 64-bit terms)."""
    function = getattr(_lib, name)
    function.restype = restype
    if argtypes:
        function.argtypes = list(argtypes)
    return function


_new_term_refs = _bind("PL_new_term_refs", _term_t, c_int)
_put_chars = _bind("PL_put_chars", c_int, _term_t, c_int, c_size_t, c_char_p)
_put_float = _bind("PL_put_float", c_int, _term_t, c_double)
_put_int64 = _bind("PL_put_int64", c_int, _term_t, c_int64)
_chars_to_term = _bind("PL_chars_to_term", c_int, c_char_p, _term_t)
_put_variable = _bind("PL_put_variable", None, _term_t)
_put_nil = _bind("PL_put_nil", c_int, _term_t)
_put_term = _bind("PL_put_term", c_int, _term_t, _term_t)
_cons_list = _bind("PL_cons_list", c_int, _term_t, _term_t, _term_t)
_cons_functor_v = _bind("PL_cons_functor_v", c_int, _term_t, _functor_t, _term_t)
_new_atom = _bind("PL_new_atom", _atom_t, c_char_p)
_new_functor = _bind("PL_new_functor", _functor_t, _atom_t, c_int)
_predicate = _bind("PL_predicate", c_void_p, c_char_p, c_int, c_char_p)
_call_predicate = _bind("PL_call_predicate", c_int, c_void_p, c_int, c_void_p, _term_t)
_open_frame = _bind("PL_open_foreign_frame", c_size_t)
_discard_frame = _bind("PL_discard_foreign_frame", None, c_size_t)
_get_nchars = _bind("PL_get_nchars", c_int, _term_t, POINTER(c_size_t), POINTER(POINTER(c_char)), c_int)
_thread_self = _bind("PL_thread_self", c_int)
_thread_attach = _bind("PL_thread_attach_engine", c_int, c_void_p)
_thread_destroy = _bind("PL_thread_destroy_engine", c_int)

_ATOM = _core.PL_ATOM | _core.REP_UTF8
_GET_TEXT = _core.CVT_ATOM | _core.CVT_STRING | _core.REP_UTF8 | _core.BUF_DISCARDABLE
_CALL_FLAGS = _core.PL_Q_NODEBUG | _core.PL_Q_CATCH_EXCEPTION

# Separators of the answer encoding; ids containing them (or any C0 control
# character) are refused by the world model, so they never occur inside atoms.
ROW_SEP, VALUE_SEP, TAG = "\x1e", "\x1f", "\x1d"
RULE_FILES = ("spatial.pl", "hands.pl")  # copied into every KB module by core.pl
USER_FILES = ("core.pl", "raw_query.pl")  # consulted into user (the kp_* entry points)
_INT64_MIN, _INT64_MAX = -(2 ** 63), 2 ** 63 - 1


@dataclass(frozen=True)
class Var:
    """A query variable: ``Var("X")``. Names starting with ``_`` are not reported."""

    name: str


@dataclass(frozen=True)
class Compound:
    """A compound Prolog term ``name(args...)`` built from Python values."""

    name: str
    args: tuple


class _TermBuilder:
    """Puts Python values into fresh term references (one builder per call)."""

    def __init__(self, functors: dict):
        self.variables: dict[str, int] = {}
        self._functors = functors

    def put(self, ref: int, value: Any) -> None:
        if isinstance(value, Var):
            self._put_var(ref, value.name)
        elif isinstance(value, bool):
            self._put_atom(ref, "true" if value else "false")
        elif isinstance(value, str):
            self._put_atom(ref, value)
        elif isinstance(value, int):
            self._put_int(ref, value)
        elif isinstance(value, float):
            _put_float(ref, value)
        elif isinstance(value, Compound):
            self._put_compound(ref, value.name, value.args)
        elif isinstance(value, (list, tuple)):
            self._put_list(ref, value)
        elif hasattr(value, "__float__"):
            _put_float(ref, float(value))
        else:
            raise QueryError(f"Cannot pass {value!r} ({type(value).__name__}) to Prolog; expected str, number, list or Var")

    @staticmethod
    def _put_int(ref: int, value: int) -> None:
        """int64 directly; bigger integers as Prolog big integers (from their decimal text)."""
        if _INT64_MIN <= value <= _INT64_MAX:
            _put_int64(ref, value)
            return
        try:
            text = str(value).encode("ascii")
        except ValueError as error:  # more digits than Python converts (sys.get_int_max_str_digits)
            raise QueryError(f"Integer argument with {value.bit_length()} bits is too large: {error}") from None
        if not _chars_to_term(text, ref):
            raise QueryError(f"Integer argument {shown(value)} cannot be passed to Prolog")

    @staticmethod
    def _put_atom(ref: int, text: str) -> None:
        data = utf8(text, "atom")
        _put_chars(ref, _ATOM, len(data), data)

    def _put_var(self, ref: int, name: str) -> None:
        if name == "_":
            _put_variable(ref)
            return
        holder = self.variables.get(name)
        if holder is None:
            holder = _new_term_refs(1)
            _put_variable(holder)
            self.variables[name] = holder
        _put_term(ref, holder)

    def _put_list(self, ref: int, items: Sequence) -> None:
        _put_nil(ref)
        head = _new_term_refs(1)
        for item in reversed(items):
            self.put(head, item)
            _cons_list(ref, head, ref)

    def functor(self, name: str, arity: int) -> int:
        key = (name, arity)
        functor = self._functors.get(key)
        if functor is None:
            functor = _new_functor(_new_atom(utf8(name, "functor name")), arity)
            self._functors[key] = functor
        return functor

    def _put_compound(self, ref: int, name: str, args: Sequence) -> None:
        if not args:
            self._put_atom(ref, name)
            return
        arg_refs = _new_term_refs(len(args))
        for index, arg in enumerate(args):
            self.put(arg_refs + index, arg)
        _cons_functor_v(ref, self.functor(name, len(args)), arg_refs)


def utf8(text: str, what: str) -> bytes:
    """``text`` as UTF-8; a lone surrogate (``"\\udc80"``) is a QueryError naming the value."""
    try:
        return text.encode("utf-8")
    except UnicodeEncodeError:
        raise QueryError(f"{what} {shown(text)} is not valid Unicode text (lone surrogate)") from None


def decode_json(text: str) -> Any:
    """JSON from Prolog (``NaN``/``Infinity`` included); too deep a nesting is a QueryError."""
    try:
        return json.loads(text)
    except RecursionError:
        raise QueryError("The answer is nested too deeply to decode") from None
    except ValueError as error:
        raise QueryError(f"The answer could not be decoded: {error}") from None


def decode_value(text: str) -> Any:
    """One value of an answer row: atoms arrive as text, numbers and terms tagged."""
    if not text.startswith(TAG):
        return text
    kind, body = text[1], text[2:]
    if kind == "i":
        return int(body)
    if kind == "f":
        return float(body)
    return decode_json(body)


def decode_rows(text: str, names: Sequence[str]) -> list[dict]:
    """Turn ``count<RS>row<RS>row...`` into a list of {variable: value} dicts."""
    head, _, body = text.partition(ROW_SEP)
    count = int(head)
    if count == 0:
        return []
    if not names:
        return [{} for _ in range(count)]
    rows = body.split(ROW_SEP)
    if len(names) == 1:
        name = names[0]
        if TAG not in body:
            return [{name: row} for row in rows]
        return [{name: decode_value(row)} for row in rows]
    decoded = []
    for row in rows:
        values = row.split(VALUE_SEP)
        if TAG in row:
            values = [decode_value(value) for value in values]
        decoded.append(dict(zip(names, values)))
    return decoded


class PrologEngine:
    """Process-wide access to SWI-Prolog: rules loaded once, one lock, one module per KB."""

    _instance: "PrologEngine | None" = None
    _instance_lock = threading.Lock()

    def __init__(self):
        self.lock = threading.RLock()
        self._functors: dict = {}
        self._predicates: dict = {}
        self._module_ids = itertools.count(1)
        with self.lock:
            for name in USER_FILES:
                self._load_rules(str(RULES_DIR / name))
            for name in RULE_FILES:
                self._check(self._call_text("kp_load_rules", (str(RULES_DIR / name),)))

    def _load_rules(self, path: str) -> None:
        """consult/1 a rules file into user (before core.pl exists, so no kp_* helper)."""
        attached = self._attach_thread()
        frame = _open_frame()
        try:
            ref = _new_term_refs(1)
            _TermBuilder(self._functors).put(ref, path)
            if not _call_predicate(None, _CALL_FLAGS, self._pred("consult", 1), ref):
                raise QueryError(f"Could not load the rules file {path}")
        finally:
            _discard_frame(frame)
            if attached:
                _thread_destroy()

    @classmethod
    def get(cls) -> "PrologEngine":
        """The shared engine (rules consulted on first use)."""
        with cls._instance_lock:
            if cls._instance is None:
                cls._instance = PrologEngine()
            return cls._instance

    def new_module(self) -> str:
        """A fresh module with every fact predicate declared dynamic."""
        name = f"kp_kb_{next(self._module_ids)}"
        self.run(name, Compound("new_module", ()))
        return name

    def _attach_thread(self) -> bool:
        """Give this thread a Prolog engine if it has none; True if one was attached for this call
        (it is destroyed after the call, so short-lived threads leave no engine behind)."""
        if _thread_self() != -1:
            return False
        if _thread_attach(None) < 0:
            raise QueryError("Unable to attach a Prolog engine to this thread")
        return True

    def _pred(self, name: str, arity: int):
        key = (name, arity)
        predicate = self._predicates.get(key)
        if predicate is None:
            predicate = _predicate(name.encode(), arity, b"user")
            self._predicates[key] = predicate
        return predicate

    def _call_text(self, name: str, args: Sequence[Any]) -> str:
        """Call user:name(args..., Out) once; return Out's text. The lock is held by the caller."""
        attached = self._attach_thread()
        frame = _open_frame()
        try:
            builder = _TermBuilder(self._functors)
            refs = _new_term_refs(len(args) + 1)
            for index, arg in enumerate(args):
                builder.put(refs + index, arg)
            out = refs + len(args)
            if not _call_predicate(None, _CALL_FLAGS, self._pred(name, len(args) + 1), refs):
                raise QueryError(f"Prolog call {name}/{len(args) + 1} failed unexpectedly")
            length, pointer = c_size_t(), POINTER(c_char)()
            if not _get_nchars(out, byref(length), byref(pointer), _GET_TEXT):
                raise QueryError(f"Prolog call {name}/{len(args) + 1} returned no text")
            return string_at(pointer, length.value).decode("utf-8")
        finally:
            _discard_frame(frame)
            if attached:
                _thread_destroy()

    @staticmethod
    def _check(text: str, what: str = "Prolog error") -> str:
        if text.startswith("!"):
            raise QueryError(f"{what}: {text[1:]}")
        return text

    def run_user(self, name: str, *args: Any) -> str:
        """Call a helper predicate of core.pl directly (loading rules)."""
        with self.lock:
            return self._check(self._call_text(name, args))

    def run(self, module: str, op: Compound) -> str:
        """Apply one world-model update ``op`` (see ``kp_op/3`` in core.pl) to ``module``."""
        with self.lock:
            return self._check(self._call_text("kp_op", (module, op)))

    def run_many(self, module: str, ops: Sequence[Compound]) -> None:
        """Apply several updates in one Prolog call."""
        if ops:
            with self.lock:
                self._check(self._call_text("kp_ops", (module, list(ops))))

    def ask(self, module: str, name: str, args: Sequence[Any], limits: Compound) -> list[dict]:
        """Solve ``module:name(args...)`` within ``limits`` = ``limits(Inferences, Seconds)``;
        variables are ``Var`` objects in args."""
        names = _variable_names(args)
        template = Compound("v", tuple(Var(n) for n in names)) if names else "v"
        with self.lock:
            text = self._call_text("kp_ask", (module, Compound(name, tuple(args)), template, limits))
        return decode_rows(self._check(text, f"ask({name}/{len(args)})"), names)

    def ask_text(self, module: str, goal: str, known: Sequence[Compound], limits: Compound) -> list[dict]:
        """Parse, check (``kp_ask_text/5`` in rules/raw_query.pl) and solve a goal given as text."""
        with self.lock:
            text = self._call_text("kp_ask_text", (module, Compound("s", (goal,)), list(known), limits))
        return decode_json(self._check(text, "ask_raw"))


def _variable_names(args: Sequence[Any]) -> list[str]:
    """Named variables in order of first appearance (anonymous ones skipped)."""
    names: list[str] = []

    def visit(value: Any) -> None:
        if isinstance(value, Var):
            if not value.name.startswith("_") and value.name not in names:
                names.append(value.name)
        elif isinstance(value, (list, tuple)):
            for item in value:
                visit(item)
        elif isinstance(value, Compound):
            visit(value.args)

    visit(args)
    return names
