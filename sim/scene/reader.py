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

from core.errors import SceneError, shown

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


def check_node_graph(root: yaml.Node) -> None:
    """Refuse a composed document that nests deeper than ``MAX_DEPTH``, expands to more than
    ``MAX_NODES`` values (an alias counts with everything it stands for) or holds an alias
    inside its own anchor's value. Iterative, and each anchored node is sized once, so a
    "billion laughs" costs its file size, not its expansion."""
    size: dict[int, int] = {}  # id(node) -> values it stands for, itself included
    depth: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        children = _children(node)
        if children_done:
            open_nodes.discard(key)
            size[key] = 1 + sum(size[id(child)] for child in children)
            depth[key] = 1 + max((depth[id(child)] for child in children), default=0)
            if depth[key] > MAX_DEPTH:
                raise SceneError(f"nested deeper than {MAX_DEPTH} levels (line {node.start_mark.line + 1}); "
                                 f"expected a scene (lists and mappings a few levels deep)")
            if size[key] > MAX_NODES:
                raise SceneError(f"expands to more than {MAX_NODES:,} values (line {node.start_mark.line + 1}; "
                                 f"aliases count with everything they stand for); expected a smaller scene")
            continue
        if key in size:
            continue
        if key in open_nodes:
            raise SceneError(f"line {node.start_mark.line + 1}: an alias refers to a value that contains it; "
                             f"expected aliases to finished values only")
        open_nodes.add(key)
        stack.append((node, True))
        stack.extend((child, False) for child in children if id(child) not in size)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [part for pair in node.value for part in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


class _Checked:
    """The scene loader's own rules over PyYAML's composer and safe constructor: the node
    graph checked before anything is built (``check_node_graph``), no duplicate keys, no
    lone surrogates."""

    def get_single_data(self) -> Any:
        node = self.get_single_node()
        if node is None:
            return None
        check_node_graph(node)
        return self.construct_document(node)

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


class _FastSceneLoader(_Checked, yaml.CSafeLoader):
    """Scene loader: libyaml parses and composes (C), our checks, PyYAML's safe constructor."""


class _PureSceneLoader(_Checked, yaml.SafeLoader):
    """Scene loader: PyYAML's pure-Python parser (when libyaml is missing), the same rules."""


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
    except RecursionError:  # the pure composer recurses per level: very deep text ends here
        raise SceneError(f"nested deeper than {MAX_DEPTH} levels; expected a scene (lists and mappings a few "
                         f"levels deep)") from None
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
