"""The config contract: the schema's defaults are config.yaml and workflow/analysis.yaml (the Snakefile
loads both), the shipped configs validate, and a bad config is rejected by `armswing validate-config` with a message naming the key."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from armswing.config import ConfigError, load_config, load_schema, main, validate_config

REPO = Path(__file__).resolve().parents[1]
SHIPPED = ["config.yaml", "workflow/analysis.yaml", "workflow/configs/paper.yaml", "workflow/configs/smoke.yaml"]
#: the default config, in the Snakefile's order: what is trained, then how it is measured
DEFAULTS = [REPO / "config.yaml", REPO / "workflow/analysis.yaml"]


def _defaults() -> dict:
    """The two default files merged as the Snakefile merges them (a section in both, `env`, merges key
    by key); no key is set twice."""
    out: dict = {}
    for path in DEFAULTS:
        for section, value in yaml.safe_load(path.read_text()).items():
            if isinstance(value, dict) and isinstance(out.get(section), dict):
                assert not set(value) & set(out[section]), f"{path.name} repeats a key of {section}"
                out[section] = {**out[section], **value}
            else:
                assert section not in out, f"{path.name} repeats {section}"
                out[section] = value
    return out


def _leaves(schema: dict, prefix: str = "") -> dict[str, dict]:
    out = {}
    for key, sub in schema["properties"].items():
        if sub.get("type") == "object" and "properties" in sub:  # a section (seeds_by_mode is a leaf mapping)
            out.update(_leaves(sub, f"{prefix}{key}."))
        else:
            out[prefix + key] = sub
    return out


def _flatten(config: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in config.items():
        if isinstance(value, dict) and value:
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


def test_schema_has_exactly_the_keys_of_the_default_files_with_their_values_as_defaults():
    leaves = _leaves(load_schema())
    config = _flatten(_defaults())
    assert sorted(leaves) == sorted(config)
    for key, value in config.items():
        assert leaves[key]["default"] == value and type(leaves[key]["default"]) is type(value), key


def test_every_object_in_the_schema_forbids_unknown_keys():
    def objects(schema):
        if schema.get("type") == "object":
            yield schema
            for sub in schema.get("properties", {}).values():
                yield from objects(sub)

    # a section forbids unknown keys; a mapping keyed by mode (seeds_by_mode) names its allowed keys instead
    assert all(obj.get("additionalProperties") is False or "propertyNames" in obj for obj in objects(load_schema()))


def test_an_empty_config_is_filled_with_the_default_files():
    assert validate_config({}) == _defaults()


@pytest.mark.parametrize("path", SHIPPED)
def test_shipped_configs_validate(path):
    config = load_config(REPO / path)
    assert set(config["modes"]) <= {"normal", "anti_normal", "fixed"}


def test_paper_config_is_the_papers_setting():
    config = load_config(REPO / "workflow/configs/paper.yaml")
    assert config["agent"]["network"] == "lstm"
    assert config["train"]["generations"] == 750  # §4
    # 60 s episodes at the 0.025 s control step (Table 4)
    assert config["train"]["max_episode_steps"] == round(60.0 / config["env"]["control_dt_s"]) == 2400
    assert (config["es"]["population_size"], config["es"]["elite_fraction"]) == (24, 0.5)  # §4: 12 elites
    assert config["seeds"] == [0, 1, 2, 3, 4]


def test_workflow_schema_is_the_package_schema():
    link = REPO / "workflow/schemas/config.schema.yaml"
    assert link.is_symlink()
    assert link.resolve() == (REPO / "src/armswing/schemas/config.schema.yaml").resolve()


def test_conda_environment_pins_the_same_versions_as_requirements():
    def pins(lines):
        return sorted(line.strip().lstrip("- ").strip() for line in lines if re.search(r"^[\s-]*[A-Za-z0-9_.-]+==", line))

    requirements = pins((REPO / "envs/requirements.txt").read_text().splitlines())
    env = yaml.safe_load((REPO / "envs/environment.yaml").read_text())
    (pip,) = [dep for dep in env["dependencies"] if isinstance(dep, dict)]
    assert "python=3.11" in env["dependencies"]
    assert sorted(pip["pip"]) == requirements
    assert "torch==2.13.0" in requirements


BAD = [
    ({"modes": ["normal", "sideways"]}, "modes.1", "sideways"),
    ({"seeds": [0, -1]}, "seeds.1", "minimum of 0"),
    ({"agent": {"netwrok": "lstm"}}, "agent", "netwrok"),
    ({"train": {"generations": "ten"}}, "train.generations", "integer"),
    ({"env": {"action_mode": "velocity"}}, "env.action_mode", "setpoint"),
    ({"stats": {"confidence_level": 1.5}}, "stats.confidence_level", "1.5"),
    ({"evaluate": {"deterministic": "yes"}}, "evaluate.deterministic", "boolean"),
]


@pytest.mark.parametrize(("config", "key", "detail"), BAD, ids=[b[1] for b in BAD])
def test_bad_config_is_rejected_naming_the_key(config, key, detail):
    with pytest.raises(ConfigError) as err:
        validate_config(config)
    assert f"config key {key}:" in str(err.value)
    assert detail in str(err.value)


@pytest.mark.parametrize(("config", "key", "detail"), BAD, ids=[b[1] for b in BAD])
def test_validate_config_cli_exits_2_naming_the_key(tmp_path, capsys, config, key, detail):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(SystemExit) as exit_:
        main(["--config", str(path)])
    assert exit_.value.code == 2
    assert f"config key {key}:" in capsys.readouterr().err


def test_validate_config_cli_accepts_config_yaml(capsys):
    assert main(["--config", str(REPO / "config.yaml")]) == 0
    assert "valid" in capsys.readouterr().out



def _commented_keys(path):
    """``{section.key: comment}`` of every key line of a config file's sections."""
    out, section = {}, None
    for line in path.read_text().splitlines():
        if m := re.match(r"^(\w+):", line):
            section = m.group(1)
        elif (m := re.match(r"^  (\w+):[^#]*(?:#\s*(.*))?$", line)) and section:
            out[f"{section}.{m.group(1)}"] = m.group(2) or ""
    return out


def _section_keys(config: dict) -> set[str]:
    return {f"{section}.{key}" for section, values in config.items() if isinstance(values, dict) for key in values}


def test_every_default_key_gives_the_papers_value_or_its_deviation_record():
    comments = {k: v for path in DEFAULTS for k, v in _commented_keys(path).items()}
    assert set(comments) == _section_keys(_defaults())
    text = (REPO / "paper/DEVIATIONS.md").read_text()
    known = set(re.findall(r"(?m)^## (D-[a-z]+-\d+)\b", text)) | set(re.findall(r"(?m)^\| (D-[a-z]+-\d+) \|", text))
    for key, comment in comments.items():
        cited = re.findall(r"D-[a-z]+-\d+", comment)
        assert ("not in paper" in comment and cited) or re.search(r"§|Table|Figure", comment), (key, comment)
        assert set(cited) <= known, (key, set(cited) - known)  # only records that exist
        assert not re.search(r"until|\d{4}-\d{2}-\d{2}", comment), (key, comment)  # no history


def test_paper_yaml_sets_every_key_whose_default_is_not_the_papers():
    """A key whose config.yaml comment says "not in paper" (or cites a deviation record) is a choice of
    ours: workflow/configs/paper.yaml must set it, so the paper's setting never inherits it silently."""
    paper = _section_keys(yaml.safe_load((REPO / "workflow/configs/paper.yaml").read_text()))
    ours = [key for path in DEFAULTS for key, comment in _commented_keys(path).items()
            if "not in paper" in comment or re.search(r"D-[a-z]+-\d+", comment)]
    assert {"env.setpoint_center", "agent.actor_output_init_scale", "metrics.contact_debounce_s"} <= set(ours)
    assert [key for key in ours if key not in paper] == []


def test_a_dynamics_lever_at_its_old_value_keys_no_run_and_leaves_fixed_mode_alone():
    """env.shoulder_damping_nms_per_rad (D-walk-27) at 6.0, the model's constant, is not in a run's
    training or checkpoint settings, so the runs trained before the key existed still match."""
    import copy

    from armswing.config import checkpoint_settings, load_config, training_settings
    from armswing.sim.model import SHOULDER_DAMPING_NMS_PER_RAD

    config = load_config(REPO / "config.yaml")
    assert config["env"]["shoulder_damping_nms_per_rad"] == SHOULDER_DAMPING_NMS_PER_RAD == 6.0
    before = copy.deepcopy(config)
    del before["env"]["shoulder_damping_nms_per_rad"]  # a config of before the key
    for mode in ("normal", "anti_normal", "fixed"):
        assert training_settings(config, mode) == training_settings(before, mode)
        assert "shoulder_damping_nms_per_rad" not in checkpoint_settings(config, mode)["env"]
    changed = copy.deepcopy(config)
    changed["env"]["shoulder_damping_nms_per_rad"] = 1.0
    assert checkpoint_settings(changed, "anti_normal")["env"]["shoulder_damping_nms_per_rad"] == 1.0
    assert checkpoint_settings(changed, "fixed") == checkpoint_settings(config, "fixed")  # no shoulders


def test_levers_at_their_old_value_are_left_out_of_every_rerun_trigger():
    """The workflow's `sections()` triggers drop every lever at its old value (select.min_arm_phase_corr 0,
    env.shoulder_damping 6, the perturbation keys off, …) and keep it at any other value (the defaults)."""
    from armswing.config import LEVER_DEFAULTS, load_config, without_default_levers

    config = load_config(REPO / "config.yaml")
    for (section, key), value in LEVER_DEFAULTS.items():
        old = {section: {**config[section], key: value}}  # a config that sets the old behaviour (paper.yaml)
        assert key not in without_default_levers(old)[section]
        changed = ((not value) if isinstance(value, bool) else 0.3 if value is None
                   else {**value, "generation": 200} if isinstance(value, dict) else value + 0.5)
        on = {section: {**config[section], key: changed}}
        assert without_default_levers(on)[section][key] == changed
    assert without_default_levers({"stats": config["stats"]}) == {"stats": config["stats"]}


def test_the_rough_ground_keys_never_key_a_training_run():
    """Training is on flat ground only (§4): editing `env.terrain_*` (the evaluation's rough ground)
    reruns the evaluations, not the 15 trainings (tests/test_env.py: the flat env ignores the keys)."""
    import copy

    from armswing.config import TERRAIN_ENV_KEYS, checkpoint_settings, load_config, training_settings

    config = load_config(REPO / "config.yaml")
    assert set(TERRAIN_ENV_KEYS) == {k for k in config["env"] if k.startswith("terrain_")}
    rougher = copy.deepcopy(config)
    rougher["env"].update(terrain_rms_height_m=0.01, terrain_feature_height_m=0.0)
    for mode in ("normal", "anti_normal", "fixed"):
        assert training_settings(rougher, mode) == training_settings(config, mode)
        assert checkpoint_settings(rougher, mode) == checkpoint_settings(config, mode)
        assert not set(TERRAIN_ENV_KEYS) & set(training_settings(config, mode)["env"])
