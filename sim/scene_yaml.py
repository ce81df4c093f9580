"""Reading a scene file safely: bounded size, depth and expansion, no duplicate keys.

A scene file is untrusted input. ``read_scene_yaml`` turns every way a file can be
hostile or broken (binary, not UTF-8, a directory, too large, nested 20,000 deep, an
anchor bomb, a key given twice) into one ``SceneError`` naming the file and what was
expected, and never hangs: the limits below count work (bytes, nesting, nodes), not
seconds. ``scene_message`` caps an error message built from many problems.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from kb.errors import SceneError, shown

#: a scene file larger than this is refused before it is parsed (bytes)
MAX_FILE_BYTES = 20_000_000
#: deepest nesting of lists/mappings (a scene needs about 6)
MAX_DEPTH = 64
#: most nodes (scalars, lists, mappings) a file may expand to, each alias counted with
#: everything it stands for: a 9-level "billion laughs" bomb is refused at once, while
#: anchors reused a few times stay allowed. A 10,000-item scene is about 250,000 nodes.
MAX_NODES = 1_000_000
#: an error message lists at most this many problems, each cut to ``MAX_PROBLEM_CHARS``
MAX_PROBLEMS = 20
MAX_PROBLEM_CHARS = 400


class _Bounded:
    """The scene loader's own rules, over PyYAML's composer and safe constructor: a depth
    limit, an expansion budget (aliases counted with what they expand to), no duplicate
    keys, no lone surrogates."""

    def _init_bounds(self) -> None:
        self._depth = 0
        self._expanded: dict[int, int] = {}  # id(node) -> nodes it stands for, itself included
        self._nodes = 0

    def compose_node(self, parent: Any, index: Any) -> yaml.Node:
        # self._nodes counts every node composed, an alias as the whole of what it stands for;
        # an anchored node remembers how many it stood for (the count across its composition)
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            node = yaml.composer.Composer.compose_node(self, parent, index)
            if id(node) not in self._expanded:  # its anchor is still being composed
                raise SceneError(f"line {event.start_mark.line + 1}: alias *{event.anchor[:40]} refers to a "
                                 f"value that contains it; expected aliases to finished values only")
            self._count(self._expanded[id(node)], event.start_mark)
            return node
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise SceneError(f"nested deeper than {MAX_DEPTH} levels (line {event.start_mark.line + 1}); "
                             f"expected a scene (lists and mappings a few levels deep)")
        before = self._nodes
        self._count(1, event.start_mark)
        try:
            node = yaml.composer.Composer.compose_node(self, parent, index)
        finally:
            self._depth -= 1
        if event.anchor is not None:
            self._expanded[id(node)] = self._nodes - before
        return node

    def _count(self, size: int, mark: yaml.Mark) -> None:
        self._nodes += size
        if self._nodes > MAX_NODES:
            self._refuse(mark)

    @staticmethod
    def _refuse(mark: yaml.Mark) -> None:
        raise SceneError(f"expands to more than {MAX_NODES:,} values (line {mark.line + 1}; aliases count "
                         f"with everything they stand for); expected a smaller scene")

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                if key in seen:
                    raise SceneError(f"line {key_node.start_mark.line + 1}: duplicate key {shown(key)} (first on "
                                     f"line {seen[key]}); expected each key once in a mapping")
                seen[key] = key_node.start_mark.line + 1
            except TypeError:  # unhashable: the constructor names it
                break
        return yaml.constructor.SafeConstructor.construct_mapping(self, node, deep=deep)

    def construct_yaml_str(self, node: yaml.ScalarNode) -> str:
        value = yaml.constructor.SafeConstructor.construct_yaml_str(self, node)
        try:
            value.encode("utf-8")
        except UnicodeEncodeError:
            raise SceneError(f"line {node.start_mark.line + 1}: {shown(value)} holds a lone surrogate; "
                             f"expected text that is valid Unicode") from None
        return value


class _FastSceneLoader(_Bounded, yaml.composer.Composer, yaml.cyaml.CParser, yaml.constructor.SafeConstructor,
                       yaml.resolver.Resolver):
    """Scene loader: libyaml's parser (about 10x faster), our bounded Python composer."""

    def __init__(self, stream: str):
        yaml.cyaml.CParser.__init__(self, stream)
        yaml.composer.Composer.__init__(self)
        yaml.constructor.SafeConstructor.__init__(self)
        yaml.resolver.Resolver.__init__(self)
        self._init_bounds()


class _PureSceneLoader(_Bounded, yaml.SafeLoader):
    """Scene loader: PyYAML's pure-Python parser (when libyaml is missing), our bounded composer."""

    def __init__(self, stream: str):
        yaml.SafeLoader.__init__(self, stream)
        self._init_bounds()


for _loader in (_FastSceneLoader, _PureSceneLoader):
    _loader.add_constructor("tag:yaml.org,2002:str", _loader.construct_yaml_str)
    _loader.yaml_implicit_resolvers = {
        key: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
        for key, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }
    _loader.add_implicit_resolver(
        "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))

_SceneLoader = _FastSceneLoader if getattr(yaml, "__with_libyaml__", False) else _PureSceneLoader


def parse_scene_yaml(text: str, *, pure: bool = False) -> Any:
    """Parse YAML text with the scene loader (raises ``SceneError`` or ``yaml.YAMLError``).

    ``pure``: use PyYAML's Python parser even where libyaml is installed (same rules).
    """
    loader = (_PureSceneLoader if pure else _SceneLoader)(text)
    try:
        return loader.get_single_data()
    finally:
        getattr(loader, "dispose", lambda: None)()


def read_scene_yaml(path: Path) -> Any:
    """The parsed contents of the scene file ``path``; every problem as ``SceneError``."""
    name = path.name or str(path)
    if path.is_dir():
        raise SceneError(f"scene {name}: {shown(str(path))} is a directory; expected a YAML file")
    try:
        with path.open("rb") as stream:
            raw = stream.read(MAX_FILE_BYTES + 1)
    except OSError as error:
        raise SceneError(f"scene {name}: cannot read {shown(str(path))}: {error.strerror or error}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise SceneError(f"scene {name}: the file is larger than {MAX_FILE_BYTES:,} bytes; expected a smaller scene")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SceneError(f"scene {name}: not UTF-8 text (byte {raw[error.start]:#04x} at offset {error.start}); "
                         f"expected a YAML text file") from None
    try:
        return parse_scene_yaml(text)
    except SceneError as error:
        raise SceneError(f"scene {name}: {error}") from None
    except RecursionError:  # a safety net: the depth limit should come first
        raise SceneError(f"scene {name}: nested too deep to read; expected at most {MAX_DEPTH} levels") from None
    except yaml.YAMLError as error:
        if "maximum nesting depth" in str(error):  # libyaml's own limit (1000) may come before ours
            mark = getattr(error, "problem_mark", None)
            where = f" (line {mark.line + 1})" if mark is not None else ""
            raise SceneError(f"scene {name}: nested deeper than {MAX_DEPTH} levels{where}; expected a scene "
                             f"(lists and mappings a few levels deep)") from None
        raise SceneError(scene_message(name, [f"not valid YAML: {error}"])) from None


def scene_message(source: str, problems: list[str]) -> str:
    """``scene <source>: p1; p2; ...``: at most ``MAX_PROBLEMS`` problems, each cut, so that no
    message grows beyond a few KB whatever the file holds."""
    lines = [p if len(p) <= MAX_PROBLEM_CHARS else f"{p[:MAX_PROBLEM_CHARS - 20]}... ({len(p)} chars)"
             for p in problems[:MAX_PROBLEMS]]
    more = f"; ... and {len(problems) - MAX_PROBLEMS} more problems" if len(problems) > MAX_PROBLEMS else ""
    source = source if len(source) <= 120 else f"{source[:100]}..."
    return f"scene {source}: " + "; ".join(lines) + more
