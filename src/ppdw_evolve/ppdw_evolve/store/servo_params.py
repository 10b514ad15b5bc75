"""A bridge params file for an exported walker (``export --servo maestro|ssc32``, issue 11).

Beside ``best_seed<N>.json`` it writes ``best_seed<N>.servo_<protocol>.yaml``, a ROS 2 params file
for the ``bridge`` node (``bridge --ros-args --params-file <it>``) that plays exactly the evolved
gait with ``gait_player -p genome:=best_seed<N>.json``:

- the global settings (port, baud, watchdog, rates) come from the protocol's template,
  ``configs/servo_<protocol>.yaml`` (one source of truth for them);
- one joint block per actuated joint of the walker, named as in the simulator, channels 0, 1, ...
  in the gait's joint order; ``min_us``/``max_us`` = center_us -+ actuator.travel_rad x us_per_rad,
  the travel the evolution used (its amplitudes stay below actuator.amplitude_max_rad, inside it);
  ``speed_us_s`` = the servo model's speed limit (physics.oscillator_speed_limit_rad_s) x
  us_per_rad, so the controller never asks for more than the simulated servo could do;
- ``center_us`` and ``us_per_rad`` are the config's nominal values, marked TO CALIBRATE
  (docs/servo.md, "Wiring and calibration"); min/max_us follow from them: re-derive after calibrating.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from ppdw_sim.description.families import decode_for
from ppdw_sim.experiment.config import config_from_dict

from ppdw_evolve.store.results import StoreError

PROTOCOLS = ("maestro", "ssc32")


def find_template(protocol: str, start: Path | None = None) -> Path:
    """configs/servo_<protocol>.yaml in the working directory (or start) or one of its parents."""
    if protocol not in PROTOCOLS:
        raise StoreError(f"--servo must be one of {list(PROTOCOLS)}, got {protocol!r}")
    here = (start or Path.cwd()).resolve()
    for d in (here, *here.parents):
        path = d / "configs" / f"servo_{protocol}.yaml"
        if path.is_file():
            return path
    raise StoreError(f"configs/servo_{protocol}.yaml not found from {here} (run export in the repository)")


def joint_limits(doc: dict) -> dict[str, dict]:
    """Per actuated joint of a genome document: channel, center_us, us_per_rad, min_us, max_us, speed_us_s."""
    try:
        config = config_from_dict(doc["config_data"])
        spec = decode_for(config, doc["loci"])
    except (KeyError, ValueError) as exc:
        raise StoreError(f"genome of seed {doc.get('seed')}: {exc}") from None
    a = config.actuator
    if not a.is_servo:
        raise StoreError(
            f"config {config.name!r} has no actuator block (an RC servo's datasheet): the ideal motor it "
            "evolved with is not a servo, so there are no servo limits to export (use a bottle config)"
        )
    half = a.travel_rad * abs(a.us_per_rad)
    speed = config.physics.oscillator_speed_limit_rad_s * abs(a.us_per_rad)
    return {
        name: {
            "channel": channel,
            "center_us": a.center_us,
            "us_per_rad": a.us_per_rad,
            "min_us": round(a.center_us - half, 2),
            "max_us": round(a.center_us + half, 2),
            "safe_rad": 0.0,
            "speed_us_s": round(speed, 1),
            "acceleration": 0,
        }
        for channel, name in enumerate(spec.gait.joint_names)
    }


def params_text(doc: dict, protocol: str, genome_name: str, template: Path) -> str:
    """The params file's YAML text (see the module docstring)."""
    try:
        base = yaml.safe_load(template.read_text())["bridge"]["ros__parameters"]
    except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
        raise StoreError(f"{template}: not a bridge params file: {exc}") from None
    joints = joint_limits(doc)
    settings = {k: v for k, v in base.items() if not isinstance(v, dict) and k != "joints"}
    config = doc["config_data"]
    servo = config.get("actuator", {}).get("model", "")
    lines = [
        f"# Bridge params for {genome_name} ({config.get('name')}, seed {doc.get('seed')}, {servo}),",
        f"# written by `export --servo {protocol}` from the travel and speed the evolution used.",
        f"#   bridge --ros-args --params-file <this file>   (settings from {template.name})",
        f"#   gait_player --ros-args -p genome:={genome_name}",
        "# center_us and us_per_rad are nominal: CALIBRATE them for your servo (docs/servo.md),",
        "# then set min_us/max_us = center_us -+ travel_rad x us_per_rad again.",
        "bridge:",
        "  ros__parameters:",
    ]
    for key, value in settings.items():
        lines.append(
            f"    {key}: {yaml.safe_dump(value, default_flow_style=True).strip().removesuffix('...').strip()}"
        )
    lines.append(f"    joints: [{', '.join(joints)}]")
    travel = config.get("actuator", {}).get("travel_rad")
    for name, j in joints.items():
        lines += [
            f"    {name}:",
            f"      channel: {j['channel']}",
            f"      center_us: {j['center_us']}      # TO CALIBRATE: the pulse at 0 rad (servo zero)",
            f"      us_per_rad: {j['us_per_rad']}      # TO CALIBRATE: pulse per rad (negative reverses)",
            f"      min_us: {j['min_us']}      # center_us - {travel} rad of travel",
            f"      max_us: {j['max_us']}      # center_us + {travel} rad of travel",
            f"      safe_rad: {j['safe_rad']}",
            f"      speed_us_s: {j['speed_us_s']}      # the servo model's no-load speed",
            f"      acceleration: {j['acceleration']}",
        ]
    return "\n".join(lines) + "\n"


def write_servo_params(genome_path: Path, doc: dict, protocol: str, template: Path | None = None) -> Path:
    """Write ``<genome stem>.servo_<protocol>.yaml`` beside the genome file; returns its path."""
    if template is None:
        try:
            template = find_template(protocol)
        except StoreError:
            template = find_template(protocol, genome_path.parent)
    path = genome_path.with_name(f"{genome_path.stem}.servo_{protocol}.yaml")
    text = params_text(doc, protocol, genome_path.name, template)
    tmp = path.with_suffix(".yaml.tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return path
