"""Foxglove message paths (the subset our layouts use) evaluated on decoded messages, and the
topics, frames and paths a layout file references. A test helper, not part of the packages.

Grammar (Foxglove's message-path grammar, the parts we use): ``/topic`` then elements
``.field``, ``[i]``, ``[a:b]`` / ``[:]`` (slices fan out) and ``{field==value}`` (keeps the
elements, or the message, whose field equals an integer or quoted string value).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

_TOPIC = re.compile(r"^(/?[A-Za-z0-9_\-]+(?:/[A-Za-z0-9_\-]*)*)")
_ELEMENT = re.compile(
    r"""\.(?P<name>[A-Za-z0-9_\-]+)
      | \[(?P<index>-?\d+)\]
      | \[(?P<start>-?\d*):(?P<end>-?\d*)\]
      | \{(?P<field>[A-Za-z0-9_\-]+(?:\.[A-Za-z0-9_\-]+)*)==(?P<value>-?\d+|"[^"]*"|'[^']*'|true|false)\}""",
    re.VERBOSE,
)


@dataclass(frozen=True)
class MessagePath:
    """A parsed message path: topic and elements (kind, argument)."""

    topic: str
    elements: tuple[tuple[str, Any], ...]


def parse(path: str) -> MessagePath:
    """Parse a message path; ValueError on anything outside the subset."""
    m = _TOPIC.match(path)
    if not m:
        raise ValueError(f"no topic in message path {path!r}")
    topic, rest, elements = m.group(1), path[m.end() :], []
    while rest:
        e = _ELEMENT.match(rest)
        if not e:
            raise ValueError(f"cannot parse {rest!r} in message path {path!r}")
        if e.group("name") is not None:
            elements.append(("field", e.group("name")))
        elif e.group("index") is not None:
            elements.append(("index", int(e.group("index"))))
        elif e.group("field") is not None:
            raw = e.group("value")
            value: Any = (
                raw[1:-1] if raw[0] in "\"'" else (raw == "true" if raw in ("true", "false") else int(raw))
            )
            elements.append(("filter", (tuple(e.group("field").split(".")), value)))
        else:
            start = int(e.group("start")) if e.group("start") else 0
            end = int(e.group("end")) if e.group("end") else None
            elements.append(("slice", (start, end)))
        rest = rest[e.end() :]
    return MessagePath(topic, tuple(elements))


def _get(obj: Any, name: str) -> Any:
    if isinstance(obj, dict):
        return obj.get(name, _MISSING)
    return getattr(obj, name, _MISSING)


_MISSING = object()


def _matches(obj: Any, field: tuple[str, ...], value: Any) -> bool:
    for name in field:
        obj = _get(obj, name)
        if obj is _MISSING:
            return False
    return obj == value or (isinstance(value, int) and not isinstance(value, bool) and str(obj) == str(value))


def evaluate(path: MessagePath, message: Any) -> list[Any]:
    """The values ``path`` selects in one decoded message (empty if a field is missing or a filter
    keeps nothing). A missing field is not an error here: :func:`resolves` asks for some message."""
    values = [message]
    for kind, arg in path.elements:
        out: list[Any] = []
        for v in values:
            if kind == "field":
                got = _get(v, arg)
                if got is not _MISSING:
                    out.append(got)
            elif kind == "index":
                if isinstance(v, (list, tuple)) and -len(v) <= arg < len(v):
                    out.append(v[arg])
            elif kind == "slice":
                if isinstance(v, (list, tuple)):
                    start, end = arg
                    out.extend(v[start : (None if end is None else end + 1)])  # Foxglove's end is inclusive
            elif kind == "filter":
                if _matches(v, *arg):
                    out.append(v)
        values = out
    return values


def is_plottable(value: Any) -> bool:
    """Foxglove's Plot turns numbers, booleans and numeric strings (``+value`` in JS) into y values."""
    if isinstance(value, bool) or isinstance(value, (int, float)):
        return True
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return False
        return True
    return False


@dataclass
class LayoutReferences:
    """What a layout refers to: message paths (with whether a Plot needs numbers), and TF frames."""

    paths: list[tuple[str, str, bool]]  # (panel id, message path, must be plottable)
    frames: list[tuple[str, str]]  # (panel id, frame id)


def layout_references(layout: dict) -> LayoutReferences:
    """Every message path and frame the panels of an exported layout (``configById``) refer to."""
    refs = LayoutReferences([], [])
    for panel_id, config in layout["configById"].items():
        kind = panel_id.split("!", 1)[0]
        if kind == "3D":
            if config.get("followTf"):
                refs.frames.append((panel_id, config["followTf"]))
            for layer in config.get("layers", {}).values():
                if layer.get("layerId") == "foxglove.Urdf" and layer.get("sourceType") == "topic":
                    refs.paths.append((panel_id, layer["topic"], False))
                if layer.get("layerId") == "foxglove.Grid" and layer.get("frameId"):
                    refs.frames.append((panel_id, layer["frameId"]))
            refs.paths.extend((panel_id, topic, False) for topic in config.get("topics", {}))
        elif kind == "Plot":
            refs.paths.extend((panel_id, series["value"], True) for series in config.get("paths", []))
            if config.get("xAxisVal") in ("custom", "currentCustom"):
                refs.paths.append((panel_id, config["xAxisPath"]["value"], True))
        elif kind in ("RawMessages", "Table"):
            refs.paths.append((panel_id, config["topicPath"], False))
        elif kind == "Parameters":
            pass  # the data source's parameters (a live connection's): no topic
        else:
            raise ValueError(f"{panel_id}: a panel type this check does not know")
    return refs


def layout_leaves(node: Any) -> list[str]:
    """The panel ids of a layout's mosaic tree (``layout``)."""
    if isinstance(node, str):
        return [node]
    return layout_leaves(node["first"]) + layout_leaves(node["second"])
