"""YAML config files validated against pydantic schemas, with errors that name file, line and field.

A config error reads ``swimmer.yaml:42: segments.torso.mass_fraction: Input should be greater
than 0 (got -0.1)``. Schemas are pydantic models; checks across fields (a parent that must name
a segment, a range whose ends must be ordered) live in a model's ``check()`` method, which raises
:class:`Invalid` with the path of the offending value inside the file.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import pydantic
import yaml

from common.errors import ConfigError
from common.files import read_text

Loc = tuple[str | int, ...]
M = TypeVar("M", bound=pydantic.BaseModel)


class Strict(pydantic.BaseModel):
    """Base of config schemas: unknown fields are errors, values are immutable and finite."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Invalid(ValueError):
    """A value that fails a check, at ``loc`` (keys and indices from the file's root)."""

    def __init__(self, loc: Iterable[str | int], message: str):
        self.loc: Loc = tuple(loc)
        self.message = message
        super().__init__(f"{_dotted(self.loc)}: {message}" if self.loc else message)


@dataclass(frozen=True)
class Source:
    """Where a config came from, and the line of each key and list item in it."""

    name: str
    lines: Mapping[Loc, int] = field(default_factory=dict)

    def line_of(self, loc: Loc) -> int | None:
        """Line (1-based) of the deepest prefix of ``loc`` found in the file."""
        for n in range(len(loc), -1, -1):
            line = self.lines.get(tuple(loc[:n]))
            if line is not None:
                return line
        return None

    def error(self, loc: Loc, message: str) -> ConfigError:
        line = self.line_of(loc)
        where = f"{self.name}:{line}" if line is not None else self.name
        what = f"{_dotted(loc)}: " if loc else ""
        return ConfigError(f"{where}: {what}{message}")


def _dotted(loc: Loc) -> str:
    return ".".join(str(p) for p in loc)


def read_yaml(path: Path) -> tuple[Any, Source]:
    """Parse a YAML file; return its data and a :class:`Source` mapping paths to lines."""
    path = Path(path)
    text = read_text(path, "config file", ConfigError)
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        data = loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line = f":{mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{path}{line}: invalid YAML: {e.problem or e.context}") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: invalid YAML: {e}") from None
    finally:
        loader.dispose()
    lines: dict[Loc, int] = {}
    if node is not None:
        _index_lines(node, (), lines, path)
    return data, Source(str(path), lines)


def _index_lines(node: yaml.Node, loc: Loc, out: dict[Loc, int], path: Path) -> None:
    out.setdefault(loc, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            k = key.value if isinstance(key, yaml.ScalarNode) else str(key.value)
            if (*loc, k) in out:  # YAML would silently keep the last one
                where = f"{path}:{key.start_mark.line + 1}"
                raise ConfigError(f"{where}: {_dotted((*loc, k))}: duplicate key (first on line "
                                  f"{out[(*loc, k)]})")
            out[(*loc, k)] = key.start_mark.line + 1
            _index_lines(value, (*loc, k), out, path)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            out[(*loc, i)] = item.start_mark.line + 1
            _index_lines(item, (*loc, i), out, path)


def validate(model: type[M], data: Any, source: Source) -> M:
    """Validate ``data`` against ``model`` and run its ``check()``; errors carry file and line."""
    if data is None:
        raise source.error((), "the file is empty")
    try:
        obj = model.model_validate(data)
        check = getattr(obj, "check", None)
        if check is not None:
            check()
    except pydantic.ValidationError as e:
        first = e.errors()[0]
        loc = tuple(first["loc"])
        message = first["msg"]
        if first["type"] not in ("missing", "extra_forbidden") and "input" in first:
            message += f" (got {first['input']!r})"
        if first["type"] == "extra_forbidden":
            message = f"unknown field {loc[-1]!r}"
        more = len(e.errors()) - 1
        if more:
            message += f" [and {more} more error{'s' if more > 1 else ''}]"
        raise source.error(loc, message) from None
    except Invalid as e:
        raise source.error(e.loc, e.message) from None
    return obj


def load(model: type[M], path: Path) -> M:
    """Read and validate one YAML config file."""
    data, source = read_yaml(path)
    return validate(model, data, source)


def override(obj: M, origin: str, **updates: Any) -> M:
    """A copy of ``obj`` with fields replaced (e.g. from command-line flags), validated again.

    ``origin`` names where the values came from, for the error message ("--voxels").
    """
    updates = {k: v for k, v in updates.items() if v is not None}
    if not updates:
        return obj
    data = obj.model_dump()
    data.update(updates)
    try:
        new = type(obj).model_validate(data)
        check = getattr(new, "check", None)
        if check is not None:
            check()
    except pydantic.ValidationError as e:
        first = e.errors()[0]
        raise ConfigError(f"{origin}: {first['msg']} (got {first.get('input')!r})") from None
    except Invalid as e:
        raise ConfigError(f"{origin}: {e.message}") from None
    return new
