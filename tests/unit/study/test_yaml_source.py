"""Reading study YAML: lines of places, duplicate keys, the alias cap, files that are not UTF-8."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from teamstudy.study import yaml_source
from teamstudy.study.loader import StudyError
from teamstudy.study.yaml_source import line_of, read_study_yaml

TEXT = """\
# a comment
task:
  params:
    width: 3
    goals:
      - {name: A, cell: [1, 2]}
      -
        name: B
        cell: [0, 0]
    costs: {idle: -1}
conditions:
  - name: x
  - name: y
"""


def test_line_of_points_at_keys_items_and_parents() -> None:
    node = yaml.compose(TEXT)
    assert line_of(node, ()) == 2
    assert line_of(node, ("task",)) == 2  # the key's line, not its block mapping's (line 3)
    assert line_of(node, ("task", "params", "width")) == 4
    assert line_of(node, ("task", "params", "goals", 0)) == 6
    assert line_of(node, ("task", "params", "goals", 0, "cell", 1)) == 6
    assert line_of(node, ("task", "params", "goals", 1)) == 8  # an item in block style: its first key
    assert line_of(node, ("task", "params", "goals", 1, "cell")) == 9
    assert line_of(node, ("task", "params", "costs", "idle", "[key]")) == 10
    assert line_of(node, ("conditions", 1, "name")) == 13
    # A missing key or item: the deepest entry that exists.
    assert line_of(node, ("task", "params", "height")) == 3
    assert line_of(node, ("task", "params", "goals", 5)) == 5
    assert line_of(node, ("agent",)) == 2


def write(tmp_path: Path, text: str | bytes) -> Path:
    path = tmp_path / "s.yaml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def test_every_duplicate_key_is_reported_at_its_own_line(tmp_path: Path) -> None:
    source = read_study_yaml(write(tmp_path, "a: 1\nb: {x: 1, y: 2, x: 3}\na: 2\nc: [{k: 1, k: 2}]\n"))
    assert [(p.line, p.path, p.message) for p in source.problems] == [
        (2, "b.x", "duplicate key 'x' (first at line 2); YAML would keep only the last value"),
        (3, "a", "duplicate key 'a' (first at line 1); YAML would keep only the last value"),
        (4, "c[0].k", "duplicate key 'k' (first at line 4); YAML would keep only the last value"),
    ]
    assert source.data == {"a": 2, "b": {"x": 3, "y": 2}, "c": [{"k": 2}]}  # what YAML keeps


def test_a_merge_key_is_not_a_duplicate(tmp_path: Path) -> None:
    source = read_study_yaml(write(tmp_path, "base: &b {x: 1, y: 2}\nuse: {<<: *b, x: 5}\n"))
    assert source.problems == []
    assert source.data["use"] == {"x": 5, "y": 2}


def test_aliases_are_capped_before_any_data_is_built(tmp_path: Path, monkeypatch) -> None:
    text = "a: &a [1, 2, 3, 4]\nb: &b [*a, *a, *a]\nc: [*b, *b]\n"
    # Spelt out: the root, 3 keys, a's list and its 4 items, b's list, c's list = 11 nodes.
    # Expanded: a 5, b 1 + 3 x 5 = 16, c 1 + 2 x 16 = 33; the root 1 + 3 + 5 + 16 + 33 = 58,
    # so the aliases add 47 nodes.
    monkeypatch.setattr(yaml_source, "MAX_ALIAS_NODES", 47)
    assert read_study_yaml(write(tmp_path, text)).data["c"] == [[[1, 2, 3, 4]] * 3] * 2
    monkeypatch.setattr(yaml_source, "MAX_ALIAS_NODES", 46)

    def never(*_args: object) -> None:
        raise AssertionError("the data of an alias bomb must not be built")

    monkeypatch.setattr(yaml_source._AliasRecordingLoader, "construct_document", never)
    with pytest.raises(StudyError) as exc:
        read_study_yaml(write(tmp_path, text))
    assert [(p.line, p.message) for p in exc.value.problems] == [
        (3, ("aliases expand this file by 47 YAML nodes (*b alone stands for 16); at most 46 nodes "
             "may come from aliases")),
    ]


def test_a_recursive_alias_is_reported(tmp_path: Path) -> None:
    with pytest.raises(StudyError, match=r"s.yaml:2 recursive alias: \*x is used inside the node it names"):
        read_study_yaml(write(tmp_path, "a: 1\nb: &x [1, *x]\n"))


def test_a_file_that_is_not_utf8_is_a_problem_with_a_line(tmp_path: Path) -> None:
    with pytest.raises(StudyError) as exc:
        read_study_yaml(write(tmp_path, "id: x\ntitle: Caf\xe9\n".encode("latin-1")))
    assert [(p.line, p.message) for p in exc.value.problems] == [
        (2, "not UTF-8: byte 0xe9 at offset 16 cannot be decoded; save the file as UTF-8"),
    ]


def test_a_control_character_is_a_yaml_problem_with_a_line(tmp_path: Path) -> None:
    with pytest.raises(StudyError) as exc:
        read_study_yaml(write(tmp_path, "id: x\ntitle: a\x07b\n"))
    [problem] = exc.value.problems
    assert problem.line == 2 and problem.message.startswith("not valid YAML: unacceptable character #x0007")
