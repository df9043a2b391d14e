"""``armswing train``: the ES–SAC generation loop (§3.1–3.2, §4), resumable and seeded.

One generation (``agent.algorithm: es_sac``, ``es.update_scheme: matlab``, the default):
1. The population is the SAC actor θ_c (member 0, the gradient actor, acting stochastically) plus
   N−1 perturbations θ_i = θ_c + ε_i (Eq 3.1) acting deterministically with their mean actions.
2. All N members play ``es.evaluations_per_individual`` episodes each, in lockstep through one
   ``BatchWalker`` (one batched actor call per control step); every transition enters the replay.
3. ES step: fitness = mean episode return; the elites' weighted mix becomes the new θ_c, written
   into the SAC actor (critics untouched, §3.2).
4. SAC phase: ``es.train_epochs`` updates, each one mini-batch used for ``agent.epochs_per_update``
   gradient steps (Table 4's "2 epochs per update"), so 50 × 2 = 100 gradient steps per generation.
   They refine θ_c after the ES step (§3.2: "refine the actor parameters after the ES step").

``agent.algorithm: sac``: N stochastic copies of the SAC actor per generation (same episodes and
env steps as the population), SAC phase, no ES step. ``es``: member 0 = θ_c deterministic, no
gradient updates (the critics stay untrained; q0, α and losses are NaN).

Observation normalisation (``running``): mean/variance over every observation collected so far
(warm start included), frozen for a whole generation (rollouts and updates) and refreshed at the
start of the next; stored with the policy.

Device (``train.device``: cpu | cuda | auto): the SAC learner (networks, target critics, log α,
optimizers, replay batches) and the batched population actor run on it; MuJoCo stepping, the
replay buffer and observation normalisation stay numpy on the CPU, and each control step moves the
population's observations to the device in one transfer (and the actions back in one). Networks
are initialised on the CPU and then moved, so every device starts from the same weights.
Checkpoints and policy.pt hold CPU tensors only; a checkpoint resumes on another device (exactly on
the same device type; across types the learner's and rollout's torch Generators are re-seeded,
since CPU and CUDA Generator states differ). Same-seed determinism is promised on the CPU only.

Returned policy (``select`` section, DEVIATIONS D-walk-13): a hall of fame keeps the 3 individuals
with the best single-episode fitness ever seen under the paper's reward (with their observation
statistics), and a probe archive the ``select.probe_candidates`` walk-probed members with the longest
probe distance. ``select.method: training_return`` re-evaluates the hall of fame and the final θ_c
deterministically, ⌊N/4⌋ episodes of the training horizon each, and saves the best mean return as
policy.pt. ``walk`` rolls every candidate (hall of fame, probe archive, final θ_c) out as walk-check does, from ``select.episodes`` reset-noise draws shared by every candidate:
the most episodes that meet walk-check's flat criterion (no fall, speed, |X|, alternation, the arm
phase the mode asks for) wins, then the most survived, then the longest mean distance (D-walk-20).
"""

from __future__ import annotations

import argparse
import copy
import json
import logging
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from armswing import gait
from armswing.agent import es
from armswing.agent.checkpoint import load_checkpoint, save_checkpoint
from armswing.agent.device import resolve_device, to_cpu
from armswing.agent.networks import (
    Actor,
    PopulationActor,
    TwinCritic,
    get_flat_params,
    set_flat_params,
)
from armswing.agent.policy import OBS_EPS, Policy, normalize_obs, save_policy
from armswing.agent.replay import ReplayBuffer
from armswing.agent.sac import SACLearner, reseed_from_state
from armswing.config import arm_phase_guide_gain, checkpoint_settings
from armswing.io import atomic_write
from armswing.modes import MODE_NAMES, arm_mode
from armswing.provenance import git_state

MODES = MODE_NAMES
ALGORITHMS = ("es_sac", "sac", "es")
UPDATE_SCHEMES = ("matlab", "injection")
HALL_OF_FAME_SIZE = 3
#: select.method walk draws its reset seeds at or above this: walk-check resets with the policy seed
#: (0–4 in the default config), the evaluation and the walk probe with 0
WALK_SELECT_MIN_RESET_SEED = 1000
CURVE_COLUMNS = (
    "generation", "env_steps", "wall_s", "pop_return_mean", "pop_return_max", "elite_return_mean",
    "sac_return", "q0", "alpha", "critic_loss", "actor_loss", "sigma", "mean_episode_steps",
    "probe_vy_mps", "probe_distance_m", "probe_walks", "sac_injected",
)
STREAMS = ("torch_init", "env", "es_noise", "replay", "rollout_torch", "learner_torch")

log = logging.getLogger("armswing.train")

EnvFactory = Callable[[int, int], object]  # (n environments, seed) -> a BatchWalker-like env


def make_batch_walker(config: dict, mode: str, terrain: str = "flat", terrain_seed: int = 0) -> EnvFactory:
    """Factory of ``BatchWalker``s for ``mode`` with the config's env keywords, on flat ground (training,
    §4) unless ``terrain``/``terrain_seed`` name a rough track (``bench/continue_run.py``, D-walk-24)."""
    from armswing.sim.batch import BatchWalker

    def factory(n: int, seed: int):
        return BatchWalker(
            n, arm_mode=mode, terrain=terrain, terrain_seed=terrain_seed,
            max_episode_steps=config["train"]["max_episode_steps"], seed=seed, analysis=False,
            **config["env"],
        )

    return factory


# ------------------------------------------------------------------------------------ rollouts


@dataclass
class Rollout:
    """One episode per environment, stored time-major: obs (T, n, obs_dim) etc.; lengths (n,)."""

    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    next_obs: np.ndarray
    terminated: np.ndarray
    lengths: np.ndarray

    @property
    def returns(self) -> np.ndarray:
        t = np.arange(self.rewards.shape[0])[:, None]
        return np.where(t < self.lengths[None, :], self.rewards, 0.0).sum(0)

    def episode(self, j: int) -> tuple[np.ndarray, ...]:
        n = self.lengths[j]
        return (self.obs[:n, j], self.actions[:n, j], self.rewards[:n, j], self.next_obs[:n, j],
                self.terminated[:n, j])


def reset_env(env, seed: int) -> np.ndarray:
    """Re-seed every member's reset noise (``BatchWalker.seed``), then reset all; obs (n, obs_dim)."""
    env.seed(int(seed))
    return np.asarray(env.reset(), np.float32)


def rollout(
    env,
    reset_seed: int,
    max_steps: int,
    act_dim: int,
    actor: PopulationActor | None,
    obs_mean: np.ndarray | None,
    obs_var: np.ndarray | None,
    stochastic: np.ndarray | None = None,
    generator: torch.Generator | None = None,
    random_rng: np.random.Generator | None = None,
) -> Rollout:
    """Run every environment of ``env`` for one episode in lockstep.

    ``actor`` has one member per environment (None: uniform random actions from ``random_rng``);
    observations go to ``actor.device`` once per control step, actions come back as numpy.
    Rows with ``stochastic[j]`` sample a ~ tanh(N(μ, σ²)) with ``generator`` (a Generator of
    ``actor.device``), the others act
    tanh(μ). ``obs_mean``/``obs_var`` are (obs_dim,) or per environment (n, obs_dim).
    Environments that finished keep being stepped (lockstep) but their data is ignored.
    """
    obs = reset_env(env, reset_seed)
    n, obs_dim = obs.shape
    bufs = {
        "obs": np.zeros((max_steps, n, obs_dim), np.float32),
        "actions": np.zeros((max_steps, n, act_dim), np.float32),
        "rewards": np.zeros((max_steps, n), np.float32),
        "next_obs": np.zeros((max_steps, n, obs_dim), np.float32),
        "terminated": np.zeros((max_steps, n), np.float32),
    }
    lengths = np.full(n, max_steps, np.int64)
    alive = np.ones(n, bool)
    state = actor.initial_state() if actor is not None else None
    device = actor.device if actor is not None else torch.device("cpu")
    stochastic_t = torch.as_tensor(stochastic if stochastic is not None else np.zeros(n, bool), device=device)
    any_stochastic = bool(stochastic_t.any())
    for t in range(max_steps):
        if actor is None:
            actions = random_rng.uniform(-1.0, 1.0, (n, act_dim)).astype(np.float32)
        else:
            x = torch.from_numpy(normalize_obs(obs, obs_mean, obs_var)).to(device)  # one transfer
            mean, log_std, state = actor(x, state)
            if any_stochastic:
                noise = torch.randn(mean.shape, generator=generator, device=device)
                mean = torch.where(stochastic_t[:, None], mean + log_std.exp() * noise, mean)
            actions = torch.tanh(mean).cpu().numpy()
        next_obs, reward, terminated, truncated, _ = env.step(actions)
        bufs["obs"][t] = obs
        bufs["actions"][t] = getattr(env, "applied_actions", actions)  # with the arm-phase guide: what acted
        bufs["rewards"][t] = reward
        bufs["next_obs"][t] = next_obs
        bufs["terminated"][t] = terminated
        done = alive & (np.asarray(terminated) | np.asarray(truncated))
        lengths[done] = t + 1
        alive &= ~done
        if not alive.any():
            break
        obs = np.asarray(next_obs, np.float32)
    steps = int(lengths.max())
    return Rollout(**{k: v[:steps] for k, v in bufs.items()}, lengths=lengths)


# ------------------------------------------------------------------------------------ trainer


def probe_archive_rank(candidate: dict) -> tuple:
    """Sort key of the probe archive: probes that met the flat criterion first, then the longest probe
    distance, then the earlier generation."""
    distance = candidate["probe_distance_m"]
    return (-candidate["probe_walks"], -(distance if np.isfinite(distance) else -np.inf), candidate["generation"])


def select_best(returns: np.ndarray, survived: np.ndarray | None = None, walked: np.ndarray | None = None) -> int:
    """Index of the returned policy: the highest mean return (``returns``: any score, higher is
    better); with ``survived`` (fraction of the re-evaluation episodes that reached the horizon) the
    most survived first; with ``walked`` (fraction that met walk-check's flat criterion) the most
    walked before that. A remaining tie goes to the first candidate."""
    keys = [np.asarray(k, float) for k in (walked, survived) if k is not None] + [np.asarray(returns, float)]
    top = np.arange(len(keys[-1]))
    for key in keys:
        top = top[key[top] == key[top].max()]
    return int(top[0])


def _seed_int(seq: np.random.SeedSequence) -> int:
    return int(seq.generate_state(1, np.uint64)[0] % (2**63 - 1))


def arm_reward_scale_at(generation: int, warmup: int, ramp: int) -> float:
    """Arm-reward curriculum: the factor on w_a1 and w_a2 (Table 2) in generation ``generation``.

    0 for the first ``warmup`` generations, then ``ramp`` generations rising in equal steps,
    (g − warmup + 1)/(ramp + 1), then 1 (the paper's weights) from generation warmup + ramp on.
    ``warmup = 0`` and ``ramp = 0`` (the default) is the paper's reward throughout. Set in absolute
    generations, so it does not depend on ``train.generations`` (paper/DEVIATIONS.md, D-walk-12).
    """
    if warmup < 0 or ramp < 0:
        raise ValueError(f"train.arm_reward_warmup_generations and train.arm_reward_ramp_generations must be "
                         f">= 0, got {warmup!r} and {ramp!r}")
    if generation < warmup:
        return 0.0
    if generation >= warmup + ramp:
        return 1.0
    return (generation - warmup + 1) / (ramp + 1)


def arm_guide_factor_at(generation: int, warmup: int, fade: int) -> float:
    """Arm-phase guide (D-walk-22): the factor on ``train.arm_phase_guide_gain`` in generation ``generation``.

    1 through the arm-reward warm-up (generations 0 … warmup − 1), then ``fade`` generations falling in
    equal steps, 1 − (g − warmup + 1)/(fade + 1), then 0 from generation warmup + fade on: the complement
    of :func:`arm_reward_scale_at` with ``fade`` as its ramp.
    """
    if fade < 0:
        raise ValueError(f"train.arm_phase_guide_fade_generations must be >= 0, got {fade!r}")
    return 1.0 - arm_reward_scale_at(generation, warmup, fade)


class Trainer:
    """State of one training run (mode × seed); ``run_generation`` advances it by one generation."""

    def __init__(self, config: dict, mode: str, seed: int, env_factory: EnvFactory) -> None:
        arm_mode(mode)  # ValueError naming the allowed modes
        agent, es_cfg, train = config["agent"], config["es"], config["train"]
        if agent["algorithm"] not in ALGORITHMS:
            raise ValueError(f"agent.algorithm must be one of {ALGORITHMS}, got {agent['algorithm']!r}")
        if es_cfg["update_scheme"] not in UPDATE_SCHEMES:
            raise ValueError(f"es.update_scheme must be one of {UPDATE_SCHEMES}, got {es_cfg['update_scheme']!r}")
        if es_cfg["population_update"] not in es.POPULATION_UPDATES:
            raise ValueError(f"es.population_update must be one of {es.POPULATION_UPDATES}, "
                             f"got {es_cfg['population_update']!r}")
        self.config, self.mode, self.seed = config, mode, int(seed)
        self.agent_cfg, self.es_cfg, self.train_cfg = agent, es_cfg, train
        self.algorithm = agent["algorithm"]
        # injection: θ_c is a vector of its own, the SAC actor only a candidate member (es_sac only)
        self.injection = es_cfg["update_scheme"] == "injection" and self.algorithm == "es_sac"
        self.n_members = es_cfg["population_size"]
        self.evals = es_cfg["evaluations_per_individual"]
        self.max_steps = train["max_episode_steps"]
        self.episode_steps = self.max_steps  # this generation's cap (train.late_episode_steps, D-walk-21)
        self.generations = train["generations"]
        self.device = resolve_device(train["device"])

        streams = dict(zip(STREAMS, np.random.SeedSequence(self.seed).spawn(len(STREAMS)), strict=True))
        self.env_rng = np.random.default_rng(streams["env"])
        self.es_rng = np.random.default_rng(streams["es_noise"])
        self.replay_rng = np.random.default_rng(streams["replay"])
        self.rollout_gen = torch.Generator(device=self.device).manual_seed(_seed_int(streams["rollout_torch"]))
        learner_gen = torch.Generator(device=self.device).manual_seed(_seed_int(streams["learner_torch"]))

        self.env_factory = env_factory
        self.env = env_factory(self.n_members * self.evals, _seed_int(streams["env"]))
        obs0 = reset_env(self.env, 0)
        self.obs_dim = obs0.shape[1]
        self.act_dim = int(self.env.act_dim)

        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(_seed_int(streams["torch_init"]))
            self.actor = self._new_actor()
            critic = TwinCritic(self.obs_dim, self.act_dim, agent["hidden_size"], agent["lstm_hidden_size"],
                                agent["network"])
        self.scale = es.parameter_scale([p.detach().numpy() for p in self.actor.parameters()],
                                        es_cfg["sigma_scale"])
        # Shrink the mean head after the ES noise scale is fixed (so ES still explores the head at the
        # default init's scale): the initial mean action is then ~0, i.e. hold the set-point centre.
        with torch.no_grad():
            self.actor.mean_head.weight.mul_(agent["actor_output_init_scale"])
            self.actor.mean_head.bias.mul_(agent["actor_output_init_scale"])
        # the shoulders' action dims (none in fixed mode): the arm-phase guide acts on them
        self.arm_dims = [j for j, name in enumerate(getattr(self.env, "joint_names", [])) if name.endswith("shoulder")]
        # θ_c under injection (``es_centre``); the other schemes read θ_c from the SAC actor
        self.centre = get_flat_params(self.actor).numpy().copy()
        self.actor.to(self.device)  # initialised on the CPU: the same weights on every device
        critic.to(self.device)
        self.learner = None
        if self.algorithm != "es":
            self.learner = SACLearner(
                self.actor, critic, gamma=agent["gamma"], polyak_tau=agent["polyak_tau"],
                actor_lr=agent["actor_lr"], critic_lr=agent["critic_lr"], alpha_lr=agent["alpha_lr"],
                grad_clip_norm=agent["grad_clip_norm"], weight_decay=agent["weight_decay"],
                initial_alpha=agent["initial_alpha"],
                target_entropy=agent["target_entropy_per_action"] * self.act_dim, generator=learner_gen,
            )
        # es needs no transitions, only observation statistics
        capacity = (agent["replay_size"] if self.learner is not None
                    else max(self.max_steps, train["late_episode_steps"]))
        self.replay = ReplayBuffer(capacity, self.obs_dim, self.act_dim)
        self.recurrent = agent["network"] == "lstm"
        self.seq_len = agent["sequence_length"] if self.recurrent else 1
        self.burn_in = agent["burn_in"] if self.recurrent else 0
        self.next_generation = 0
        self.env_steps = 0
        self.wall_s = 0.0
        self.curve: list[dict] = []
        self.hall_of_fame: list[dict] = []
        self.probe_archive: list[dict] = []  # walk-probed members: extra candidates for select.method walk
        self.warm_started = False
        self.time_to_walk: dict | None = None  # first generation whose walk probe met the flat criterion

    def _new_actor(self) -> Actor:
        """A fresh actor on the CPU (the trainer moves its own SAC actor to ``train.device``)."""
        a = self.agent_cfg
        return Actor(self.obs_dim, self.act_dim, a["hidden_size"], a["lstm_hidden_size"], a["network"],
                     a["log_std_min"], a["log_std_max"])

    # ------------------------------------------------------------------ pieces
    def obs_stats(self) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The frozen normalisation for the coming generation (None, None when disabled)."""
        if self.agent_cfg["obs_normalization"] == "none":
            return None, None
        return self.replay.obs_mean, self.replay.obs_var

    def _store(self, roll: Rollout) -> None:
        for j in range(roll.lengths.size):
            ep = roll.episode(j)
            if self.learner is not None:
                self.replay.add_episode(*ep)
            else:
                self.replay.update_obs_stats(ep[0])
        self.env_steps += int(roll.lengths.sum())

    def warm_start(self) -> None:
        """``agent.warm_start_steps`` uniform random-action steps into the replay (Table 4), rewarded
        as the first generation is (the arm-reward curriculum's generation-0 weights)."""
        self._apply_arm_reward_scale(self.next_generation)
        collected = 0
        while collected < self.agent_cfg["warm_start_steps"]:
            roll = rollout(self.env, int(self.env_rng.integers(2**31)), self.max_steps, self.act_dim, None,
                           None, None, random_rng=self.env_rng)
            self._store(roll)
            collected += int(roll.lengths.sum())
        self.warm_started = True

    def _batch(self, obs_mean, obs_var) -> dict[str, torch.Tensor]:
        """A replay mini-batch (sampled with numpy on the CPU) as tensors on ``train.device``."""
        b = self.replay.sample(self.agent_cfg["batch_size"], self.replay_rng, self.seq_len, self.burn_in)
        b["obs_seq"] = normalize_obs(b["obs_seq"], obs_mean, obs_var)
        return {k: torch.from_numpy(b[k]).to(self.device)
                for k in ("obs_seq", "actions", "rewards", "terminated", "mask")}

    def sac_phase(self, obs_mean, obs_var) -> list[dict]:
        """``es.train_epochs`` mini-batches × ``agent.epochs_per_update`` gradient steps each."""
        if self.learner is None or len(self.replay) < self.agent_cfg["batch_size"]:
            return []
        stats = []
        for _ in range(self.es_cfg["train_epochs"]):
            batch = self._batch(obs_mean, obs_var)
            for _ in range(self.agent_cfg["epochs_per_update"]):
                stats.append(self.learner.update(batch))
        return stats

    def sigma(self, generation: int) -> float:
        e = self.es_cfg
        return es.sigma_at(generation, self.generations, e["sigma_init"], e["sigma_final"], e["sigma_schedule"])

    def evaluate(self, params: np.ndarray, stochastic: np.ndarray, obs_mean, obs_var) -> tuple[Rollout, np.ndarray]:
        """Roll out every member (rows of ``params``) ``evaluations_per_individual`` times; fitness (N,)."""
        rep = self.evals
        pop = PopulationActor(self.actor, torch.from_numpy(np.repeat(params, rep, axis=0)))
        roll = rollout(self.env, int(self.env_rng.integers(2**31)), self.episode_steps, self.act_dim, pop,
                       obs_mean, obs_var, np.repeat(stochastic, rep), self.rollout_gen)
        return roll, roll.returns.reshape(-1, rep).mean(1)

    # ------------------------------------------------------------------ one generation
    def arm_reward_scale(self, generation: int) -> float:
        """This generation's factor on the arm reward weights (always 1 in fixed mode: no arm terms)."""
        if not arm_mode(self.mode).shoulders_actuated:
            return 1.0
        t = self.train_cfg
        return arm_reward_scale_at(generation, t["arm_reward_warmup_generations"], t["arm_reward_ramp_generations"])

    def _apply_arm_reward_scale(self, generation: int) -> float:
        """Set this generation's arm reward weights (scale × Table 2's w_a1, w_a2) on the population's env."""
        scale = self.arm_reward_scale(generation)
        weights = getattr(getattr(self.env, "core", None), "weights", None)
        if weights is not None:
            for key in ("arm_antiphase_weight", "arm_symmetry_weight"):
                weights[key] = scale * self.config["env"][key]
        return scale

    def arm_guide_gain(self, generation: int) -> float:
        """This generation's arm-phase guide gain (D-walk-22): this mode's ``train.arm_phase_guide_gain``
        × :func:`arm_guide_factor_at`; 0 in fixed mode and when the mode's gain is 0."""
        t = self.train_cfg
        gain = arm_phase_guide_gain(t, self.mode) if self.arm_dims else 0.0
        if not gain:
            return 0.0
        return gain * arm_guide_factor_at(generation, t["arm_reward_warmup_generations"],
                                          t["arm_phase_guide_fade_generations"])

    def _apply_arm_guide(self, generation: int) -> float:
        """Set this generation's arm-phase guide on the population's env (``BatchWalker.guide_arms``)."""
        gain = self.arm_guide_gain(generation)
        guide = getattr(self.env, "guide_arms", None)
        if guide is not None:
            guide(gain)
        return gain

    def candidate_policy(self, params: np.ndarray, obs_mean, obs_var) -> Policy:
        """A deterministic Policy of one parameter vector and its observation statistics (the walk
        probe's, select.method walk's); the global torch stream does not move."""
        with torch.random.fork_rng(devices=[]):  # a fresh actor's init must not move the global stream
            actor = self._new_actor()
        set_flat_params(actor, torch.from_numpy(params))
        return Policy(actor, obs_mean, obs_var, {"arm_mode": self.mode})

    def walk_probe(self, params: np.ndarray, obs_mean, obs_var) -> dict:
        """Issue 4's flat criterion on one parameter vector: a deterministic rollout of
        ``walk_check.flat_horizon_s`` on flat ground (the same rollout ``armswing walk-check`` does)."""
        crit = self.config["walk_check"]
        policy = self.candidate_policy(params, obs_mean, obs_var)
        r, _ = gait.rollout_policy(policy, self.mode, 0, "flat", 0,
                              self.config["env"], crit["flat_horizon_s"],
                              contact_debounce_s=self.config["metrics"]["contact_debounce_s"])
        return {"probe_vy_mps": r.mean_vy_mps, "probe_distance_m": r.distance_m,
                "probe_walks": float(gait.flat_passes(r, crit))}

    def es_centre(self) -> np.ndarray:
        """θ_c: the SAC actor's parameters, except under ``update_scheme: injection`` (es_sac), where
        θ_c is kept apart and the SAC actor is a candidate that replaces it only by beating every member."""
        if self.injection:
            return self.centre.copy()
        return get_flat_params(self.actor).numpy()

    def budget_spent(self) -> bool:
        """True once ``train.max_env_steps`` (0 = no limit) environment steps have been collected."""
        cap = self.train_cfg["max_env_steps"]
        return bool(cap) and self.env_steps >= cap

    def episode_cap(self, generation: int) -> int:
        """Generation ``generation``'s training episode cap: ``train.late_episode_steps`` from
        ``train.late_episode_from_generation`` on, when set, else ``train.max_episode_steps``."""
        t = self.train_cfg
        late = t["late_episode_steps"]
        return late if late and generation >= t["late_episode_from_generation"] else self.max_steps

    def _apply_episode_cap(self, generation: int) -> None:
        self.episode_steps = self.episode_cap(generation)
        self.env.max_episode_steps = self.episode_steps

    def run_generation(self) -> dict:
        g = self.next_generation
        t0 = time.perf_counter()
        self._apply_episode_cap(g)
        arm_scale = self._apply_arm_reward_scale(g)
        guided = self._apply_arm_guide(g)
        noise_scale = self.scale
        obs_mean, obs_var = self.obs_stats()
        n = self.n_members
        centre = self.es_centre()
        sigma = self.sigma(g) if self.algorithm != "sac" else float("nan")
        stochastic = np.zeros(n, bool)
        updates: list[dict] = []
        antithetic = self.es_cfg["population_update"] == "antithetic"
        injected = 0.0 if self.injection and antithetic else float("nan")  # weighted mixing has no gate

        if self.algorithm == "sac":
            params = np.repeat(centre[None], n, axis=0)
            stochastic[:] = True
        else:
            if antithetic:  # mirrored pairs around θ_c; member 0 stays θ_c (the SAC actor for es_sac)
                members, eps = es.sample_antithetic(centre, sigma, noise_scale, n - 1, self.es_rng)
            else:
                members = es.sample_population(centre, sigma, noise_scale, n - 1, self.es_rng)
            params = np.concatenate([centre[None], members])
            if self.algorithm == "es_sac":
                stochastic[0] = True
                if self.injection:  # member 0: the SAC actor, refined from the last θ_c
                    params[0] = get_flat_params(self.actor).numpy()

        roll, fitness = self.evaluate(params, stochastic, obs_mean, obs_var)
        self._store(roll)

        elite_idx = es.elite_indices(fitness, self.es_cfg["elite_fraction"])
        if self.algorithm != "sac":
            if antithetic:  # ES step: a mirrored finite-difference step
                new_centre = es.antithetic_step(centre, eps, fitness[1:], noise_scale, self.es_cfg["step_size"],
                                                self.es_cfg["top_directions"])
                if self.injection and fitness[0] > fitness[1:].max():  # the SAC actor beat every ES member
                    new_centre = params[0].copy()
                    injected = 1.0
            else:  # ES step: the elites' weighted mix becomes θ_c
                new_centre = es.weighted_mixing(params, fitness, self.es_cfg["elite_fraction"],
                                                self.es_cfg["elite_weighting"])
            set_flat_params(self.actor, torch.from_numpy(new_centre))  # the SAC actor restarts from θ_c
            if self.injection:
                self.centre = np.asarray(new_centre, np.float32).copy()
        if self.algorithm in ("sac", "es_sac"):
            updates += self.sac_phase(obs_mean, obs_var)

        if arm_scale == 1.0 and not guided:  # reshaped or guided: not the paper's task
            self._update_hall_of_fame(params, fitness, g, obs_mean, obs_var)
        sac_return = float("nan")
        if self.algorithm == "sac":
            sac_return = float(fitness.mean())
        elif self.algorithm == "es_sac":
            sac_return = float(fitness[0])
        q0 = float("nan")
        if self.learner is not None and updates:
            obs0 = roll.obs[0, :: self.evals][:1]  # member 0's first episode start
            q0 = self.learner.q0(torch.from_numpy(normalize_obs(obs0, obs_mean, obs_var)))

        def mean_of(key):
            return float(np.mean([u[key] for u in updates])) if updates else float("nan")

        probe = {"probe_vy_mps": float("nan"), "probe_distance_m": float("nan"), "probe_walks": float("nan")}
        every = self.train_cfg["walk_probe_every"]
        if every and (g + 1) % every == 0:  # the generation's best member
            best = int(np.argmax(fitness))
            probe = self.walk_probe(params[best], obs_mean, obs_var)
            if arm_scale == 1.0 and not guided:
                self._update_probe_archive(params[best], fitness[best], g, best, probe, obs_mean, obs_var)
        self.wall_s += time.perf_counter() - t0
        if probe["probe_walks"] == 1.0 and self.time_to_walk is None:
            self.time_to_walk = {"generation": g, "wall_s": self.wall_s, "env_steps": self.env_steps,
                                 "vy_mps": probe["probe_vy_mps"]}
            log.info(f"walks: generation {g + 1}'s best member met the flat criterion after {self.wall_s:.0f} s "
                     f"({self.env_steps} env steps, V_y {probe['probe_vy_mps']:.2f} m/s)")
        row = {
            "generation": g, "env_steps": self.env_steps, "wall_s": self.wall_s,
            "pop_return_mean": float(fitness.mean()), "pop_return_max": float(fitness.max()),
            "elite_return_mean": float(fitness[elite_idx].mean()), "sac_return": sac_return, "q0": q0,
            "alpha": self.learner.alpha if self.learner is not None else float("nan"),
            "critic_loss": mean_of("critic_loss"), "actor_loss": mean_of("actor_loss"), "sigma": sigma,
            "mean_episode_steps": float(roll.lengths.mean()), **probe,
            "sac_injected": injected,
        }
        self.curve.append(row)
        self.next_generation = g + 1
        return row

    @staticmethod
    def _candidate(params, fitness, generation, member, obs_mean, obs_var, **extra) -> dict:
        """A returned-policy candidate: copies of its parameters and observation statistics."""
        return {
            "fitness": float(fitness), "generation": generation, "member": member, "params": params.copy(),
            "obs_mean": None if obs_mean is None else obs_mean.copy(),
            "obs_var": None if obs_var is None else obs_var.copy(), **extra,
        }

    def _update_hall_of_fame(self, params, fitness, generation, obs_mean, obs_var) -> None:
        b = int(np.argmax(fitness))
        self.hall_of_fame.append(self._candidate(params[b], fitness[b], generation, b, obs_mean, obs_var))
        self.hall_of_fame.sort(key=lambda c: (-c["fitness"], c["generation"]))
        del self.hall_of_fame[HALL_OF_FAME_SIZE:]

    def _update_probe_archive(self, params, fitness, generation, member, probe, obs_mean, obs_var) -> None:
        keep = self.config["select"]["probe_candidates"]
        if not keep:
            return
        self.probe_archive.append(self._candidate(
            params, fitness, generation, member, obs_mean, obs_var,
            probe_distance_m=float(probe["probe_distance_m"]), probe_walks=float(probe["probe_walks"])))
        self.probe_archive.sort(key=probe_archive_rank)
        del self.probe_archive[keep:]

    # ------------------------------------------------------------------ the returned policy
    def returned_policy_candidates(self, with_probes: bool) -> list[dict]:
        """What the returned policy is chosen among: the hall of fame, the probe archive (``with_probes``)
        and the final θ_c, each with its ``source``."""
        obs_mean, obs_var = self.obs_stats()
        final = {"fitness": float("nan"), "generation": self.next_generation - 1, "member": -1,
                 "params": self.es_centre(), "obs_mean": obs_mean, "obs_var": obs_var, "source": "final_centre"}
        return ([{**c, "source": "hall_of_fame"} for c in self.hall_of_fame]
                + ([{**c, "source": "probe_archive"} for c in self.probe_archive] if with_probes else [])
                + [final])

    def select_returned_policy(self) -> tuple[Actor, dict]:
        """The returned policy among the run's candidates, by ``select.method`` (module docstring)."""
        sel = self.config["select"]
        cands = self.returned_policy_candidates(with_probes=sel["method"] != "training_return")
        if sel["method"] == "walk":
            return self._select_by_walk(cands)
        reps, steps = max(1, self.n_members // 4), self.max_steps
        env = self.env_factory(len(cands) * reps, int(self.env_rng.integers(2**31)))
        env.max_episode_steps = steps
        params = np.repeat(np.stack([c["params"] for c in cands]), reps, axis=0)
        dim = self.obs_dim

        def stat(key, fill):
            return np.repeat(np.stack([c[key] if c[key] is not None else np.full(dim, fill, np.float32)
                                       for c in cands]), reps, axis=0)

        norm = self.agent_cfg["obs_normalization"] != "none"
        roll = rollout(env, int(self.env_rng.integers(2**31)), steps, self.act_dim,
                       PopulationActor(self.actor, torch.from_numpy(params)),
                       stat("obs_mean", 0.0) if norm else None, stat("obs_var", 1.0 - OBS_EPS) if norm else None)
        scores = roll.returns.reshape(len(cands), reps).mean(1)
        survived = (roll.lengths >= steps).reshape(len(cands), reps).mean(1)
        best = select_best(scores)
        chosen = cands[best]
        actor = self._new_actor()
        set_flat_params(actor, torch.from_numpy(chosen["params"]))
        info = {
            "method": sel["method"], "chosen": chosen["source"],
            "generation": int(chosen["generation"]), "member": int(chosen["member"]),
            "training_fitness": chosen["fitness"], "reevaluation_return_mean": float(scores[best]),
            "reevaluation_survived_fraction": float(survived[best]),
            "reevaluation_episodes": reps, "reevaluation_steps": steps,
            "candidates": [{"source": c["source"], "generation": int(c["generation"]),
                            "return_mean": float(sc), "survived_fraction": float(sv)}
                           for c, sc, sv in zip(cands, scores, survived, strict=True)],
        }
        self.returned_obs_stats = (chosen["obs_mean"], chosen["obs_var"])
        return actor, info

    def _select_by_walk(self, cands: list[dict]) -> tuple[Actor, dict]:
        """``select.method: walk``: every candidate rolled out from the same ``select.episodes``
        reset-noise draws (seeds ≥ WALK_SELECT_MIN_RESET_SEED, never walk-check's or the evaluation's),
        ``select.horizon_s`` on flat ground, the rollout walk-check does; the most episodes that meet
        walk-check's flat criterion wins, then the most that reach the horizon, then the longest mean
        distance."""
        sel = self.config["select"]
        crit = {**self.config["walk_check"], "flat_horizon_s": sel["horizon_s"]}
        resets = [int(r) for r in self.env_rng.integers(WALK_SELECT_MIN_RESET_SEED, 2**31, size=sel["episodes"])]
        walked, survived, distance = [], [], []
        for c in cands:
            policy = self.candidate_policy(c["params"], c["obs_mean"], c["obs_var"])
            rolls = [gait.rollout_policy(policy, self.mode, r, "flat", 0, self.config["env"], sel["horizon_s"],
                                    contact_debounce_s=self.config["metrics"]["contact_debounce_s"])[0]
                     for r in resets]
            walked.append(float(np.mean([gait.flat_passes(r, crit) for r in rolls])))
            survived.append(float(np.mean([not r.fell and r.duration_s >= sel["horizon_s"] - 1e-6 for r in rolls])))
            distance.append(float(np.mean([r.distance_m for r in rolls])))
        best = select_best(distance, survived, walked)
        chosen = cands[best]
        actor = self._new_actor()
        set_flat_params(actor, torch.from_numpy(chosen["params"]))
        info = {
            "method": "walk", "chosen": chosen["source"],
            "generation": int(chosen["generation"]), "member": int(chosen["member"]),
            "training_fitness": chosen["fitness"], "reevaluation_walk_fraction": walked[best],
            "reevaluation_survived_fraction": survived[best], "reevaluation_distance_mean_m": distance[best],
            "reevaluation_episodes": len(resets), "reevaluation_steps": int(round(sel["horizon_s"] / self.config["env"]["control_dt_s"])),
            "reevaluation_reset_seeds": resets,
            "candidates": [{"source": c["source"], "generation": int(c["generation"]), "walk_fraction": w,
                            "survived_fraction": sv, "distance_mean_m": d}
                           for c, w, sv, d in zip(cands, walked, survived, distance, strict=True)],
        }
        self.returned_obs_stats = (chosen["obs_mean"], chosen["obs_var"])
        return actor, info

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Everything the next generation depends on, with every tensor on the CPU."""
        return to_cpu({
            "config": self.config, "mode": self.mode, "seed": self.seed,
            "next_generation": self.next_generation, "env_steps": self.env_steps, "wall_s": self.wall_s,
            "curve": copy.deepcopy(self.curve), "hall_of_fame": copy.deepcopy(self.hall_of_fame),
            "probe_archive": copy.deepcopy(self.probe_archive),
            "warm_started": self.warm_started, "time_to_walk": copy.deepcopy(self.time_to_walk),
            "actor": self.actor.state_dict(),
            "learner": self.learner.state_dict() if self.learner is not None else None,
            "es": {"scale": self.scale.copy(), "centre": self.centre.copy()},
            "replay": self.replay.state_dict(),
            "rng": {
                "env": self.env_rng.bit_generator.state, "es_noise": self.es_rng.bit_generator.state,
                "replay": self.replay_rng.bit_generator.state, "rollout_torch": self.rollout_gen.get_state(),
                "rollout_torch_device": self.rollout_gen.device.type, "torch_global": torch.get_rng_state(),
            },
        })

    def load_state_dict(self, state: dict) -> None:
        """Resume from ``state``; its config must match this run's on :func:`armswing.config.checkpoint_settings`."""
        for key, mine, theirs in (("config", checkpoint_settings(self.config, self.mode),
                                   checkpoint_settings(state["config"], self.mode)),
                                  ("mode", self.mode, state["mode"]), ("seed", self.seed, state["seed"])):
            if theirs != mine:
                raise ValueError(f"the checkpoint was written with a different {key}; delete the checkpoint "
                                 "folder or pass another --checkpoint-dir")
        if state["next_generation"] > self.generations:
            raise ValueError(f"train.generations is {self.generations} but the checkpoint has already run "
                             f"{state['next_generation']} generations; a run can be extended, not shortened: raise "
                             "train.generations or pass another --checkpoint-dir")
        self.next_generation, self.env_steps, self.wall_s = state["next_generation"], state["env_steps"], state["wall_s"]
        self.curve, self.hall_of_fame = copy.deepcopy(state["curve"]), copy.deepcopy(state["hall_of_fame"])
        self.probe_archive = copy.deepcopy(state.get("probe_archive", []))
        self.warm_started = state["warm_started"]
        self.time_to_walk = copy.deepcopy(state.get("time_to_walk"))
        self.actor.load_state_dict(state["actor"])
        if self.learner is not None:
            self.learner.load_state_dict(state["learner"])
        self.scale = state["es"]["scale"].copy()
        self.centre = state["es"]["centre"].copy()
        self.replay.load_state_dict(state["replay"])
        rng = state["rng"]
        self.env_rng.bit_generator.state = rng["env"]
        self.es_rng.bit_generator.state = rng["es_noise"]
        self.replay_rng.bit_generator.state = rng["replay"]
        saved_device = rng.get("rollout_torch_device", "cpu")
        if saved_device == self.rollout_gen.device.type:
            self.rollout_gen.set_state(rng["rollout_torch"])
        else:  # CPU and CUDA Generator states differ: continue on a stream derived from the saved one
            self.rollout_gen.manual_seed(reseed_from_state(rng["rollout_torch"]))
            log.warning(f"checkpoint written on {saved_device}, resuming on {self.device}: torch noise streams "
                        "re-seeded, so the run continues but not bit-identically to an uninterrupted one")
        torch.set_rng_state(rng["torch_global"])


# ------------------------------------------------------------------------------------ outputs


def provenance(config: dict, command: list[str]) -> dict:
    """git SHA, dirty flag, package versions, the resolved config and the command."""
    versions = {}
    for pkg in ("armswing", "torch", "numpy", "mujoco", "gymnasium", "pandas", "pyarrow"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    git = git_state()
    return {
        "git_sha": git["sha"], "git_dirty": git["dirty"],
        "python": platform.python_version(), "packages": versions, "config": config, "command": command,
    }


def curve_frame(rows: list[dict]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=list(CURVE_COLUMNS))
    df = df.astype({c: "float64" for c in CURVE_COLUMNS if c not in ("generation", "env_steps")})
    return df.astype({"generation": "int64", "env_steps": "int64"})


def _setup_logging(log_path: Path | None, progress: bool) -> list[logging.Handler]:
    handlers: list[logging.Handler] = []
    if progress:
        handlers.append(logging.StreamHandler(sys.stderr))
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path))
    for h in handlers:
        h.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
        log.addHandler(h)
    log.setLevel(logging.INFO)
    log.propagate = False
    return handlers


def _progress_line(row: dict, generations: int, wall_session: float, done_session: int) -> str:
    eta = (generations - row["generation"] - 1) * wall_session / max(done_session, 1)
    return (f"gen {row['generation'] + 1}/{generations} | pop mean {row['pop_return_mean']:.3f} "
            f"max {row['pop_return_max']:.3f} | sac {row['sac_return']:.3f} | sigma {row['sigma']:.4f} | "
            f"steps {row['env_steps']} | ETA {time.strftime('%H:%M:%S', time.gmtime(eta))}")


#: attempt k of a run with ``train.walk_restarts`` trains with seed ``seed + ATTEMPT_SEED_STRIDE * k`` (D-walk-23)
ATTEMPT_SEED_STRIDE = 1000


def attempt_seed(seed: int, attempt: int) -> int:
    """The training seed of attempt ``attempt`` (0 = the run itself) of policy seed ``seed``."""
    return int(seed) + ATTEMPT_SEED_STRIDE * int(attempt)


def attempt_dir(folder: Path, attempt: int) -> Path:
    """Attempt ``attempt``'s checkpoint folder inside the run's: the run's own for attempt 0."""
    return Path(folder) if attempt == 0 else Path(folder) / f"attempt{attempt}"


def walk_restarts(config: dict) -> int:
    """How many fresh attempts a run may add after the first (``train.walk_restarts``, D-walk-23); 0
    under an env-step budget (``train.max_env_steps``: the ablation), which binds a run, not an attempt."""
    t = config["train"]
    restarts = int(t.get("walk_restarts", 0))
    if t["max_env_steps"]:
        return 0
    if restarts and not t["walk_probe_every"]:
        raise ValueError(f"train.walk_restarts ({restarts}) needs the walk probe: set train.walk_probe_every > 0 "
                         "(or train.walk_restarts: 0)")
    if restarts and any(int(s) >= ATTEMPT_SEED_STRIDE for s in config.get("seeds", [])):
        raise ValueError(f"train.walk_restarts > 0 trains attempt k with seed + {ATTEMPT_SEED_STRIDE}·k: seeds must be "
                         f"below {ATTEMPT_SEED_STRIDE}, got seeds {config['seeds']}")
    return restarts


def attempt_rank(attempt: dict) -> tuple:
    """Best first among attempts none of whose walk probes passed: the returned policy's walk-select
    score (episodes that walk, then survive, then mean distance)."""
    info = attempt["returned_policy"]
    return (-info.get("reevaluation_walk_fraction", 0.0), -info.get("reevaluation_survived_fraction", 0.0),
            -info.get("reevaluation_distance_mean_m", 0.0), attempt["attempt"])


def _train_attempt(config: dict, mode: str, seed: int, checkpoint_dir: Path,
                   env_factory: EnvFactory | None, on_generation: Callable[[dict], None] | None) -> Trainer:
    """Run (or resume) one training to ``train.generations``; return the trainer."""
    trainer = Trainer(config, mode, seed, env_factory or make_batch_walker(config, mode))
    state = load_checkpoint(checkpoint_dir)
    if state is not None:
        trainer.load_state_dict(state)
        log.info(f"resumed from {checkpoint_dir} at generation {trainer.next_generation}")
    if not trainer.warm_started:
        trainer.warm_start()
    every, total = config["train"]["checkpoint_every"], trainer.generations
    t_session, done_session = time.perf_counter(), 0
    while trainer.next_generation < total and not trainer.budget_spent():
        row = trainer.run_generation()
        done_session += 1
        if (trainer.next_generation % every == 0 or trainer.next_generation == total
                or trainer.budget_spent()):
            save_checkpoint(checkpoint_dir, trainer.state_dict())
        log.info(_progress_line(row, total, time.perf_counter() - t_session, done_session))
        if on_generation is not None:
            on_generation(row)
    if trainer.budget_spent() and trainer.next_generation < total:
        log.info(f"stopped at generation {trainer.next_generation}: train.max_env_steps "
                 f"({config['train']['max_env_steps']}) reached")
    return trainer


def run_training(
    config: dict,
    mode: str,
    seed: int,
    out_dir: Path,
    checkpoint_dir: Path | None = None,
    log_path: Path | None = None,
    progress: bool = True,
    *,
    env_factory: EnvFactory | None = None,
    on_generation: Callable[[dict], None] | None = None,
    command: list[str] | None = None,
) -> pd.DataFrame:
    """Train one run; write policy.pt, learning_curve.parquet, provenance.json into ``out_dir``.

    Resumes from ``checkpoint_dir`` (default ``results/checkpoints/{mode}/seed{seed}``) when it
    holds a checkpoint of the same config/mode/seed. ``env_factory(n, seed)`` replaces BatchWalker
    (tests); ``on_generation(row)`` is called after each generation (and its checkpoint).

    With ``train.walk_restarts`` = R > 0 (D-walk-23): a run none of whose walk probes passed is
    followed by a fresh attempt with seed ``seed + 1000·k`` (checkpoints in ``checkpoint_dir/attempt{k}``),
    up to R of them; the first attempt whose probe passed is returned, else the attempt whose returned
    policy ranks best (:func:`attempt_rank`). Its learning curve is written, every
    attempt is listed in provenance.json, and the time-to-walk counts the earlier attempts' time.
    Returns the learning curve (one row per generation).
    """
    from armswing.config import validate_config

    config = validate_config(config)
    out_dir = Path(out_dir)
    checkpoint_dir = Path(checkpoint_dir or Path("results/checkpoints") / mode / f"seed{seed}")
    torch.set_num_threads(config["train"]["torch_threads"])
    handlers = _setup_logging(log_path, progress)
    try:
        restarts = walk_restarts(config)
        results, spent_s = [], 0.0
        for k in range(restarts + 1):
            if k:
                log.info(f"attempt {k} of {restarts} more: no walk probe of attempt {k - 1} met the flat criterion; "
                         f"training afresh with seed {attempt_seed(seed, k)} in {attempt_dir(checkpoint_dir, k)}")
            trainer = _train_attempt(config, mode, attempt_seed(seed, k), attempt_dir(checkpoint_dir, k),
                                     env_factory, on_generation)
            actor, info = trainer.select_returned_policy()
            score = (f"walked {info['reevaluation_walk_fraction']:.0%} of {info['reevaluation_episodes']} flat "
                     f"rollouts, survived {info['reevaluation_survived_fraction']:.0%}" if info["method"] == "walk"
                     else f"re-evaluated mean return {info['reevaluation_return_mean']:.3f}")
            log.info(f"returned policy{f' of attempt {k}' if restarts else ''}: {info['chosen']} "
                     f"(generation {info['generation']}), {score}")
            ttw = trainer.time_to_walk
            if restarts and ttw is not None:  # the time-to-walk counts the earlier attempts' time
                ttw = {**ttw, "attempt": k, "attempt_wall_s": ttw["wall_s"], "wall_s": spent_s + ttw["wall_s"]}
            record = {"attempt": k, "seed": attempt_seed(seed, k), "checkpoint_dir": str(attempt_dir(checkpoint_dir, k)),
                      "generations": trainer.next_generation, "wall_s": trainer.wall_s, "env_steps": trainer.env_steps,
                      "probe_passes": int(sum(r.get("probe_walks") == 1.0 for r in trainer.curve)),
                      "time_to_walk": ttw, "returned_policy": {key: v for key, v in info.items() if key != "candidates"}}
            results.append({"record": record, "actor": actor, "info": info, "curve": curve_frame(trainer.curve),
                            "obs_stats": trainer.returned_obs_stats})
            spent_s += trainer.wall_s
            del trainer
            if ttw is not None:
                break
        # the loop stops at the first attempt that walked, so only the last can have
        chosen = (results[-1] if results[-1]["record"]["time_to_walk"] is not None
                  else min(results, key=lambda r: attempt_rank(r["record"])))
        k = chosen["record"]["attempt"]
        if restarts:
            log.info(f"returned attempt {k} (seed {attempt_seed(seed, k)}) of the {len(results)} trained: "
                     + ("its walk probe passed" if chosen["record"]["time_to_walk"] else
                        "no attempt's walk probe passed; the best walk-select score"))
        actor, info, curve = chosen["actor"], dict(chosen["info"]), chosen["curve"]
        if restarts:
            info["attempt"], info["training_seed"] = k, attempt_seed(seed, k)
        obs_mean, obs_var = chosen["obs_stats"]
        save_policy(out_dir / "policy.pt", actor, obs_mean, obs_var, mode, seed, config["env"], info)
        atomic_write(out_dir / "learning_curve.parquet", lambda p: curve.to_parquet(p, index=False))
        prov = provenance(config, command or ["run_training", mode, str(seed)])
        prov["returned_policy"] = info
        prov["time_to_walk"] = chosen["record"]["time_to_walk"]
        if restarts:
            prov["attempts"] = [r["record"] for r in results]
            prov["wall_s_all_attempts"] = spent_s
        atomic_write(out_dir / "provenance.json", lambda p: p.write_text(json.dumps(prov, indent=2, default=str)))
        return curve
    finally:
        for h in handlers:
            log.removeHandler(h)
            h.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing train", description=__doc__.split("\n")[0])
    parser.add_argument("--config", required=True, type=Path)
    parser.add_argument("--mode", required=True, choices=MODES)
    parser.add_argument("--seed", required=True, type=int)
    parser.add_argument("--out", required=True, type=Path, help="folder for policy.pt, learning_curve.parquet, provenance.json")
    parser.add_argument("--checkpoint-dir", type=Path, default=None)
    parser.add_argument("--log", type=Path, default=None)
    parser.add_argument("--algorithm", choices=ALGORITHMS, default=None,
                        help="override agent.algorithm (the ablation runs; default: the config's)")
    parser.add_argument("--max-env-steps", type=int, default=None,
                        help="override train.max_env_steps (the ablation's equal env-step budget)")
    parser.add_argument("--generations", type=int, default=None,
                        help="override train.generations (the ablation's cap, so that the env-step budget binds)")
    parser.add_argument("--no-late-episodes", action="store_true",
                        help="switch train.late_episode_steps off (the ablation: every algorithm at the base cap)")
    args = parser.parse_args(argv)
    from armswing.config import load_config, validate_config, with_run_overrides

    config = load_config(args.config)
    if (args.algorithm is not None or args.max_env_steps is not None or args.generations is not None
            or args.no_late_episodes):
        config = validate_config(with_run_overrides(config, algorithm=args.algorithm,
                                                    max_env_steps=args.max_env_steps,
                                                    generations=args.generations,
                                                    late_episodes=not args.no_late_episodes))
    command = ["armswing", "train", *(sys.argv[2:] if argv is None else argv)]
    run_training(config, args.mode, args.seed, args.out, args.checkpoint_dir, args.log, progress=True,
                 command=command)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
