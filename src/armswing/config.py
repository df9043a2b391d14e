"""Typed access to the armswing configuration.

``load_config(path)`` reads a YAML file, fills every default declared in
``schemas/config.schema.yaml`` and validates it, so a misspelled key, an unknown arm mode or a
negative seed fails before any work starts, with a message naming the key and the allowed values.
"""

from __future__ import annotations

import argparse
import copy
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from armswing.modes import arm_mode

SCHEMA_RESOURCE = "schemas/config.schema.yaml"


class ConfigError(ValueError):
    """A config file that does not match the schema; the message names the offending key."""


def load_schema() -> dict[str, Any]:
    text = resources.files("armswing").joinpath(SCHEMA_RESOURCE).read_text()
    return yaml.safe_load(text)


def _extend_with_default(validator_class):
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, subschema in properties.items():
                if "default" in subschema and prop not in instance:
                    instance[prop] = copy.deepcopy(subschema["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_DefaultFillingValidator = _extend_with_default(jsonschema.Draft202012Validator)


def _describe(error: jsonschema.ValidationError) -> str:
    key = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        return f"config key {key}: {error.message}; allowed keys: {', '.join(allowed)}"
    if error.validator == "enum":
        return f"config key {key}: {error.instance!r} is not allowed; allowed values: {error.validator_value}"
    return f"config key {key}: {error.message}"


def validate_config(config: dict[str, Any]) -> dict[str, Any]:
    """Fill defaults into a copy of ``config`` and validate it; raise ConfigError naming the key."""
    config = copy.deepcopy(config) if config is not None else {}
    validator = _DefaultFillingValidator(load_schema())
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError("; ".join(_describe(e) for e in errors))
    return config


def load_config(path: str | Path) -> dict[str, Any]:
    """Read, default-fill and validate a YAML config file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    with path.open() as fh:
        raw = yaml.safe_load(fh) or {}
    if not isinstance(raw, dict):
        raise ConfigError(f"config file {str(path)!r} must hold a mapping at the top level")
    return validate_config(raw)


def runs(config: dict[str, Any]) -> list[tuple[str, int]]:
    """The (mode, seed) pairs a config trains and evaluates, in mode order: each mode's
    ``seeds_by_mode`` entry where it has one, else ``seeds`` (D-pipeline-6)."""
    by_mode = config.get("seeds_by_mode") or {}
    return [(mode, int(seed)) for mode in config["modes"] for seed in by_mode.get(mode, config["seeds"])]


def horizon_free(config: dict[str, Any]) -> bool:
    """True when nothing in a training run depends on ``train.generations``.

    σ held constant (``es.sigma_init == es.sigma_final``): generation g then does the same work in a
    run of G generations as in one of G' > G, so a finished run's checkpoint can be extended by raising
    ``train.generations`` and the result is the run that had G' from the start.
    """
    return config["es"]["sigma_init"] == config["es"]["sigma_final"]


#: the config sections that determine a training run's dynamics (its checkpoint must match them)
TRAINING_SECTIONS = ("env", "agent", "es", "train")

#: ``train`` keys that act only on the arm reward terms, which are exactly 0 in fixed mode: a fixed-arms
#: run neither depends on them nor is keyed by them (changing them never retrains fixed mode)
ARM_REWARD_CURRICULUM_KEYS = ("arm_reward_warmup_generations", "arm_reward_ramp_generations",
                              "arm_phase_guide_gain", "arm_phase_guide_fade_generations", "phase_penalty")

#: ``train`` keys of the arm-phase guide (D-walk-22): ``arm_phase_guide_gain`` maps each swinging mode to its
#: gain; a run's settings hold its own mode's gain only, and neither key when that gain is 0 (off)
ARM_PHASE_GUIDE_KEYS = ("arm_phase_guide_gain", "arm_phase_guide_fade_generations")
#: ``train`` key of the walk probe's phase bar (D-walk-32), per swinging mode; a run's
#: settings hold its own mode's value only, and no key when that value is 0 (walk-check's criterion alone)
PROBE_PHASE_KEY = "walk_probe_min_arm_phase_corr"
#: ``train`` key of the phase penalty in the ES fitness (D-walk-33), per swinging mode ``{weight, bar}``; a
#: run's settings hold its own mode's entry only, and no key when its weight is 0 (off)
PHASE_PENALTY_KEY = "phase_penalty"
#: ``train`` keys of where a run starts (D-walk-33): never a from-scratch run's key, so that a fixed parent
#: trained under ``init: shared_legs`` is the same run as a from-scratch fixed run
INIT_KEYS = ("init", "shared_legs")
#: ``train.shared_legs`` keys that are the continuation's own, not a replacement of a ``train`` key
CONTINUATION_ONLY_KEYS = ("generations", "arm_gain", "obs_prior_samples", "sigma")
INIT_MODES = ("scratch", "shared_legs")


#: levers added after runs were trained, (section, key) with the value that leaves everything as it was
#: (D-walk-27): at that value no rule's rerun trigger and no checkpoint holds the key, so the results,
#: checkpoints and shipped runs of before the lever still match
LEVER_DEFAULTS = {
    ("env", "shoulder_damping_nms_per_rad"): 6.0, ("select", "min_arm_phase_corr"): 0.0,
    # fitness under perturbation (D-walk-25) and the SAC member (D-walk-26)
    ("train", "push_max_impulse_ns"): 0.0, ("train", "push_interval_s"): 2.0,
    ("train", "common_random_numbers"): False, ("train", "max_tilt_rad"): None,
    ("train", "reset_noise_scale"): None, ("es", "sac_member_deterministic"): False,
    ("select", "push_max_impulse_ns"): 0.0, ("select", "push_interval_s"): 2.0,
    # dynamics randomisation (D-walk-29)
    ("train", "randomize_friction"): 0.0, ("train", "randomize_mass"): 0.0,
    ("train", "randomize_actuator_gain"): 0.0, ("train", "obs_noise_std"): 0.0,
    # an attempt that has not walked ends early (D-walk-30), or whose best return is low early (D-walk-31)
    ("train", "walk_abort_generation"): 0, ("train", "return_abort"): {"generation": 0, "min_return": 0.0},
    # the walk probe counts a walk only in the mode's phase (D-walk-32)
    ("train", PROBE_PHASE_KEY): {"normal": 0.0, "anti_normal": 0.0},
    # frequent small disturbances in training (D-walk-34)
    ("train", "process_noise_torso_n"): 0.0, ("train", "process_noise_foot_n"): 0.0,
    ("train", "touchdown_impulse_ns"): 0.0,
    # the phase penalty in the ES fitness (D-walk-33)
    ("train", PHASE_PENALTY_KEY): {"normal": {"weight": 0.0, "bar": 0.5}, "anti_normal": {"weight": 0.0, "bar": 0.5}},
}
#: ``env`` keys that shape the rough evaluation ground only: training, its walk probe and the returned
#: policy's choice are on flat ground (§4), so no training run depends on them or is keyed by them
TERRAIN_ENV_KEYS = ("terrain_rms_height_m", "terrain_correlation_length_m", "terrain_feature_density_per_m2",
                    "terrain_feature_height_m", "terrain_feature_radius_m", "terrain_resolution_m")
#: ``env`` levers that act on the shoulders only: fixed-mode runs (no shoulders) are never keyed by them
SHOULDER_ONLY_ENV_KEYS = ("shoulder_damping_nms_per_rad",)


def without_default_levers(sections: dict[str, Any]) -> dict[str, Any]:
    """``sections`` (a mapping of config sections) without the :data:`LEVER_DEFAULTS` keys that hold
    their old value: what rerun triggers and checkpoint keys are built from."""
    out = dict(sections)
    for (section, key), value in LEVER_DEFAULTS.items():
        if isinstance(out.get(section), dict) and key in out[section] and out[section][key] == value:
            out[section] = {k: v for k, v in out[section].items() if k != key}
    return out

#: ``train`` keys of the late-episode schedule (D-walk-21); off (``late_episode_steps`` 0) = neither key
LATE_EPISODE_KEYS = ("late_episode_steps", "late_episode_from_generation")


def per_mode_value(train: dict[str, Any], key: str, mode: str) -> float:
    """``mode``'s value of a per-swinging-mode ``train`` key (a mapping mode → number, or one number in
    a run's own settings); 0 when the key is absent: older runs, or fixed mode, which has no shoulders."""
    value = train.get(key, 0.0)
    if isinstance(value, dict):
        value = value.get(mode, 0.0)
    return float(value)


def arm_phase_guide_gain(train: dict[str, Any], mode: str) -> float:
    """``mode``'s arm-phase guide gain in a ``train`` section (:func:`per_mode_value`)."""
    return per_mode_value(train, "arm_phase_guide_gain", mode)


def phase_penalty(train: dict[str, Any], mode: str) -> tuple[float, float]:
    """``mode``'s (weight, bar) of ``train.phase_penalty`` (D-walk-33): a mapping mode → {weight, bar}, or one
    {weight, bar} in a run's own settings; (0, 0) when absent (off: older runs, fixed mode)."""
    value = train.get(PHASE_PENALTY_KEY) or {}
    if mode in value or not {"weight", "bar"} <= set(value):
        value = value.get(mode) or {}
    return float(value.get("weight", 0.0)), float(value.get("bar", 0.0))


def scratch_config(config: dict[str, Any]) -> dict[str, Any]:
    """``config`` as a from-scratch run trains it (``train.init`` scratch): the fixed parent under
    ``init: shared_legs`` is exactly the run that ``init: scratch`` trains."""
    out = copy.deepcopy(config)
    out["train"]["init"] = "scratch"
    return out


def continuation_config(config: dict[str, Any]) -> dict[str, Any]:
    """The config a shared-legs continuation trains with (D-walk-33): ``train`` with every
    ``train.shared_legs`` key that names a ``train`` key in its place, ``train.generations`` =
    ``shared_legs.generations``, a constant σ = ``shared_legs.sigma``, and ``train.init`` shared_legs.
    ValueError unless ``agent.network`` is linear (the phase law is written into the linear map)."""
    if config["agent"]["network"] != "linear":
        raise ValueError(f"train.init shared_legs writes the arm law into the linear actor's weights: agent.network must "
                         f"be linear, got {config['agent']['network']!r} (or set train.init: scratch)")
    out = copy.deepcopy(config)
    legs = out["train"]["shared_legs"]
    for key, value in legs.items():
        if key not in CONTINUATION_ONLY_KEYS:
            out["train"][key] = copy.deepcopy(value)
    out["train"]["generations"] = legs["generations"]
    out["es"]["sigma_init"] = out["es"]["sigma_final"] = legs["sigma"]
    out["train"]["init"] = "shared_legs"
    return out


def is_continuation(config: dict[str, Any]) -> bool:
    """True for a config made by :func:`continuation_config` (a run that starts from a parent)."""
    return config["train"].get("init") == "shared_legs"


def probe_min_arm_phase_corr(train: dict[str, Any], mode: str) -> float:
    """``mode``'s phase bar in the trainer's walk probe (``train.walk_probe_min_arm_phase_corr``, pilot
    P10; :func:`per_mode_value`): 0 = walk-check's flat criterion alone."""
    return per_mode_value(train, PROBE_PHASE_KEY, mode)


#: ``train`` keys that replace the ``env`` value of the same name in the training env only (null = the
#: env's): a training-time termination or start-state choice, never the evaluation's (D-walk-25)
TRAINING_ENV_OVERRIDES = ("max_tilt_rad", "reset_noise_scale")


def training_env_kwargs(config: dict[str, Any]) -> dict[str, Any]:
    """The env keywords of the population's training env: config ``env`` with each non-null
    :data:`TRAINING_ENV_OVERRIDES` key of ``train`` in place of the env's."""
    env = dict(config["env"])
    for key in TRAINING_ENV_OVERRIDES:
        value = config["train"].get(key)
        if value is not None:
            env[key] = value
    return env


def training_settings(config: dict[str, Any], mode: str | None = None) -> dict[str, Any]:
    """The training sections (:data:`TRAINING_SECTIONS`) of ``config`` that a run of ``mode`` can
    depend on: a training run's rerun trigger. With ``mode="fixed"`` the arm-reward curriculum keys
    (:data:`ARM_REWARD_CURRICULUM_KEYS`) are left out: they cannot change a fixed-arms run; with
    ``train.late_episode_steps`` 0 (off) the :data:`LATE_EPISODE_KEYS` are left out; the
    :data:`LEVER_DEFAULTS` keys are left out at their old value, the :data:`TERRAIN_ENV_KEYS` always
    (training is on flat ground), and :data:`SHOULDER_ONLY_ENV_KEYS` in fixed mode."""
    out = without_default_levers({key: config[key] for key in TRAINING_SECTIONS})
    out["env"] = {k: v for k, v in out["env"].items() if k not in TERRAIN_ENV_KEYS}
    out["train"] = {k: v for k, v in out["train"].items() if k not in INIT_KEYS}
    if is_continuation(config):  # a continuation's own keys (its parent's hash keys its checkpoint: armswing.agent.run)
        out["train"]["shared_legs"] = {k: config["train"]["shared_legs"][k] for k in ("arm_gain", "obs_prior_samples")}
    if mode is not None and not arm_mode(mode).shoulders_actuated:  # fixed arms: no shoulder lever keys them
        out["env"] = {k: v for k, v in out["env"].items() if k not in SHOULDER_ONLY_ENV_KEYS}
        out["train"] = {k: v for k, v in out["train"].items() if k not in ARM_REWARD_CURRICULUM_KEYS}
    elif mode is not None and any(k in config["train"] for k in ARM_PHASE_GUIDE_KEYS):
        gain = arm_phase_guide_gain(config["train"], mode)  # this mode's gain only; off = no key
        out["train"] = {k: v for k, v in out["train"].items() if k not in ARM_PHASE_GUIDE_KEYS}
        if gain:
            out["train"]["arm_phase_guide_gain"] = gain
            out["train"]["arm_phase_guide_fade_generations"] = config["train"]["arm_phase_guide_fade_generations"]
    if mode is not None and PROBE_PHASE_KEY in out["train"]:  # this mode's bar only; 0 = no key
        bar = probe_min_arm_phase_corr(config["train"], mode)
        out["train"] = {k: v for k, v in out["train"].items() if k != PROBE_PHASE_KEY}
        if bar:
            out["train"][PROBE_PHASE_KEY] = bar
    if mode is not None and PHASE_PENALTY_KEY in out["train"]:  # this mode's penalty only; weight 0 = no key
        weight, bar = phase_penalty(config["train"], mode)
        out["train"] = {k: v for k, v in out["train"].items() if k != PHASE_PENALTY_KEY}
        if weight:
            out["train"][PHASE_PENALTY_KEY] = {"weight": weight, "bar": bar}
    if not config["train"].get("late_episode_steps"):  # the late-episode schedule off: neither key
        out["train"] = {k: v for k, v in out["train"].items() if k not in LATE_EPISODE_KEYS}
    return out


def checkpoint_settings(config: dict[str, Any], mode: str | None = None) -> dict[str, Any]:
    """The settings a training checkpoint must match to be resumed (they key its folder too).

    :func:`training_settings` of ``config`` for ``mode``, minus ``train.device`` (a checkpoint
    resumes on another device), ``train.walk_restarts``, ``train.walk_abort_generation`` and
    ``train.return_abort`` (they decide which attempts train and where one ends, not what a generation does) and, when :func:`horizon_free`, minus ``train.generations`` (raising
    it extends the run). Other sections
    (stats, walk_check, ...) do not change what a generation does, so editing them never invalidates
    a checkpoint; the walk probe's readings are taken with the ``walk_check`` criteria in force at
    the time.
    """
    drop = {"device", "walk_restarts", "walk_abort_generation", "return_abort"} | ({"generations"} if horizon_free(config) else set())
    out = training_settings(config, mode)
    out["train"] = {k: v for k, v in out["train"].items() if k not in drop}
    return out


def with_run_overrides(config: dict[str, Any], *, algorithm: str | None = None, max_env_steps: int | None = None,
                       generations: int | None = None, late_episodes: bool = True) -> dict[str, Any]:
    """A copy of ``config`` with ``armswing train``'s overrides applied (the ablation runs' settings):
    ``agent.algorithm``, ``train.max_env_steps``, ``train.generations``; ``None`` keeps the config's.
    ``late_episodes=False`` switches the late-episode schedule off (``train.late_episode_steps`` and
    ``train.late_episode_from_generation`` 0: the ablation's runs all train at the base episode cap)."""
    out = copy.deepcopy(config)
    if not late_episodes:
        out["train"]["late_episode_steps"] = out["train"]["late_episode_from_generation"] = 0
    if algorithm is not None:
        out["agent"]["algorithm"] = algorithm
    if max_env_steps is not None:
        out["train"]["max_env_steps"] = max_env_steps
    if generations is not None:
        out["train"]["generations"] = generations
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing validate-config", description=__doc__)
    parser.add_argument("--config", required=True)
    args = parser.parse_args(argv)
    try:
        load_config(args.config)
    except ConfigError as exc:
        parser.exit(2, f"armswing: invalid config: {exc}\n")
    print(f"{args.config}: valid")
    return 0
