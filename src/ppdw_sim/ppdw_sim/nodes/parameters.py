"""Parameters a node does not declare are refused, with the nearest valid name.

rclpy ignores a command-line or params-file value for a name the node never declares (``-p
generatons:=3`` runs with the config's generations), and refuses an undeclared name in a later
``set_parameters`` call with a reason that names nothing. Every ppdw node therefore checks:

* at start-up, after declaring its parameters: :meth:`StrictParameters.refuse_unknown_overrides`
  raises :class:`UnknownParameterError` with one line (``unknown parameter 'generatons' (did you
  mean 'generations'?)``, logged by the node's logger); the node's main exits non-zero before
  doing anything;
* later, a ``set_parameters`` call (``ros2 param set``) with an unknown name gets
  ``successful=False`` and that line as the reason; the node stays up.

The overrides are those rcl gives this node (``-p name:=value``, ``-p node:name:=value``, and a
params file's ``<node name>:`` and ``/**:`` sections), so a ``/**:`` section shared with other
nodes must hold only names every node that reads it declares.

:func:`unknown_parameters_line` is pure (no rclpy); :class:`StrictParameters` is the mixin the
nodes put first in their bases (it imports rclpy only when it refuses a call).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from typing import Any

AUTOMATIC = ("use_sim_time", "start_type_description_service")
"""Parameters rclpy declares on every node (valid, but not listed as suggestions)."""


class UnknownParameterError(ValueError):
    """A node was given parameters it does not declare (the message is the one-line report)."""


def nearest_name(name: str, valid: Iterable[str]) -> str | None:
    """The declared name closest to ``name`` (``difflib.get_close_matches``), or None."""
    matches = difflib.get_close_matches(name, sorted(set(valid)), n=1, cutoff=0.6)
    return matches[0] if matches else None


def unknown_parameters_line(given: Iterable[str], declared: Iterable[str], node: str = "") -> str | None:
    """One line naming every name of ``given`` that is not in ``declared``, each with its nearest
    declared name (or, if one has none, the list of valid names); None if all are declared."""
    valid = sorted(set(declared))
    unknown = sorted(set(given) - set(valid))
    if not unknown:
        return None
    parts = []
    for name in unknown:
        near = nearest_name(name, valid)
        parts.append(f"'{name}' (did you mean '{near}'?)" if near else f"'{name}'")
    noun = "parameter" if len(unknown) == 1 else "parameters"
    line = f"{node + ': ' if node else ''}unknown {noun} " + ", ".join(parts)
    if any(nearest_name(n, valid) is None for n in unknown):
        line += "; valid: " + ", ".join(v for v in valid if v not in AUTOMATIC)
    return line


class StrictParameters:
    """Mixin for an rclpy ``Node`` subclass (``class N(StrictParameters, Node)``): undeclared names are
    refused at start-up (:meth:`refuse_unknown_overrides`) and in ``set_parameters`` calls."""

    def refuse_unknown_overrides(self) -> None:
        """Raise UnknownParameterError if the node was given a parameter it did not declare; call
        it once every parameter is declared, before the node does anything."""
        given = getattr(self, "_parameter_overrides", {})  # what rcl parsed for this node
        line = unknown_parameters_line(given, self._declared_names())  # the logger names the node
        if line:
            raise UnknownParameterError(line)

    def _declared_names(self) -> list[str]:
        return list(getattr(self, "_parameters", {}))

    def _refusal(self, parameter_list: Sequence[Any]) -> Any | None:
        line = unknown_parameters_line((p.name for p in parameter_list), self._declared_names())
        if line is None:
            return None
        from rcl_interfaces.msg import SetParametersResult

        return SetParametersResult(successful=False, reason=line)

    def set_parameters_atomically(self, parameter_list):  # noqa: D102 - rclpy's, with the refusal
        refused = self._refusal(parameter_list)
        if refused is not None:
            return refused
        return super().set_parameters_atomically(parameter_list)  # type: ignore[misc]

    def set_parameters(self, parameter_list):  # noqa: D102 - rclpy's, with the refusal
        refused = self._refusal(parameter_list)
        if refused is not None:
            return [refused for _ in parameter_list]
        return super().set_parameters(parameter_list)  # type: ignore[misc]
