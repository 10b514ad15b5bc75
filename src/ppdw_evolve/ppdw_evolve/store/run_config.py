"""What a run was made with: the code version and the config as stored, and how a resume compares
a requested config with the stored one."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

IGNORED_CONFIG_KEYS = frozenset({"source_path"})
"""Config keys not compared on resume (where the YAML file lives is not what the experiment is)."""


def code_version() -> str:
    """``git describe --always --dirty --tags`` of this source tree, else the package version."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "describe", "--always", "--dirty", "--tags"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        )
        if out.stdout.strip():
            return "git:" + out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    try:
        from importlib.metadata import version

        return "ppdw_evolve " + version("ppdw_evolve")
    except Exception:  # noqa: BLE001 - any metadata failure means "unknown"
        return "unknown"


def config_payload(config: Any) -> dict:
    """The JSON-safe config dict of an ExperimentConfig (``to_dict()``) or of a plain dict."""
    d = config if isinstance(config, dict) else config.to_dict()
    return json.loads(json.dumps(d, sort_keys=True))


def config_diff(a: Any, b: Any, path: str = "") -> list[str]:
    """Dotted paths where two JSON values differ (ignoring :data:`IGNORED_CONFIG_KEYS` at top level)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[str] = []
        for key in sorted(set(a) | set(b)):
            if not path and key in IGNORED_CONFIG_KEYS:
                continue
            sub = f"{path}.{key}" if path else str(key)
            if key not in a or key not in b:
                out.append(
                    f"{sub} (stored {a.get(key, '<missing>')!r}, requested {b.get(key, '<missing>')!r})"
                )
            else:
                out.extend(config_diff(a[key], b[key], sub))
        return out
    return [] if a == b else [f"{path} (stored {a!r}, requested {b!r})"]


def with_new_defaults(stored: dict, requested: dict) -> dict:
    """The stored config with the keys it lacks but the requested one has (keys added to
    ExperimentConfig since it was written, e.g. ``actuator``, ``kit``) at their defaults, so a run
    written before them still resumes; as stored where it is not an ExperimentConfig."""
    try:
        from ppdw_sim.experiment.config import config_from_dict

        defaults = config_payload(config_from_dict(stored))
    except Exception:  # noqa: BLE001 - not (or no longer) an ExperimentConfig: compare as stored
        return stored

    def fill(have: Any, new: Any, want: Any) -> Any:
        if not (isinstance(have, dict) and isinstance(new, dict) and isinstance(want, dict)):
            return have
        out = dict(have)
        for key in want:
            if key not in have and key in new:
                out[key] = new[key]
            elif key in have:
                out[key] = fill(have[key], new.get(key), want[key])
        return out

    return fill(stored, defaults, requested)
