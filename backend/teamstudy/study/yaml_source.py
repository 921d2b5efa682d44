"""Reading a study file's YAML safely, and finding the line of any place in it.

PyYAML alone is too forgiving for a file that decides what a server does:

- it keeps the last of two equal keys without a word, so a duplicate key is found here, on the
  composed node tree, and reported at the duplicate's own line;
- it expands aliases, so a few lines of anchors (the "billion laughs") become billions of nodes
  once pydantic copies them; the expansion is counted on the node tree, where an alias is one
  shared node, and a file whose aliases add more than :data:`MAX_ALIAS_NODES` nodes is refused
  before any data is built from it;
- a file that is not UTF-8, or nested too deeply for the parser, raises exceptions that are not
  ``YAMLError``; both become a problem with a line.

:func:`line_of` maps a pydantic location to a line: a mapping entry's line is its key's line (a
block mapping's value starts a line later), a list item's its own line, and a place that does not
exist (a missing key) the line of the deepest entry that does.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from teamstudy.study.problems import StudyError, StudyProblem, format_path

__all__ = ["MAX_ALIAS_NODES", "StudyYaml", "line_of", "read_study_yaml"]

#: How many YAML nodes aliases may add to a study file. Anchors and aliases are handy for repeating
#: a block (a condition's weights, a questionnaire); the shipped studies spell out fewer than 1,000
#: nodes in all, so 100,000 leaves room for any real use and stops an alias bomb at once.
MAX_ALIAS_NODES = 100_000

MERGE_TAG = "tag:yaml.org,2002:merge"


@dataclass(frozen=True)
class AliasUse:
    """Where an alias (``*name``) is used, and the node it stands for."""

    anchor: str
    line: int
    node: yaml.Node


class _AliasRecordingLoader(yaml.SafeLoader):
    """PyYAML's safe loader, remembering where each alias is used (the node tree only keeps the
    node an alias points at, not the alias's own place)."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.alias_uses: list[AliasUse] = []

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            node = super().compose_node(parent, index)
            assert node is not None
            self.alias_uses.append(AliasUse(str(event.anchor), event.start_mark.line + 1, node))
            return node
        return super().compose_node(parent, index)


@dataclass
class StudyYaml:
    """A study file read: its node tree (for lines), its data, and the problems reading found
    that do not stop validation (duplicate keys)."""

    node: yaml.Node
    data: dict[str, Any]
    problems: list[StudyProblem] = field(default_factory=list)


def read_study_yaml(path: Path) -> StudyYaml:
    """Read, check and parse one study file; raises StudyError when nothing more can be checked.

    The data are built from the node tree only after the alias check, so an alias bomb is never
    expanded.
    """
    name = str(path)

    def fail(line: int | None, message: str) -> StudyError:
        return StudyError([StudyProblem(name, line, "", message)])

    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise fail(None, f"cannot read: {exc.strerror}") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise fail(line, f"not UTF-8: byte 0x{raw[exc.start]:02x} at offset {exc.start} cannot be "
                         "decoded; save the file as UTF-8") from exc
    try:
        loader = _AliasRecordingLoader(text)  # the reader refuses control characters right away
    except yaml.YAMLError as exc:
        raise fail(_error_line(exc, text), f"not valid YAML: {exc}") from exc
    try:
        try:
            node = loader.get_single_node()
        except yaml.YAMLError as exc:
            raise fail(_error_line(exc, text), f"not valid YAML: {exc}") from exc
        except RecursionError as exc:
            raise fail(None, "not valid YAML: nested too deeply") from exc
        if node is None:
            raise fail(1, "a study file must be a YAML mapping (this one is empty)")
        alias_problem = _alias_problem(node, loader.alias_uses)
        if alias_problem is not None:
            line, message = alias_problem
            raise fail(line, message)
        problems = [StudyProblem(name, line, format_path(loc), message)
                    for line, loc, message in sorted(_scan(node), key=lambda found: found[0])]
        try:
            data = loader.construct_document(node)
        except yaml.YAMLError as exc:
            raise fail(_error_line(exc, text), f"not valid YAML: {exc}") from exc
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise fail(node.start_mark.line + 1, "a study file must be a YAML mapping")
    return StudyYaml(node, data, problems)


def _error_line(exc: yaml.YAMLError, text: str) -> int | None:
    mark = getattr(exc, "problem_mark", None)
    if mark is not None:
        return int(mark.line) + 1
    position = getattr(exc, "position", None)  # a ReaderError (a control character) has no mark
    return text.count("\n", 0, position) + 1 if isinstance(position, int) else None


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _alias_problem(root: yaml.Node, uses: Sequence[AliasUse]) -> tuple[int, str] | None:
    """A recursive alias, or aliases expanding the file by more than MAX_ALIAS_NODES nodes.

    Counts every node's expanded size once (an alias is the same node object as its anchor), so
    the count costs as much as the file is long, however far the aliases would expand it.
    """
    if not uses:
        return None
    sizes: dict[int, int] = {}
    visiting: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if children_done:
            visiting.discard(key)
            sizes[key] = 1 + sum(sizes[id(c)] for c in _children(node))
            continue
        if key in sizes:
            continue
        if key in visiting:
            use = next((u for u in uses if u.node is node), uses[0])
            return use.line, f"recursive alias: *{use.anchor} is used inside the node it names"
        visiting.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in reversed(_children(node)) if id(c) not in sizes)
    added = sizes[id(root)] - len(sizes)
    if added <= MAX_ALIAS_NODES:
        return None
    biggest = max(uses, key=lambda u: (sizes[id(u.node)], -u.line))
    return biggest.line, (
        f"aliases expand this file by {added:,} YAML nodes (*{biggest.anchor} alone stands for "
        f"{sizes[id(biggest.node)]:,}); at most {MAX_ALIAS_NODES:,} nodes may come from aliases"
    )


def _scan(root: yaml.Node) -> list[tuple[int, tuple[Any, ...], str]]:
    """Duplicate keys and NUL characters, as (line, location, message), each node looked at once."""
    found: list[tuple[int, tuple[Any, ...], str]] = []
    seen: set[int] = set()
    stack: list[tuple[yaml.Node, tuple[Any, ...]]] = [(root, ())]
    while stack:
        node, loc = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.ScalarNode):
            if "\x00" in node.value:
                # PostgreSQL stores no NUL in text: a goal name with one fails the first session.
                found.append((node.start_mark.line + 1, loc, "contains a NUL character (\\0)"))
        elif isinstance(node, yaml.MappingNode):
            first: dict[tuple[str, str], int] = {}
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode) and key.tag != MERGE_TAG:
                    here = key.start_mark.line + 1
                    ident = (key.tag, key.value)
                    if ident in first:
                        message = (f"duplicate key {key.value!r} (first at line {first[ident]}); "
                                   "YAML would keep only the last value")
                        found.append((here, (*loc, key.value), message))
                    first.setdefault(ident, here)
                name = key.value if isinstance(key, yaml.ScalarNode) else "?"
                stack.append((value, (*loc, name)))
                stack.append((key, (*loc, name)))
        elif isinstance(node, yaml.SequenceNode):
            stack.extend((item, (*loc, i)) for i, item in enumerate(node.value))
    return found


def line_of(root: yaml.Node, loc: Sequence[Any]) -> int:
    """The 1-based line of the place ``loc`` (a pydantic location) names in the file.

    A mapping entry is found at its key (the last of equal keys: the one YAML keeps); ``"[key]"``
    (pydantic's mark for an error in a dict key) stays at that key; a place that does not exist
    gives the line of the deepest entry that does, i.e. a missing key points at its parent.
    """
    node = root
    line = root.start_mark.line + 1
    for part in loc:
        if part == "[key]":
            break
        if isinstance(node, yaml.MappingNode):
            pairs = [(k, v) for k, v in node.value
                     if isinstance(k, yaml.ScalarNode) and k.value == str(part)]
            if not pairs:
                break
            key, node = pairs[-1]
            line = key.start_mark.line + 1
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int) and 0 <= part < len(node.value):
            node = node.value[part]
            line = node.start_mark.line + 1
        else:
            break
    return line
