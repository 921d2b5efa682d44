"""The study reference: every key of a study YAML file, generated from the pydantic schema.

Two outputs, one source. :func:`study_json_schema` is the JSON Schema of a study file
(``teamstudy schema --json``): StudyConfig's own, with ``task`` as one variant per registered task
(its ``params`` checked by the task's parameter model) and ``agent`` as one variant per registered
teammate, so that an editor's YAML language server checks a study as it is typed.
:func:`study_reference_markdown` renders that schema as ``docs/study-reference.md``
(``teamstudy schema --markdown``): each key's dotted path, type, default, bounds, description and
an example. A key whose value is one of several forms told apart by a tag (a pydantic
discriminated union, e.g. the typed questions by ``type``) has one section per form, as a task's
``params`` has one per task: ``questions[] (type: number)``, listing where such an item may be.

The tasks and teammates come from their registries (tasks/registry.py, agents/registry.py), never
by name: a new task's parameters are in the reference as soon as its registry line is.

Where the descriptions come from: a field's ``description=``, else its attribute docstring, else
the comment block right above the field in its class (``#:`` or ``#`` lines, the house's way of
documenting a field). Examples: the field's ``examples=``, else the first value a shipped study
(``studies/*.yaml``) gives the key, else one from the example studies of the tests.
"""

from __future__ import annotations

import ast
import copy
import inspect
import io
import json
import textwrap
import tokenize
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel
from pydantic.json_schema import GenerateJsonSchema, JsonSchemaValue, models_json_schema
from pydantic_core import core_schema

from teamstudy.agents.registry import AGENTS
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.registry import PLUGINS, params_model

__all__ = [
    "JSON_SCHEMA_ID", "REFERENCE_PATH", "SCHEMA_PATH", "KeyRow", "ReferenceError", "field_comments",
    "reference_rows", "study_json_schema", "study_reference_markdown",
]

#: Where the committed reference and JSON Schema live (tests/unit/study/test_reference.py keeps
#: them in step with the schema).
REFERENCE_PATH = REPO_ROOT / "docs" / "study-reference.md"
SCHEMA_PATH = REPO_ROOT / "docs" / "study-schema.json"
#: The schema's ``$id`` (a name, not a download location).
JSON_SCHEMA_ID = "https://teamstudy.invalid/study-schema.json"
#: The folders whose YAML files give the reference its examples, in order of preference.
EXAMPLE_DIRS = (REPO_ROOT / "studies", REPO_ROOT / "tests" / "unit" / "study" / "examples")
#: An example longer than this is cut (with an ellipsis): a cell of a table, not a listing.
MAX_EXAMPLE = 70
REGENERATE = "teamstudy schema --markdown --out docs/study-reference.md"


class ReferenceError(Exception):
    """The schema cannot be rendered (a construct the reference does not know how to show)."""


@cache
def field_comments(cls: type[BaseModel]) -> dict[str, str]:
    """The documentation written beside each field of ``cls`` (and of the models it extends).

    For every annotated class attribute: its attribute docstring (a string right below it), else
    the block of comment lines right above it, ``#:`` or ``#``, joined into one paragraph.

    Parameters
    ----------
    cls : a pydantic model class whose source is available.

    Returns
    -------
    {field name: text}; fields without either are absent.
    """
    found: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if not (isinstance(klass, type) and issubclass(klass, BaseModel)) or klass is BaseModel:
            continue
        try:
            source = textwrap.dedent(inspect.getsource(klass))
        except (OSError, TypeError):  # built at run time, or from a compiled module
            continue
        lines = source.splitlines()
        node = ast.parse(source).body[0]
        if not isinstance(node, ast.ClassDef):
            continue
        for k, stmt in enumerate(node.body):
            if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
                continue
            after = node.body[k + 1] if k + 1 < len(node.body) else None
            if (isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
                    and isinstance(after.value.value, str)):
                found[stmt.target.id] = " ".join(inspect.cleandoc(after.value.value).split())
                continue
            block: list[str] = []
            j = stmt.lineno - 2
            while j >= 0 and lines[j].strip().startswith("#"):
                block.insert(0, lines[j].strip().lstrip("#").lstrip(":").strip())
                j -= 1
            if not block and stmt.end_lineno is not None:  # a comment at the end of the line
                block = [_trailing_comment(lines[stmt.end_lineno - 1])]
            text = " ".join(" ".join(block).split())
            if text:
                found[stmt.target.id] = text
    return found


def _trailing_comment(line: str) -> str:
    """The comment ending a line of code (``name: str  # as the page says it``), or ""."""
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(line).readline))
    except (tokenize.TokenError, SyntaxError):
        return ""
    comment = next((t.string.lstrip("#").strip() for t in tokens if t.type == tokenize.COMMENT), "")
    return "" if comment.startswith(("type:", "noqa", "pragma")) else comment  # tools' comments


class _Described(GenerateJsonSchema):
    """Pydantic's JSON Schema generator, with each field's written documentation (field_comments)
    as its ``description`` when the field has no ``description=`` of its own."""

    def model_schema(self, schema: core_schema.ModelSchema) -> JsonSchemaValue:
        json_schema = super().model_schema(schema)
        comments = field_comments(schema["cls"])
        target = json_schema
        if "$ref" in json_schema and "properties" not in json_schema:
            target = self.definitions.get(json_schema["$ref"].split("/")[-1], json_schema)
        for name, prop in target.get("properties", {}).items():
            if "description" not in prop and name in comments:
                prop["description"] = comments[name]
        return json_schema


def _ref(name: str) -> dict[str, str]:
    return {"$ref": f"#/$defs/{name}"}


@cache
def _composed() -> dict[str, Any]:
    models: list[type[BaseModel]] = [StudyConfig]
    models += [params_model(task_id) for task_id in PLUGINS]
    models += [p.config_model for p in AGENTS.values()]
    refs, top = models_json_schema([(m, "validation") for m in models], schema_generator=_Described,
                                   ref_template="#/$defs/{model}")
    defs: dict[str, Any] = top["$defs"]

    def def_name(model: type[BaseModel]) -> str:
        return str(refs[(model, "validation")]["$ref"].split("/")[-1])

    study = def_name(StudyConfig)
    task = defs["TaskConfig"]
    variants = []
    for task_id in PLUGINS:
        variant = copy.deepcopy(task)
        variant["title"] = f"task: {task_id}"
        variant["properties"]["type"] = {"const": task_id, "description": task["properties"]["type"].get(
            "description", "the task (tasks/registry.py)")}
        variant["properties"]["params"] = {**_ref(def_name(params_model(task_id))),
                                           "description": f"the parameters of {task_id}"}
        variants.append(variant)
    defs["TaskConfig"] = {"title": "task", "description": task.get("description", ""), "anyOf": variants}
    agents = {"anyOf": [_ref(def_name(p.config_model)) for p in AGENTS.values()]}
    defs[study]["properties"]["agent"] = {**agents, "description": defs[study]["properties"]["agent"].get(
        "description", "")}
    condition = defs["Condition"]["properties"]
    condition["agent"] = {"anyOf": [*agents["anyOf"], {"type": "null"}], "default": None,
                          "description": condition["agent"].get("description", "")}
    defs.pop("AgentParams", None)  # the teammates' common base, replaced by their own models
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": JSON_SCHEMA_ID,
              **{k: v for k, v in defs.pop(study).items()}, "$defs": dict(sorted(defs.items()))}
    return schema


def study_json_schema() -> dict[str, Any]:
    """The JSON Schema of a study YAML file: StudyConfig, each registered task's parameters under
    ``task`` (one variant per ``task.type``), each registered teammate's section under ``agent``.

    Returns
    -------
    A fresh JSON-ready mapping (draft 2020-12).
    """
    return copy.deepcopy(_composed())


@dataclass(frozen=True)
class KeyRow:
    """One key of the reference: its dotted path (``conditions[].robot.name``; ``[]`` an item of
    a list, ``<key>`` any key of a mapping), type, default (``required`` or a JSON value; empty:
    none), bounds, description and example (JSON; empty: none found)."""

    path: str
    type: str
    default: str
    bounds: str
    description: str
    example: str


def _resolve(node: Mapping[str, Any], defs: Mapping[str, Any]) -> Mapping[str, Any]:
    while "$ref" in node:
        target = defs[node["$ref"].split("/")[-1]]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _without_null(node: Mapping[str, Any], defs: Mapping[str, Any]) -> tuple[Mapping[str, Any], bool]:
    """(the node, True) with ``null`` taken out of an ``anyOf`` of one other schema."""
    node = _resolve(node, defs)
    options = node.get("anyOf")
    if options:
        real = [o for o in options if o.get("type") != "null"]
        if len(real) == 1 and len(real) < len(options):
            rest = {k: v for k, v in node.items() if k != "anyOf"}
            return {**_resolve(real[0], defs), **rest}, True
    return node, False


def _type(node: Mapping[str, Any], defs: Mapping[str, Any]) -> str:
    node, nullable = _without_null(node, defs)
    suffix = " or null" if nullable else ""
    if "const" in node:
        return json.dumps(node["const"]) + suffix
    if "enum" in node:
        return "one of " + ", ".join(json.dumps(v) for v in node["enum"]) + suffix
    if "anyOf" in node:
        forms = [_resolve(o, defs) for o in node["anyOf"] if o.get("type") != "null"]
        if len(forms) > 1 and all("properties" in f for f in forms):  # a task's or a teammate's
            nullable = nullable or len(forms) < len(node["anyOf"])
            return (f"mapping (one of {len(forms)} forms, by `type`: see below)"
                    + (" or null" if nullable else ""))
        return " or ".join(_type(o, defs) for o in node["anyOf"]) + suffix
    if "oneOf" in node:  # a union told apart by a field (the typed questions, by `type`)
        tagged = _tagged(node)
        if tagged is not None:
            tag, variants = tagged
            names = [f"`{value}`" for value, _ in variants]
            listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
            return f"mapping (by `{tag}`: {listed}; see below)" + suffix
        return " or ".join(_type(o, defs) for o in node["oneOf"]) + suffix
    kind = node.get("type")
    if kind == "array":
        if "prefixItems" in node:
            return "[" + ", ".join(_type(o, defs) for o in node["prefixItems"]) + "]" + suffix
        return f"list of {_type(node.get('items', {}), defs)}" + suffix
    if kind == "object" or "properties" in node:
        if "properties" in node:
            return "mapping (keys below)" + suffix
        values = node.get("additionalProperties")
        if isinstance(values, Mapping) and values:
            return f"mapping of string to {_type(values, defs)}" + suffix
        return "mapping" + suffix
    if isinstance(kind, str):
        return kind + suffix
    if not node:
        return "any"
    raise ReferenceError(f"cannot show the type of {dict(node)}")


_BOUNDS = (("minimum", "≥ {}"), ("exclusiveMinimum", "> {}"), ("maximum", "≤ {}"),
           ("exclusiveMaximum", "< {}"), ("minLength", "length ≥ {}"), ("maxLength", "length ≤ {}"),
           ("minItems", "items ≥ {}"), ("maxItems", "items ≤ {}"), ("pattern", "pattern `{}`"))


def _bounds(node: Mapping[str, Any], defs: Mapping[str, Any]) -> str:
    node, _ = _without_null(node, defs)
    # A pair's length is its type ([integer, integer]), not a bound.
    skip = {"minItems", "maxItems"} if "prefixItems" in node else set()
    found = [form.format(node[key]) for key, form in _BOUNDS if key in node and key not in skip]
    items = node.get("items")
    if node.get("type") == "array" and isinstance(items, Mapping):
        inner = _bounds(items, defs)
        if inner:
            found.append(f"each: {inner}")
    return "; ".join(found)


def _object_of(node: Mapping[str, Any], defs: Mapping[str, Any]) -> tuple[Mapping[str, Any], str] | None:
    """(the object schema, the path suffix) whose keys a key's sub-rows list: the key's own
    object (``""``), its list's items (``"[]"``) or its mapping's values (``".<key>"``)."""
    node, _ = _without_null(node, defs)
    if "properties" in node:
        return node, ""
    if node.get("type") == "array" and isinstance(node.get("items"), Mapping):
        items, _ = _without_null(node["items"], defs)
        if "properties" in items:
            return items, "[]"
    values = node.get("additionalProperties")
    if isinstance(values, Mapping):
        values, _ = _without_null(values, defs)
        if "properties" in values:
            return values, ".<key>"
    return None


def _tagged(node: Mapping[str, Any]) -> tuple[str, list[tuple[str, str]]] | None:
    """(the tag, [(its value, the variant's definition)] in the union's order) of a ``oneOf``
    told apart by a discriminator whose every variant is a definition; None for any other node."""
    discriminator = node.get("discriminator") or {}
    tag, mapping = discriminator.get("propertyName"), discriminator.get("mapping") or {}
    options = node.get("oneOf") or []
    if not (tag and mapping and options and all("$ref" in o for o in options)):
        return None
    value_of = {ref: value for value, ref in mapping.items()}
    if any(o["$ref"] not in value_of for o in options):
        return None
    return str(tag), [(value_of[o["$ref"]], o["$ref"].split("/")[-1]) for o in options]


def _union_of(node: Mapping[str, Any],
              defs: Mapping[str, Any]) -> tuple[Mapping[str, Any], str] | None:
    """(the tagged union, the path suffix) of a key whose value is one (``""``), a list of
    (``"[]"``) or a mapping of (``".<key>"``) a union told apart by a tag (_tagged)."""
    node, _ = _without_null(node, defs)
    places = ((node, ""), (node.get("items"), "[]"), (node.get("additionalProperties"), ".<key>"))
    for inner, suffix in places:
        if suffix == "[]" and node.get("type") != "array":
            continue
        if isinstance(inner, Mapping) and _tagged(inner) is not None:
            return inner, suffix
    return None


@dataclass(frozen=True)
class _Variant:
    """One form of a tagged union, with a section of its own: ``questions`` (the key's last name)
    with ``type: single_choice``, the union's place in the key (``[]``: its list's items; ``""``:
    the key itself; ``.<key>``: its mapping's values), the form's definition, and every key where
    it may be given (``quiz.questions``, ``questionnaire.questions``, ...)."""

    name: str
    suffix: str
    tag: str
    value: str
    definition: str
    used_at: tuple[str, ...]

    @property
    def label(self) -> str:
        """The start of the section's paths: ``questions[]``."""
        return f"{self.name}{self.suffix}"

    @property
    def key(self) -> str:
        """The section's key among reference_rows' tables: ``questions[] (type: number)``."""
        return f"{self.label} ({self.tag}: {self.value})"


def _variants(sources: Iterable[tuple[str, Mapping[str, Any]]],
              defs: Mapping[str, Any]) -> list[_Variant]:
    """The forms of every tagged union among the keys ``sources`` (path, schema) and, in turn,
    among the keys of those forms: one per (label, tag, value). A label's forms come in the order
    of its union with the most forms (the typed questions': text first, though the quiz has none).

    Raises
    ------
    ReferenceError
        Two unions of one label give one tag value different definitions (one section could not
        show both).
    """
    found: dict[tuple[str, str, str], list[tuple[str, list[tuple[str, str]]]]] = {}
    seen: set[str] = set()
    todo = list(sources)
    while todo:
        path, node = todo.pop(0)
        union = _union_of(node, defs)
        if union is None:
            continue
        tag, forms = _tagged(union[0]) or ("", [])
        name = path.rsplit(".", 1)[-1]
        found.setdefault((name, union[1], tag), []).append((path, forms))
        for _, definition in forms:
            if definition not in seen:
                seen.add(definition)
                keys = _walk(defs[definition], defs, "", frozenset())
                todo += [(f"{name}{union[1]}.{p}", n) for p, n, _ in keys]
    variants = []
    for (name, suffix, tag), unions in found.items():
        order: list[str] = []
        for _, forms in sorted(unions, key=lambda u: -len(u[1])):
            order += [value for value, _ in forms if value not in order]
        for value in order:
            definitions = {d for _, forms in unions for v, d in forms if v == value}
            if len(definitions) > 1:
                raise ReferenceError(f"{name}{suffix} with {tag}: {value} is "
                                     f"{' and '.join(sorted(definitions))}")
            used_at = tuple(at for at, forms in unions if any(v == value for v, _ in forms))
            variants.append(_Variant(name, suffix, tag, value, definitions.pop(), used_at))
    return variants


def _variant_examples(variant: _Variant,
                      studies: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Each item with ``variant``'s tag that ``studies`` give where it may be, as a study of its
    own holding that item alone under ``variant.label`` (``{"questions": [item]}``): so that the
    section's paths find their examples, in the studies' order."""
    name = variant.name
    wrap = {"": lambda item: {name: item}, "[]": lambda item: {name: [item]},
            ".<key>": lambda item: {name: {"key": item}}}[variant.suffix]
    found = []
    for data in studies:
        for at in variant.used_at:
            for item in _example_values(data, at + variant.suffix):
                if isinstance(item, dict) and item.get(variant.tag) == variant.value:
                    found.append(wrap(item))
    return found


def _walk(node: Mapping[str, Any], defs: Mapping[str, Any], prefix: str,
          stop: frozenset[str]) -> Iterator[tuple[str, Mapping[str, Any], bool]]:
    """(dotted path, schema, required) of every key under ``node``, depth first in the schema's
    order; the keys named in ``stop`` are given but not entered (they have sections of their own)."""
    required = set(node.get("required", []))
    for name, prop in node.get("properties", {}).items():
        path = f"{prefix}{name}"
        yield path, prop, name in required
        inner = None if path in stop else _object_of(prop, defs)
        if inner is not None:
            yield from _walk(inner[0], defs, f"{path}{inner[1]}.", stop)


def _example_values(data: Any, path: str) -> Iterator[Any]:
    """The values ``data`` (a study file as read) gives the dotted ``path``."""
    parts = path.replace("[]", ".[]").split(".")

    def go(value: Any, rest: list[str]) -> Iterator[Any]:
        if not rest:
            yield value
            return
        head, tail = rest[0], rest[1:]
        if head == "[]":
            if isinstance(value, list):
                for item in value:
                    yield from go(item, tail)
        elif head == "<key>":
            if isinstance(value, dict):
                for item in value.values():
                    yield from go(item, tail)
        elif isinstance(value, dict) and head in value:
            yield from go(value[head], tail)

    yield from go(data, parts)


@cache
def _example_studies() -> tuple[dict[str, Any], ...]:
    found = []
    for folder in EXAMPLE_DIRS:
        for path in sorted(folder.glob("*.yaml")):
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
            if isinstance(data, dict):
                found.append(data)
    return tuple(found)


def _shown(value: Any) -> str:
    text = json.dumps(value, ensure_ascii=False, separators=(", ", ": "))
    return text if len(text) <= MAX_EXAMPLE else text[:MAX_EXAMPLE - 1] + "…"


def _example(path: str, node: Mapping[str, Any], studies: Iterable[Mapping[str, Any]]) -> str:
    if node.get("examples"):
        return _shown(node["examples"][0])
    for data in studies:
        for value in _example_values(data, path):
            return _shown(value)
    return ""


def _row(path: str, node: Mapping[str, Any], required: bool, defs: Mapping[str, Any],
         studies: Iterable[Mapping[str, Any]]) -> KeyRow:
    resolved, _ = _without_null(node, defs)
    if "default" in node:
        default = _shown(node["default"])
    else:
        default = "required" if required else ""
    leaf = _object_of(node, defs) is None
    return KeyRow(path, _type(node, defs), default, _bounds(node, defs),
                  str(node.get("description") or resolved.get("description") or ""),
                  _example(path, resolved, studies) if leaf else "")


def reference_rows() -> dict[str, list[KeyRow]]:
    """The reference's tables: ``study`` (every key of a study file but a task's parameters and a
    teammate's settings), then the keys of each form of a union told apart by a tag (e.g.
    ``questions[] (type: number)``: a typed question's keys, wherever such a question may be), then
    ``task.params`` of each registered task (``task: <id>``) and the ``agent`` section of each
    registered teammate (``agent: <type>``).

    Returns
    -------
    {section title: rows in the schema's order}.
    """
    schema = _composed()
    defs = schema["$defs"]
    studies = _example_studies()
    stop = frozenset({"task", "agent", "conditions[].agent"})
    tables: dict[str, list[KeyRow]] = {"study": []}
    for path, node, required in _walk(schema, defs, "", stop):
        tables["study"].append(_row(path, node, required, defs, studies))
        if path == "task":
            variant = defs["TaskConfig"]["anyOf"][0]
            for sub in ("type", "participant_knows_goal"):
                node = variant["properties"][sub]
                row = _row(f"task.{sub}", node, sub in variant.get("required", []), defs, studies)
                if sub == "type":
                    row = KeyRow(row.path, "one of " + ", ".join(json.dumps(t) for t in PLUGINS),
                                 "required", "", "the task (below: each task's `task.params`)",
                                 _example("task.type", {}, studies))
                tables["study"].append(row)
    sections: dict[str, list[KeyRow]] = {}
    for task_id in PLUGINS:
        node = _resolve(_ref(_params_def(task_id)), defs)
        mine = [s for s in studies if (s.get("task") or {}).get("type") == task_id]
        keys = _walk(node, defs, "task.params.", frozenset())
        sections[f"task: {task_id}"] = [_row(p, n, r, defs, mine) for p, n, r in keys]
    for agent_type, agent in AGENTS.items():
        node = _resolve(_ref(_agent_def(agent_type)), defs)
        mine = [s for s in studies if (s.get("agent") or {}).get("type", "tasc") == agent_type]
        keys = _walk(node, defs, "agent.", frozenset())
        sections[f"agent: {agent_type}"] = [_row(p, n, r, defs, mine) for p, n, r in keys]
    for variant in _union_variants():
        mine = _variant_examples(variant, studies)
        keys = _walk(defs[variant.definition], defs, f"{variant.label}.", frozenset())
        rows = [_row(p, n, r, defs, mine) for p, n, r in keys]
        tag = f"{variant.label}.{variant.tag}"  # first, as task.type is: it says which form this is
        tables[variant.key] = sorted(rows, key=lambda r: r.path != tag)  # stable: the rest in order
    return {**tables, **sections}


@cache
def _union_variants() -> tuple[_Variant, ...]:
    """The forms of the tagged unions of a study file (the typed questions), task parameters and
    teammates' sections, each with a section of the reference."""
    schema = _composed()
    defs = schema["$defs"]
    stop = frozenset({"task", "agent", "conditions[].agent"})
    sources = [(p, n) for p, n, _ in _walk(schema, defs, "", stop)]
    for task_id in PLUGINS:
        keys = _walk(defs[_params_def(task_id)], defs, "task.params.", frozenset())
        sources += [(p, n) for p, n, _ in keys]
    for agent_type in AGENTS:
        sources += [(p, n) for p, n, _ in _walk(defs[_agent_def(agent_type)], defs, "agent.",
                                                frozenset())]
    return tuple(_variants(sources, defs))


def _params_def(task_id: str) -> str:
    variant = next(v for v in _composed()["$defs"]["TaskConfig"]["anyOf"]
                   if v["properties"]["type"]["const"] == task_id)
    return str(variant["properties"]["params"]["$ref"].split("/")[-1])


def _agent_def(agent_type: str) -> str:
    options = _composed()["properties"]["agent"]["anyOf"]
    return str(options[list(AGENTS).index(agent_type)]["$ref"].split("/")[-1])


def _cell(text: str) -> str:
    # reStructuredText's ``code`` (the docstrings') as Markdown's `code`; a bar would end the cell.
    return text.replace("``", "`").replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    return f"`{text}`" if text else ""


INTRO = """\
# Study reference

Every key of a study YAML file (`studies/*.yaml`): its dotted path, type, default, bounds, what
it does, and an example (from a shipped study that uses it, or from the test suite's example
studies). Generated from the pydantic schema (`backend/teamstudy/study/schema.py`, each task's
parameter model and each teammate's model, through their registries): do not edit by hand, run

    {regenerate}

A test fails when this file and the schema disagree. `teamstudy validate STUDY.yaml` checks a
file against the same schema (and the rules across keys that a table cannot show: e.g. TASC's
weights sum to 1, a goal's cell lies inside the grid), reporting each problem at its line.

How to read a path: `conditions[].name` is the `name` of each item of the list `conditions`;
`<key>` stands for any key of a mapping. The typed questions (`questionnaire.questions`,
`post_test[].questions`, `quiz.questions`) have a section per `type`, whose paths begin
`questions[]`. A default `required` means the key must be given. Every
model is strict: an unknown key, a number where a string belongs or `10.7` for an integer is an
error, and numbers must be finite.

## Checking a study as you type

`teamstudy schema --json --out docs/study-schema.json` writes the JSON Schema of a study file
(committed as `docs/study-schema.json`, kept in step by the same test). With the YAML language
server (VS Code's YAML extension, or any editor that speaks LSP to `yaml-language-server`), put
this first line in a study file:

    # yaml-language-server: $schema=../docs/study-schema.json

or map every study at once in VS Code's `settings.json`:

    "yaml.schemas": {{"./docs/study-schema.json": "studies/*.yaml"}}

The editor then completes keys, shows these descriptions and marks a wrong key or value as you
type. The cross-key rules are only in `teamstudy validate`.

## Sections

{toc}
"""


def study_reference_markdown() -> str:
    """``docs/study-reference.md``: the reference's tables (reference_rows) as Markdown.

    Returns
    -------
    The document's text, ending with a newline; the same text for the same schema.
    """
    tables = reference_rows()
    titles = {"study": "The study file"}
    titles.update({k: f"`task.params` of `{k.split(': ')[1]}`" for k in tables if k.startswith("task: ")})
    titles.update({k: f"`agent` of type `{k.split(': ')[1]}`" for k in tables if k.startswith("agent: ")})
    variants = {v.key: v for v in _union_variants()}
    titles.update({k: f"`{v.label}` with `{v.tag}: {v.value}`" for k, v in variants.items()})
    toc = "\n".join(f"- [{titles[k]}](#{_anchor(titles[k])})" for k in tables)
    parts = [INTRO.format(regenerate=REGENERATE, toc=toc)]
    for key, rows in tables.items():
        parts.append(f"## {titles[key]}\n")
        if key.startswith("task: "):
            parts.append(f"`task: {{type: {key.split(': ')[1]}, params: {{...}}}}`: the keys of `params`.\n")
        elif key.startswith("agent: "):
            parts.append("The `agent:` section (and a condition's own `conditions[].agent`) of this "
                         "teammate.\n")
        elif key in variants:
            parts.append(_variant_intro(variants[key]) + "\n")
        parts.append("| key | type | default | bounds | description | example |")
        parts.append("| --- | --- | --- | --- | --- | --- |")
        for r in rows:
            default = r.default if r.default == "required" else _code(r.default)
            parts.append(f"| `{r.path}` | {_cell(r.type)} | {_cell(default)} | {_cell(r.bounds)} "
                         f"| {_cell(r.description)} | {_cell(_code(r.example))} |")
        parts.append("")
    return "\n".join(parts).rstrip("\n") + "\n"


def _variant_intro(variant: _Variant) -> str:
    """The paragraph above a union form's table: where it may be given, then its model's
    docstring."""
    places = [f"`{at}`" for at in variant.used_at]
    where = places[0] if len(places) == 1 else ", ".join(places[:-1]) + " or " + places[-1]
    what = {"[]": "An item of", "": "The value of",
            ".<key>": "A value of the mapping"}[variant.suffix]
    text = f"{what} {where} with `{variant.tag}: {variant.value}`: its keys."
    about = " ".join(str(_composed()["$defs"][variant.definition].get("description", "")).split())
    return f"{text} {about}".strip().replace("``", "`")


def _anchor(title: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation out, spaces to hyphens."""
    kept = "".join(ch for ch in title.lower() if ch.isalnum() or ch in " -_")
    return kept.replace(" ", "-")


def write_reference(markdown: Path | None = None, json_schema: Path | None = None) -> None:
    """Write the Markdown reference and/or the JSON Schema to the given paths."""
    if markdown is not None:
        markdown.write_text(study_reference_markdown(), encoding="utf-8")
    if json_schema is not None:
        json_schema.write_text(json.dumps(study_json_schema(), indent=2, ensure_ascii=False) + "\n",
                               encoding="utf-8")
