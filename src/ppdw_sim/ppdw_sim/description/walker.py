"""Genome files and the walker they describe.

A genome file is a JSON object with at least ``config`` and ``loci``. ``config`` is a path to a
YAML config (absolute, or relative to the working directory, to the file's own directory or one of
its parents) or the config mapping itself; an optional ``config_data`` mapping (written by
``export``) wins over the path so that a file stays usable when moved. Any other keys (result keys,
seed, generation) are carried along untouched.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.control import Gait
from ppdw_sim.description.families import decode_for
from ppdw_sim.experiment.config import ConfigError, ExperimentConfig, config_from_dict, load_config


@dataclass(frozen=True)
class GenomeFile:
    """A loaded genome file: its config, loci, and every other key it held."""

    config: ExperimentConfig
    loci: list[float]
    extra: dict[str, Any]

    def spec(self) -> WalkerSpec:
        """The decoded walker."""
        return decode_for(self.config, self.loci)


def _resolve_config(ref: Any, base: Path) -> ExperimentConfig:
    if isinstance(ref, dict):
        return config_from_dict(ref)
    if not isinstance(ref, str) or not ref:
        raise ValueError("genome file: 'config' must be a config path or mapping")
    path = Path(ref)
    candidates = (
        [path] if path.is_absolute() else [Path.cwd() / path, *[d / path for d in (base, *base.parents)]]
    )
    for cand in candidates:
        if cand.is_file():
            return load_config(cand)
    raise ValueError(
        f"genome file: config {ref!r} not found (looked in the working directory and above {base})"
    )


def load_genome_file(path: str | Path) -> GenomeFile:
    """Read and validate a genome file; raises ValueError with the reason."""
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise ValueError(f"genome file not found: {p}") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"genome file {p}: not readable JSON: {exc}") from None
    if (
        not isinstance(data, dict)
        or "loci" not in data
        or ("config" not in data and "config_data" not in data)
    ):
        raise ValueError(f"genome file {p}: needs a JSON object with 'config' and 'loci'")
    try:
        config = _resolve_config(data.get("config_data") or data["config"], p.resolve().parent)
    except ConfigError as exc:
        raise ValueError(f"genome file {p}: {exc}") from None
    loci = data["loci"]
    if not isinstance(loci, list):
        raise ValueError(f"genome file {p}: 'loci' must be a list")
    decode_for(config, loci)  # validates
    extra = {k: v for k, v in data.items() if k not in ("config", "loci", "config_data")}
    return GenomeFile(config, [float(x) for x in loci], extra)


def write_genome_file(
    path: str | Path, config: ExperimentConfig, loci: Sequence[float], **extra: Any
) -> None:
    """Write a genome file that `evaluate`, `sim` and the gait player read."""
    data = {"config": config.source_path or config.name, "config_data": config.to_dict(), "loci": list(loci)}
    data.update(extra)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(data, indent=1) + "\n")


def gait_from_genome_file(path: str | Path) -> Gait:
    """The oscillators of the walker in a genome file (the trajectory the simulator plays)."""
    return load_genome_file(path).spec().gait
