"""`armswing train`: every algorithm × network for two generations, determinism, resume == uninterrupted."""

import copy
import json

import numpy as np
import pandas as pd
import pytest
import torch
import yaml

from agent_stub_env import stub_factory, stub_levers_off
from armswing.agent.device import resolve_device
from armswing.agent.policy import load_policy
from armswing.agent.run import main, run_training
from armswing.agent.trainer import CURVE_COLUMNS
from armswing.config import ConfigError, validate_config


def tiny_config(algorithm="es_sac", network="mlp", generations=2, **es_overrides):
    return validate_config(stub_levers_off({
        "agent": {"algorithm": algorithm, "network": network, "hidden_size": 8, "lstm_hidden_size": 8,
                  "sequence_length": 4, "burn_in": 2, "batch_size": 16, "warm_start_steps": 32,
                  "replay_size": 5000},
        # the paper's ES step (§4) unless a test asks otherwise; the default config's is tested below
        "es": {"population_size": 4, "train_epochs": 2, "population_update": "weighted_mixing",
               "update_scheme": "matlab", "sigma_init": 0.25, "sigma_final": 0.02, **es_overrides},
        # the late-episode schedule off (the default switches at generation 700); the late tests set it
        # and no restarts (2 generations hold no walk probe, so the default would train 3 attempts)
        # from scratch whatever the default's train.init: a stub run has no parent (D-walk-33)
        "train": {"generations": generations, "max_episode_steps": 20, "checkpoint_every": 1,
                  "late_episode_steps": 0, "late_episode_from_generation": 0, "walk_restarts": 0,
                  "init": "scratch"},
        # the stub env's actor cannot drive walk-check's MuJoCo rollouts (select.method walk)
        "select": {"method": "training_return"},
    }))


def train(tmp_path, name, config, seed=0, **kw):
    return run_training(config, "normal", seed, tmp_path / name, tmp_path / f"ck_{name}", progress=False,
                        env_factory=stub_factory, **kw)


def curves_equal(a, b):
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(a[cols], b[cols])


@pytest.mark.parametrize("network", ["mlp", "lstm", "linear"])
@pytest.mark.parametrize("algorithm", ["es_sac", "sac", "es"])
def test_two_generations_each_algorithm_and_network(tmp_path, algorithm, network):
    curve = train(tmp_path, "run", tiny_config(algorithm, network))
    assert list(curve.columns) == list(CURVE_COLUMNS) and list(curve["generation"]) == [0, 1]
    assert curve["env_steps"].is_monotonic_increasing and curve["env_steps"].iloc[0] >= 32 + 4
    assert curve["mean_episode_steps"].between(1, 20).all()
    assert np.all(curve["pop_return_max"] >= curve["elite_return_mean"])
    assert np.all(curve["elite_return_mean"] >= curve["pop_return_mean"] - 1e-9)
    learns = algorithm != "es"
    for col in ("q0", "alpha", "critic_loss", "actor_loss"):
        assert curve[col].notna().all() == learns, col
    assert curve["sigma"].notna().all() == (algorithm != "sac")
    out = tmp_path / "run"
    assert pd.read_parquet(out / "learning_curve.parquet").shape == (2, len(CURVE_COLUMNS))
    policy = load_policy(out / "policy.pt")
    assert policy.meta["network"] == network and policy.obs_dim == 4 and policy.act_dim == 2
    assert np.all(np.abs(policy.act(np.zeros(4))) <= 1.0)
    prov = json.loads((out / "provenance.json").read_text())
    assert {"git_sha", "git_dirty", "packages", "config", "command"} <= set(prov)
    assert prov["config"]["agent"]["algorithm"] == algorithm


def test_sigma_follows_schedule(tmp_path):
    curve = train(tmp_path, "sigma", tiny_config(generations=3))
    assert np.allclose(curve["sigma"], [0.25, np.sqrt(0.25 * 0.02), 0.02])
    assert curve["critic_loss"].notna().all()


@pytest.mark.parametrize("network", ["mlp", "lstm"])
def test_same_seed_same_curve_other_seed_other_curve(tmp_path, network):
    a = train(tmp_path, "a", tiny_config(network=network))
    b = train(tmp_path, "b", tiny_config(network=network))
    curves_equal(a, b)
    c = train(tmp_path, "c", tiny_config(network=network), seed=1)
    assert not np.allclose(a["pop_return_mean"], c["pop_return_mean"])


class Killed(RuntimeError):
    pass


def kill_after_second(row):
    """on_generation callback: a kill right after generation 1 (the second) finishes."""
    if row["generation"] == 1:
        raise Killed


@pytest.mark.parametrize("network", ["mlp", "lstm"])
def test_resume_after_kill_equals_uninterrupted(tmp_path, network):
    config = tiny_config(network=network, generations=4)
    full = train(tmp_path, "full", config)

    with pytest.raises(Killed):
        train(tmp_path, "resumed", config, on_generation=kill_after_second)
    assert not (tmp_path / "resumed" / "learning_curve.parquet").exists()  # outputs only at the end
    resumed = train(tmp_path, "resumed", config)
    curves_equal(full, resumed)
    p_full, p_res = load_policy(tmp_path / "full" / "policy.pt"), load_policy(tmp_path / "resumed" / "policy.pt")
    for k, v in p_full.actor.state_dict().items():
        assert np.array_equal(v.numpy(), p_res.actor.state_dict()[k].numpy())


def test_a_resumed_run_logs_its_earlier_lines_first(tmp_path, capsys):
    """The train rule starts its log afresh (``> {log}``): a resumed run writes its earlier lines first,
    from the run's own log in its checkpoint folder, so the rule's log holds the whole run."""
    config = tiny_config(network="linear", generations=4)
    with pytest.raises(Killed):
        run_training(config, "normal", 0, tmp_path / "out", tmp_path / "ck", env_factory=stub_factory,
                     on_generation=kill_after_second)
    first = capsys.readouterr().err
    assert "gen 2/4" in first and "resumed" not in first and "earlier lines" not in first
    run_training(config, "normal", 0, tmp_path / "out", tmp_path / "ck", env_factory=stub_factory)
    second = capsys.readouterr().err
    earlier, _, this = second.partition("--- this process ---\n")
    assert earlier == f"--- the earlier lines of this run, from {tmp_path / 'ck' / 'train.log'} ---\n{first}"
    assert "resumed from" in this and "gen 4/4" in this and "gen 2/4" not in this
    assert (tmp_path / "ck" / "train.log").read_text() == first + this  # the run's log: both processes


def test_provenance_names_each_machine_and_code_that_trained_the_run(tmp_path, monkeypatch):
    import armswing.agent.run as run_mod

    here, there = {"cpu": "A", "cpu_flags_sha256": "1"}, {"cpu": "B", "cpu_flags_sha256": "2"}
    config = tiny_config(network="linear", generations=4)
    monkeypatch.setattr(run_mod, "machine", lambda: dict(here))
    monkeypatch.setattr(run_mod, "git_state", lambda: {"sha": "111", "dirty": False})
    train(tmp_path, "one", config)
    seg = {"from_generation": 0, "machine": here, "git_sha": "111", "git_dirty": False}
    assert json.loads((tmp_path / "one" / "provenance.json").read_text())["segments"] == [seg]
    with pytest.raises(Killed):
        train(tmp_path, "moved", config, on_generation=kill_after_second)
    monkeypatch.setattr(run_mod, "machine", lambda: dict(there))  # resumed on another machine, newer code
    states = iter([{"sha": "222", "dirty": False}, {"sha": "333", "dirty": True}])
    monkeypatch.setattr(run_mod, "git_state", lambda: next(states))  # a checkout during the run: not read
    train(tmp_path, "moved", config)
    prov = json.loads((tmp_path / "moved" / "provenance.json").read_text())
    assert prov["segments"] == [seg, {"from_generation": 2, "machine": there, "git_sha": "222", "git_dirty": False}]
    assert prov["machine"] == there and prov["git_sha"] == "222"  # the code the process started with


def test_resume_refuses_a_different_config(tmp_path):
    train(tmp_path, "x", tiny_config())
    with pytest.raises(ValueError, match="different config"):
        run_training(tiny_config(population_size=6), "normal", 0, tmp_path / "y", tmp_path / "ck_x",
                     progress=False, env_factory=stub_factory)


def horizon_free_config(generations):
    return tiny_config(generations=generations, update_scheme="injection", population_update="antithetic",
                       step_size=0.05, sigma_init=0.3, sigma_final=0.3)


def test_raising_generations_extends_a_finished_run_to_the_longer_run(tmp_path):
    """σ constant, no assist: a 2-generation run extended to 4 equals a 4-generation run, bit for bit."""
    longer = train(tmp_path, "longer", horizon_free_config(4))
    train(tmp_path, "ext", horizon_free_config(2))
    extended = train(tmp_path, "ext", horizon_free_config(4))
    assert len(extended) == 4
    curves_equal(longer, extended)
    p_long, p_ext = load_policy(tmp_path / "longer" / "policy.pt"), load_policy(tmp_path / "ext" / "policy.pt")
    for k, v in p_long.actor.state_dict().items():
        assert np.array_equal(v.numpy(), p_ext.actor.state_dict()[k].numpy())


def test_a_run_cannot_be_shortened_or_extended_when_sigma_depends_on_the_horizon(tmp_path):
    train(tmp_path, "x", horizon_free_config(3))
    with pytest.raises(ValueError, match="train.generations is 2 but the checkpoint has already run 3"):
        train(tmp_path, "x", horizon_free_config(2))
    train(tmp_path, "paper", tiny_config(generations=2))  # σ 0.25 → 0.02 over the run: G is part of it
    with pytest.raises(ValueError, match="different config"):
        train(tmp_path, "paper", tiny_config(generations=3))


def test_checkpoint_settings_drop_generations_only_when_nothing_depends_on_them():
    from armswing.config import checkpoint_settings, horizon_free

    free, paper = horizon_free_config(2), tiny_config()
    assert horizon_free(free) and not horizon_free(paper)
    assert "generations" not in checkpoint_settings(free)["train"]
    assert checkpoint_settings(paper)["train"]["generations"] == 2
    assert all("device" not in checkpoint_settings(c)["train"] for c in (free, paper))
    assert set(checkpoint_settings(free)) == {"env", "agent", "es", "train"}


def test_resume_ignores_sections_that_do_not_change_training(tmp_path):
    config = tiny_config(generations=4)
    full = train(tmp_path, "full", config)
    with pytest.raises(Killed):
        train(tmp_path, "resumed", config, on_generation=kill_after_second)
    edited = copy.deepcopy(config)
    edited["stats"]["alpha"] = 0.01
    curves_equal(full, train(tmp_path, "resumed", validate_config(edited)))


def test_bad_mode_raises(tmp_path):
    with pytest.raises(ValueError, match="mode"):
        run_training(tiny_config(), "walking", 0, tmp_path, tmp_path / "ck", progress=False,
                     env_factory=stub_factory)


def test_cli_with_batch_walker(tmp_path):
    """The real environment end to end through ``armswing train`` (tiny sizes, 2 generations)."""
    pytest.importorskip("armswing.sim.batch")
    config = {"agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32},
              "es": {"population_size": 4, "train_epochs": 1},
              "train": {"generations": 2, "max_episode_steps": 10, "checkpoint_every": 1}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    log = tmp_path / "train.log"
    rc = main(["--config", str(tmp_path / "c.yaml"), "--mode", "fixed", "--seed", "0", "--out",
               str(tmp_path / "out"), "--checkpoint-dir", str(tmp_path / "ck"), "--log", str(log)])
    assert rc == 0
    policy = load_policy(tmp_path / "out" / "policy.pt")
    assert policy.obs_dim == 31 and policy.act_dim == 6 and policy.arm_mode == "fixed"
    assert "gen 2/2" in log.read_text()
    assert (tmp_path / "ck" / "checkpoint.pt").is_file()


# ------------------------------------------------------------------------------------ train.device

CUDA = torch.cuda.is_available()


def test_device_choice():
    assert resolve_device("cpu") == torch.device("cpu")
    assert resolve_device("auto", cuda_available=False) == torch.device("cpu")
    assert resolve_device("auto", cuda_available=True) == torch.device("cuda")
    assert resolve_device("cuda", cuda_available=True) == torch.device("cuda")
    with pytest.raises(ValueError, match=r"train\.device is 'cuda' but torch\.cuda\.is_available\(\) is False"):
        resolve_device("cuda", cuda_available=False)
    with pytest.raises(ValueError, match=r"train\.device must be one of \('cpu', 'cuda', 'auto'\), got 'gpu'"):
        resolve_device("gpu")


def test_auto_on_a_machine_without_cuda_is_cpu(monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto") == torch.device("cpu")


def test_cuda_unavailable_fails_before_any_work(tmp_path, monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    config = tiny_config()
    config["train"]["device"] = "cuda"
    with pytest.raises(ValueError, match=r"train\.device"):
        train(tmp_path, "run", config)
    assert not (tmp_path / "run").exists() and not (tmp_path / "ck_run").exists()


def test_config_rejects_an_unknown_device():
    with pytest.raises(ConfigError, match=r"train\.device.*'gpu' is not allowed"):
        validate_config({"train": {"device": "gpu"}})
    assert validate_config({})["train"]["device"] == "cpu"


def _tensors(obj):
    if isinstance(obj, torch.Tensor):
        yield obj
    elif isinstance(obj, dict):
        for v in obj.values():
            yield from _tensors(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _tensors(v)


def _assert_cpu_outputs(out_dir, ck_dir):
    """policy.pt and checkpoint.pt hold CPU tensors only, and load with map_location="cpu"."""
    for path in (out_dir / "policy.pt", ck_dir / "checkpoint.pt"):
        data = torch.load(path, map_location="cpu", weights_only=False)
        devices = {t.device.type for t in _tensors(data)}
        assert devices == {"cpu"}, path
        # and without map_location, so evaluation loads it on a machine without a GPU
        data = torch.load(path, weights_only=False)
        assert {t.device.type for t in _tensors(data)} == {"cpu"}, path


@pytest.mark.parametrize("network", ["mlp", "lstm"])
def test_checkpoint_and_policy_hold_cpu_tensors(tmp_path, network):
    train(tmp_path, "run", tiny_config(network=network))
    _assert_cpu_outputs(tmp_path / "run", tmp_path / "ck_run")
    state = torch.load(tmp_path / "ck_run" / "checkpoint.pt", map_location="cpu", weights_only=False)
    assert state["learner"]["generator_device"] == "cpu" and state["rng"]["rollout_torch_device"] == "cpu"
    assert load_policy(tmp_path / "run" / "policy.pt").actor.fc1.weight.device.type == "cpu"


def test_resume_with_another_device_setting_is_accepted(tmp_path, monkeypatch):
    """train.device is not part of the resume check: cpu → auto (= cpu here) continues the same run."""
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    config = tiny_config(generations=4)
    full = train(tmp_path, "full", config)

    with pytest.raises(Killed):
        train(tmp_path, "resumed", config, on_generation=kill_after_second)
    auto = copy.deepcopy(config)
    auto["train"]["device"] = "auto"
    curves_equal(full, train(tmp_path, "resumed", auto))


def cuda_config(network, generations):
    config = tiny_config(network=network, generations=generations)
    config["train"]["device"] = "cuda"
    return config


@pytest.mark.skipif(not CUDA, reason="needs a CUDA GPU: torch.cuda.is_available() is False on this machine")
@pytest.mark.parametrize("network", ["mlp", "lstm"])
def test_two_generations_on_cuda(tmp_path, network):
    curve = train(tmp_path, "run", cuda_config(network, 2))
    assert list(curve["generation"]) == [0, 1]
    assert curve[["q0", "alpha", "critic_loss", "actor_loss"]].notna().all().all()
    _assert_cpu_outputs(tmp_path / "run", tmp_path / "ck_run")
    state = torch.load(tmp_path / "ck_run" / "checkpoint.pt", map_location="cpu", weights_only=False)
    assert state["learner"]["generator_device"] == "cuda" and state["rng"]["rollout_torch_device"] == "cuda"
    policy = load_policy(tmp_path / "run" / "policy.pt")
    assert np.all(np.abs(policy.act(np.zeros(4))) <= 1.0)


@pytest.mark.skipif(not CUDA, reason="needs a CUDA GPU: torch.cuda.is_available() is False on this machine")
def test_a_cuda_checkpoint_resumes_on_cpu(tmp_path):
    config = cuda_config("lstm", 3)

    with pytest.raises(Killed):
        train(tmp_path, "run", config, on_generation=kill_after_second)
    on_cpu = copy.deepcopy(config)
    on_cpu["train"]["device"] = "cpu"
    curve = train(tmp_path, "run", on_cpu)
    assert list(curve["generation"]) == [0, 1, 2] and curve["critic_loss"].notna().all()
    _assert_cpu_outputs(tmp_path / "run", tmp_path / "ck_run")


def test_actor_output_init_scale_zeroes_the_first_mean_action_but_not_the_es_noise_scale():
    from armswing.agent.trainer import Trainer

    default = Trainer(tiny_config(), "normal", 0, stub_factory)
    cfg = tiny_config()
    cfg["agent"]["actor_output_init_scale"] = 0.0
    shrunk = Trainer(validate_config(cfg), "normal", 0, stub_factory)
    mean, _, _ = shrunk.actor(torch.randn(5, 1, 4))
    assert torch.count_nonzero(mean) == 0  # a = 0: the set-point centre
    np.testing.assert_array_equal(shrunk.scale, default.scale)  # ES still explores the head
    # every other tensor starts as in the default run
    for (name, a), b in zip(default.actor.named_parameters(), shrunk.actor.parameters(), strict=True):
        if not name.startswith("mean_head"):
            torch.testing.assert_close(a, b)


@pytest.mark.parametrize("algorithm", ["es_sac", "es"])
def test_antithetic_population_update_trains(tmp_path, algorithm):
    curve = train(tmp_path, "run", tiny_config(algorithm, population_update="antithetic", step_size=0.05))
    assert list(curve["generation"]) == [0, 1] and curve["pop_return_max"].notna().all()
    again = train(tmp_path, "again", tiny_config(algorithm, population_update="antithetic", step_size=0.05))
    curves_equal(curve, again)  # seeded: the same curve twice


def _one_generation_with_fitness(monkeypatch, member0_fitness):
    """An injection trainer's first generation, with member 0's fitness forced to ``member0_fitness``;
    returns (trainer, the generation's params, its mirrored noise, the centre it started from)."""
    from armswing.agent import es as es_mod
    from armswing.agent.trainer import Trainer

    trainer = Trainer(tiny_config(update_scheme="injection", population_update="antithetic", step_size=0.05),
                      "normal", 0, stub_factory)
    trainer.warm_start()
    seen = {}
    sample, evaluate = es_mod.sample_antithetic, trainer.evaluate

    def record_sample(*args, **kw):
        seen["members"], seen["eps"] = sample(*args, **kw)
        return seen["members"], seen["eps"]

    def forced(params, stochastic, obs_mean, obs_var):
        roll, fitness = evaluate(params, stochastic, obs_mean, obs_var)
        seen["params"] = params.copy()
        fitness = fitness.copy()
        fitness[0] = member0_fitness
        seen["fitness"] = fitness
        return roll, fitness

    monkeypatch.setattr(es_mod, "sample_antithetic", record_sample)
    monkeypatch.setattr(trainer, "evaluate", forced)
    start = trainer.es_centre()
    trainer.run_generation()
    return trainer, seen, start


def test_injection_keeps_the_es_step_unless_the_sac_actor_beats_every_member(monkeypatch):
    from armswing.agent import es as es_mod

    trainer, seen, start = _one_generation_with_fitness(monkeypatch, -1e9)  # SAC member loses
    assert trainer.curve[-1]["pop_return_mean"] < -1e8  # the curve saw the forced fitness
    assert trainer.curve[-1]["sac_injected"] == 0.0
    np.testing.assert_array_equal(seen["params"][0], start)  # generation 0: the SAC actor starts at θ_c
    # θ_c moved by the antithetic step on members 1.. only; the SAC actor was then refined away from it
    expected = es_mod.antithetic_step(start, seen["eps"], seen["fitness"][1:], trainer.scale, 0.05,
                                      trainer.es_cfg["top_directions"])
    np.testing.assert_array_equal(trainer.es_centre(), expected)
    assert not np.array_equal(expected, start)
    sac_params = torch.cat([p.detach().reshape(-1) for p in trainer.actor.parameters()]).numpy()
    assert not np.allclose(sac_params, trainer.es_centre())

    trainer, seen, _ = _one_generation_with_fitness(monkeypatch, 1e9)  # SAC member wins: it becomes θ_c
    np.testing.assert_array_equal(trainer.es_centre(), seen["params"][0])
    assert trainer.curve[-1]["sac_injected"] == 1.0


def test_injection_scheme_is_seeded_and_resumes(tmp_path):
    config = tiny_config(generations=4, update_scheme="injection", population_update="antithetic", step_size=0.05)
    full = train(tmp_path, "full", config)
    curves_equal(full, train(tmp_path, "again", config))
    with pytest.raises(Killed):
        train(tmp_path, "resumed", config, on_generation=kill_after_second)
    curves_equal(full, train(tmp_path, "resumed", config))


def test_the_default_es_settings_train_and_log_injections(tmp_path):
    defaults = validate_config({})
    es_keys = ("population_update", "update_scheme", "sigma_init", "sigma_final", "top_directions", "step_size")
    config = tiny_config(network=defaults["agent"]["network"], **{k: defaults["es"][k] for k in es_keys})
    assert config["es"]["update_scheme"] == "injection" and config["agent"]["network"] == "linear"
    curve = train(tmp_path, "run", config)
    assert curve["sac_injected"].isin([0.0, 1.0]).all()
    assert train(tmp_path, "matlab", tiny_config())["sac_injected"].isna().all()  # no gate, no column values


def late_config(generations, steps=30, start=2):
    config = horizon_free_config(generations)
    config["train"].update(late_episode_steps=steps, late_episode_from_generation=start)
    return validate_config(config)


def test_late_episode_cap_switches_at_its_generation(tmp_path):
    from armswing.agent.trainer import Trainer

    trainer = Trainer(late_config(4), "normal", 0, stub_factory)
    assert [trainer.episode_cap(g) for g in range(4)] == [20, 20, 30, 30]  # max_episode_steps 20, then 30
    trainer.warm_start()
    caps = []
    for _ in range(4):
        trainer.run_generation()
        caps.append(trainer.env.max_episode_steps)
    assert caps == [20, 20, 30, 30]
    off = Trainer(horizon_free_config(4), "normal", 0, stub_factory)
    assert [off.episode_cap(g) for g in range(4)] == [20] * 4  # 0 = off




def test_a_late_episode_schedule_that_is_off_adds_no_key():
    from armswing.config import LATE_EPISODE_KEYS, training_settings

    off = training_settings(horizon_free_config(4), "normal")["train"]
    assert not set(LATE_EPISODE_KEYS) & set(off)  # 0 = off: the run is keyed as one without the schedule
    on = training_settings(late_config(4), "normal")["train"]
    assert (on["late_episode_steps"], on["late_episode_from_generation"]) == (30, 2)


def test_the_default_agent_trains_end_to_end_on_the_real_walker(tmp_path):
    """The default config's agent (linear actor, antithetic ES, SAC injection, walk selection, arm curriculum)
    on the MuJoCo BatchWalker, shrunk only in budget: the run is repeatable, its curve is consistent, and the
    returned policy is the walk selection's choice, reproduced by loading policy.pt."""
    defaults = validate_config({})
    assert (defaults["agent"]["network"], defaults["es"]["population_update"], defaults["es"]["update_scheme"],
            defaults["select"]["method"]) == ("linear", "antithetic", "injection", "walk")
    config = validate_config({
        "agent": {"batch_size": 16, "warm_start_steps": 32, "replay_size": 5000},
        "es": {"population_size": 5, "top_directions": 2, "train_epochs": 2},
        "train": {"generations": 3, "max_episode_steps": 20, "checkpoint_every": 1, "walk_probe_every": 1,
                  "walk_restarts": 0, "late_episode_steps": 0, "late_episode_from_generation": 0,
                  "arm_reward_warmup_generations": 1, "arm_reward_ramp_generations": 1},
        "select": {"probe_candidates": 2, "episodes": 2, "horizon_s": 0.5},
    })

    def run(name):
        return run_training(config, "anti_normal", 0, tmp_path / name, tmp_path / f"ck_{name}", progress=False)

    curve = run("a")
    curves_equal(curve, run("b"))  # same config and seed, same run
    for name in ("policy.pt", "learning_curve.parquet", "provenance.json"):
        assert (tmp_path / "a" / name).is_file()
    assert list(curve["generation"]) == [0, 1, 2]
    assert (curve["env_steps"].diff().dropna() > 0).all()
    assert (curve["pop_return_max"] >= curve["pop_return_mean"]).all()
    assert curve["sac_injected"].isin([0.0, 1.0]).all()
    assert curve["probe_walks"].notna().all()  # the walk probe ran every generation
    prov = json.loads((tmp_path / "a" / "provenance.json").read_text())
    chosen = prov["returned_policy"]
    assert chosen["method"] == "walk" and chosen["reevaluation_episodes"] == 2
    assert 0 <= chosen["generation"] <= 2
    a, b = load_policy(tmp_path / "a" / "policy.pt"), load_policy(tmp_path / "b" / "policy.pt")
    assert a.arm_mode == "anti_normal"
    obs = torch.zeros(37).numpy()
    assert (a.act(obs) == b.act(obs)).all() and a.act(obs).shape == (8,)


def test_the_checkpoint_keeps_the_centre_at_every_checkpoint_and_changes_no_number(tmp_path):
    from armswing.agent.checkpoint import load_checkpoint

    config = tiny_config(network="linear", generations=4)
    full = train(tmp_path, "full", config)
    state = load_checkpoint(tmp_path / "ck_full")
    history = state["centre_history"]
    assert [h["generation"] for h in history] == [0, 1, 2, 3]  # checkpoint_every 1
    from armswing.agent.trainer import Trainer

    trainer = Trainer(config, "normal", 0, stub_factory)
    trainer.load_state_dict(state)
    assert np.array_equal(history[-1]["params"], trainer.es_centre())  # θ_c of the last generation
    assert [h["env_steps"] for h in history] == full["env_steps"].tolist()
    assert all(h["obs_mean"].shape == history[0]["obs_mean"].shape for h in history)
    # resumed, the history goes on where it stopped
    with pytest.raises(Killed):
        train(tmp_path, "resumed", config, on_generation=kill_after_second)
    curves_equal(full, train(tmp_path, "resumed", config))
    resumed = load_checkpoint(tmp_path / "ck_resumed")["centre_history"]
    assert [h["generation"] for h in resumed] == [0, 1, 2, 3]
    for a, b in zip(history, resumed, strict=True):
        assert np.array_equal(a["params"], b["params"]) and np.array_equal(a["obs_var"], b["obs_var"])


def test_eta_at_the_recent_pace_doubles_with_the_late_episode_cap():
    from armswing.agent.run import ETA_WINDOW, eta_s

    train = {"max_episode_steps": 400, "late_episode_steps": 800, "late_episode_from_generation": 700}
    # 10 s a generation now (base cap): 150 more at 10 s to generation 700, then 150 at 20 s
    assert eta_s(550, 850, [10.0] * 5, train) == 150 * 10.0 + 150 * 20.0
    assert eta_s(750, 850, [20.0] * 5, train) == 100 * 20.0  # already at the late cap
    assert eta_s(0, 10, [], train) == 0.0
    # only the last ETA_WINDOW generations set the pace
    assert eta_s(0, 1, [100.0] + [1.0] * ETA_WINDOW, {**train, "late_episode_steps": 0}) == 1.0
