"""Parse a scenario YAML file once into a typed, SI-unit specification per variant.

Parsing only: nothing is built or opened here (that is `cosim.assemble`). Every problem found is
collected and reported together, each naming the file and its YAML key (`ScenarioError.problems`);
the CLI prints one line per problem and exits with code 2.
"""

from __future__ import annotations

from collections.abc import Hashable
import copy
import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..errors import ScenarioError
from .schema import SAFE_NAME, ScenarioSpec


@dataclass(frozen=True)
class VariantSpec:
    """One variant of a scenario: its name, its validated spec (SI) and the folder relative paths
    in it are resolved against."""

    name: str
    spec: ScenarioSpec
    base_dir: Path


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario file: the base spec, its variants, and where it came from."""

    name: str
    path: Path
    sha256: str
    spec: ScenarioSpec
    variants: list[VariantSpec]
    raw: dict[str, Any]
    #: the SSP package (cosim export-ssp) the scenario was read from, extracted to `path`; None for a YAML file
    package: Path | None = None

    @property
    def label(self) -> str:
        """The file as its messages and records name it: the package for a scenario read from one (its
        extracted copy is a temporary file)."""
        return f"{self.package} (its cosim scenario)" if self.package is not None else str(self.path)

    @property
    def base_raw(self) -> dict[str, Any]:
        """The scenario's own keys without variants and the sweep/tune/published sections."""
        return {k: v for k, v in self.raw.items() if k not in ("variants", "sweep", "tune", "published")}

    def variant_overrides(self) -> dict[str, dict[str, Any]]:
        return {str(k): (v or {}) for k, v in (self.raw.get("variants") or {"base": {}}).items()}


def deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Recursively apply `overrides` onto a copy of `base`; a None value replaces the whole key."""
    merged = copy.deepcopy(base)
    merge_into(merged, overrides)
    return merged


def merge_into(tree: dict[str, Any], overrides: dict[str, Any]) -> None:
    """Recursively apply `overrides` onto `tree` itself (a tree of its own: deep_merge's copy); a None value
    replaces the whole key; the values put in are copies."""
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(tree.get(key), dict):
            merge_into(tree[key], value)
        else:
            tree[key] = copy.deepcopy(value)


def removed_section(tree: dict[str, Any], key: str, into: bool = False) -> str | None:
    """The section on the way to the dotted scenario key `key` that the variant tree `tree` (base and
    variant merged, before any other override) sets to null, as a dotted key: `spring` for
    `spring.stiffness` or `spring.preload` under `spring: null`, `mechanism.layout.unit.spring` for a
    multi-slider unit's. None when `key` applies to the variant. With `into`, `key` itself is a section
    the caller writes a mapping into (`spring={}`), so it counts as one on the way.

    This is the one rule of every path that sets keys on a variant (a sweep's grid, a tune's parameter, a
    calibration's parameters and measured columns, a design's spring, the API's keyword overrides): a
    variant that removes a section keeps it removed, so a key inside it does not apply (it is never
    merged in to add the section back). A section the tree does not mention is not removed (the schema
    fills its defaults, or the key adds it); a path through a value (drive.speed.x) is left to the
    schema, which refuses it."""
    node: Any = tree
    parts = key.split(".")
    for depth, part in enumerate(parts if into else parts[:-1]):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
        if node is None:
            return ".".join(parts[:depth + 1])
    return None


def removed_message(key: str, section: str) -> str:
    """The one wording of a key that does not apply to a variant (removed_section found `section`); the
    caller names the variant."""
    return f"{key} does not apply: the variant removes the {section} section ({section}: null)"


def leaf_keys(overrides: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """The dotted keys a nested override tree sets, with their values ({'spring': {'stiffness': 1}} ->
    [('spring.stiffness', 1)]); a non-empty mapping is walked into, any other value (an empty mapping,
    null) is a leaf."""
    keys: list[tuple[str, Any]] = []
    for key, value in overrides.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            keys += leaf_keys(value, dotted + ".")
        else:
            keys.append((dotted, value))
    return keys


#: a validator's message that starts with this names the key below the validated one ("@units.c2: ...")
SUBKEY = "@"
#: the names pydantic gives the members of a union in an error location
_TYPE_TAGS = {"str", "float", "int", "bool", "dict", "list", "none"}
_TYPE_TAG_PREFIXES = ("list[", "dict[", "union[", "tuple[", "constrained-", "json-or-python[")


def _location(raw: Any, loc: tuple[Any, ...]) -> str:
    """Dotted YAML key of a pydantic error location, without the union tags pydantic inserts."""
    parts: list[str] = []
    node = raw
    for item in loc:
        if isinstance(node, dict) and item not in node and node.get("type") == item:
            continue  # discriminated-union tag
        if isinstance(item, int):
            parts[-1:] = [f"{parts[-1]}[{item}]"] if parts else [f"[{item}]"]
            node = node[item] if isinstance(node, (list, tuple)) and item < len(node) else None
            continue
        if item in ("single", "multi-slider") and isinstance(node, dict) and item not in node and parts == ["mechanism"]:
            continue  # the tag of the mechanism union (a single mechanism or a multi-slider machine)
        if item in ("function-after", "function-before") or str(item).startswith(("function-", "literal[")):
            continue
        if isinstance(item, str) and (item in _TYPE_TAGS or item.startswith(_TYPE_TAG_PREFIXES)) and not (
                isinstance(node, dict) and item in node):
            continue  # a union member pydantic tried (str, float, list[...]), not a YAML key
        parts.append(str(item))
        node = node.get(item) if isinstance(node, dict) else None
    return ".".join(parts) or "(top level)"


def _messages(error: ValidationError, raw: Any, prefix: str) -> list[str]:
    problems = []
    for e in error.errors():
        key = _location(raw, tuple(e["loc"]))
        msg = e["msg"].removeprefix("Value error, ")
        if msg.startswith(SUBKEY):  # a validator naming the key below its own: "@sub.key: message"
            sub, _, msg = msg[len(SUBKEY):].partition(": ")
            key = f"{key}.{sub}" if key != "(top level)" else sub
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing":
            msg = "required key is missing"
        elif e["type"] == "union_tag_invalid":
            msg = f"unknown type {e.get('input', {}).get('type')!r}; expected one of {e['ctx']['expected_tags']}"
        elif e["type"] == "literal_error":
            msg = f"expected {e['ctx']['expected']}, got {e.get('input')!r}"
        if e["type"] != "missing" and key != "(top level)" and "input" in e and e["type"] in ("model_type", "dict_type"):
            msg = f"expected a mapping, got {e['input']!r}"
        problems.append((key, f"{prefix}{key}: {msg}"))
    # one line per key: a union's members each fail (a string, a number, a list), and an element of a list
    # that fails is the list's problem; the first message names what was expected
    first: dict[str, str] = {}
    for key, line in problems:
        section = key.split("[", 1)[0]
        first.setdefault(section, line)
    return list(first.values())


def parse_variant(merged: dict[str, Any]) -> tuple[ScenarioSpec | None, list[str]]:
    """Validate one merged variant tree; returns its spec (or None) and its problems (unprefixed keys)."""
    try:
        return ScenarioSpec.model_validate(merged), []
    except ValidationError as exc:
        return None, _messages(exc, merged, "")


#: a scenario file larger than this is refused before it is read (the committed ones are ~2 KB)
MAX_SCENARIO_BYTES = 1_000_000


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml's parser when built with it
    """PyYAML's safe loader, refusing a mapping that repeats a key (YAML says keys are unique; PyYAML
    would silently keep the last one)."""


def _unique_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, deep: bool = False):
    seen: dict = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, Hashable):
            raise yaml.constructor.ConstructorError(
                None, None, f"a {type(key).__name__} as a key (keys are names)", key_node.start_mark)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first on line {seen[key] + 1})", key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def read_yaml(path: Path) -> tuple[str, dict[str, Any]]:
    """The text of a scenario file and its top-level mapping; ScenarioError naming the file otherwise."""
    try:
        if not path.is_file():
            what = "no such file" if not path.exists() else "not a regular file"
            raise ScenarioError([f"{path}: cannot read the scenario file ({what})"])
        size = path.stat().st_size
        if size > MAX_SCENARIO_BYTES:
            raise ScenarioError([f"{path}: the scenario file has {size} bytes; at most {MAX_SCENARIO_BYTES} are read"])
        data = path.read_bytes()
    except OSError as exc:
        raise ScenarioError([f"{path}: cannot read the scenario file ({exc.strerror or exc})"]) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError([f"{path}: the scenario file is not UTF-8 text (byte {exc.start})"]) from None
    try:
        loader = _UniqueKeyLoader(text)
        try:
            node = loader.get_single_node()
            raw = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark else ""
        raise ScenarioError([f"{path}:{line}: not valid YAML ({getattr(exc, 'problem', exc)})"]) from None
    if not isinstance(raw, dict):
        raise ScenarioError([f"{path}: (top level): expected a mapping of scenario keys"])
    key = _oversized(raw, MAX_VALUES)
    if key is not None:
        raise ScenarioError([f"{path}: {key}: the scenario expands to more than {MAX_VALUES} values (YAML anchors "
                             "and aliases repeating each other?); a scenario is a few hundred"])
    _keep_printed_rounding(node, raw)
    return text, raw


def _keep_printed_rounding(node, raw: dict[str, Any]) -> None:
    """A published number written as a plain YAML float with trailing zeros (62.50, 6.20) becomes the float
    62.5 and would be read as printed to one decimal: its `rounding` (half a unit of the last printed digit)
    is set here from the text as written, where the entry does not give its own."""
    from .schema import printed_half_unit
    published = next((v for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == "published"), None)
    if not isinstance(published, yaml.MappingNode) or not isinstance(raw.get("published"), dict):
        return
    for variant_key, values in published.value:
        if not (isinstance(variant_key, yaml.ScalarNode) and isinstance(values, yaml.MappingNode)):
            continue  # a key that is no plain name, or no mapping of values: the schema names it
        entries = raw["published"].get(variant_key.value)
        if not isinstance(entries, dict):
            continue
        for metric_key, entry in values.value:
            if not isinstance(metric_key, yaml.ScalarNode):
                continue
            metric = metric_key.value
            written = entry
            if isinstance(entry, yaml.MappingNode):
                written = next((v for k, v in entry.value if isinstance(k, yaml.ScalarNode) and k.value == "value"), None)
            if not (isinstance(written, yaml.ScalarNode) and written.tag == "tag:yaml.org,2002:float"):
                continue
            value = entries.get(metric)
            if isinstance(value, float):
                entries[metric] = {"value": value, "rounding": printed_half_unit(written.value)}
            elif isinstance(value, dict) and value.get("rounding") is None:
                entries[metric] = {**value, "rounding": printed_half_unit(written.value)}


#: the most values (mapping entries and list items, counted through YAML aliases) a scenario may expand to
MAX_VALUES = 100_000


def _oversized(raw: dict, limit: int) -> str | None:
    """The top-level key under which the scenario passes `limit` values when its aliases are expanded
    (an anchor bomb makes billions of a few lines), or None; stops counting at the limit."""
    count = 0
    for top, value in raw.items():
        stack = [value]
        while stack:
            node = stack.pop()
            count += 1
            if count > limit:
                return str(top)
            if isinstance(node, dict):
                stack.extend(node.values())
            elif isinstance(node, list):
                stack.extend(node)
    return None


def load_scenario(path: str | Path, package: Path | None = None) -> Scenario:
    """Parse and validate a scenario file into its variants; raises ScenarioError listing all problems.
    `package`: the SSP package the file was extracted from (the problems name it).

    A problem the base file already has is reported once, under its own key."""
    path = Path(path)
    where = f"{package} (its cosim scenario): " if package is not None else f"{path}: "
    text, raw = read_yaml(path)
    made = raw.get("scenario_file", raw.get("ssp_file")) if "timeseries_sha256" in raw else None
    if made is not None or not any(key in raw for key in ("name", "mechanism", "drive")):
        what = (f"a run's summary.json (of {made})" if made is not None else "empty" if not raw else
                f"{len(raw)} top-level keys, none of them")  # not one line per key of another file, nor its text
        raise ScenarioError([f"{where}(top level): not a cosim scenario (its required keys are name, mechanism "
                             f"and drive): {what}"])
    base, problems = parse_variant(raw)
    if base is None:
        raise ScenarioError([where + m for m in problems])
    base_raw = {k: v for k, v in raw.items() if k != "variants"}
    _, base_problems = parse_variant(base_raw)
    problems = [where + m for m in base_problems]
    variants: list[VariantSpec] = []
    for name, overrides in (raw.get("variants") or {"base": {}}).items():
        prefix = f"variants.{name}." if raw.get("variants") else ""
        if not isinstance(name, str) or not SAFE_NAME.fullmatch(name):
            problems.append(f"{where}variants.{name!r}: a variant name is letters, digits and '_', '-', '.', '+' "
                            "(it names files and CSV rows), starting with a letter or digit")
            continue
        if overrides is not None and not isinstance(overrides, dict):
            problems.append(f"{where}variants.{name}: expected a mapping of overrides, got {overrides!r}")
            continue
        spec, found = parse_variant(deep_merge(base_raw, overrides or {}))
        problems += [where + prefix + m for m in found if m not in base_problems]
        if spec is not None:
            variants.append(VariantSpec(str(name), spec, path.parent))
    if not problems:  # a key that cannot act in the variants it is in (cosim.scenario.conditional)
        from .conditional import idle_key_problems
        given = {v.name: (raw.get("variants") or {}).get(v.name) or {} for v in variants}
        problems += [where + m for m in idle_key_problems(given, {v.name: v.spec for v in variants})]
    if problems:
        raise ScenarioError(list(dict.fromkeys(problems)))
    return Scenario(base.name, path, hashlib.sha256(text.encode()).hexdigest(), base, variants, raw, package)


__all__ = ["ScenarioError", "Scenario", "VariantSpec", "load_scenario", "parse_variant", "deep_merge", "read_yaml",
           "removed_section", "removed_message", "leaf_keys"]
