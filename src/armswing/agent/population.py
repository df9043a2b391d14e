"""The population's episodes: every member of a ``BatchWalker``-like env played in lockstep, one batched
actor call per control step (the ES–SAC trainer's rollouts, §4)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

from armswing.agent.networks import PopulationActor
from armswing.agent.policy import normalize_obs

EnvFactory = Callable[[int, int], object]  # (n environments, seed) -> a BatchWalker-like env


def make_batch_walker(config: dict, mode: str, terrain: str = "flat", terrain_seed: int = 0) -> EnvFactory:
    """Factory of the population's ``BatchWalker``s for ``mode`` with the training env keywords
    (``armswing.config.training_env_kwargs``), on flat ground (training, §4) unless
    ``terrain``/``terrain_seed`` name a rough track (a diagnostic: paper/notebook/walk.md#d-walk-24)."""
    from armswing.config import training_env_kwargs
    from armswing.sim.batch import BatchWalker

    env_kwargs = training_env_kwargs(config)

    def factory(n: int, seed: int):
        return BatchWalker(
            n, arm_mode=mode, terrain=terrain, terrain_seed=terrain_seed,
            max_episode_steps=config["train"]["max_episode_steps"], seed=seed, analysis=False,
            **env_kwargs,
        )

    return factory


# ------------------------------------------------------------------------------------ trainer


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


def reset_env(env, seed: int, shared_slots: int = 0) -> np.ndarray:
    """Re-seed every member's reset noise (``BatchWalker.seed``), then reset all; obs (n, obs_dim).
    ``shared_slots`` = K > 0: row r starts from slot r mod K's draw, the same for every member
    (common random numbers, ``armswing.agent.perturb``)."""
    if shared_slots:
        env.seed(int(seed), shared=shared_slots)
    else:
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
    pushes=None,
    shared_slots: int = 0,
    obs_noise: np.ndarray | None = None,
    disturbances=None,
) -> Rollout:
    """Run every environment of ``env`` for one episode in lockstep.

    ``actor`` has one member per environment (None: uniform random actions from ``random_rng``);
    observations go to ``actor.device`` once per control step, actions come back as numpy.
    Rows with ``stochastic[j]`` sample a ~ tanh(N(μ, σ²)) with ``generator`` (a Generator of
    ``actor.device``), the others act
    tanh(μ). ``obs_mean``/``obs_var`` are (obs_dim,) or per environment (n, obs_dim).
    Environments that finished keep being stepped (lockstep) but their data is ignored.
    ``pushes`` (an ``armswing.agent.perturb.PushPlan``) pushes its rows before their step ``t``;
    ``shared_slots``: as :func:`reset_env`. ``obs_noise`` ((max_steps, obs_dim) float32, D-walk-29) is added to
    every row's normalised observation at step ``t`` (what the actor sees; the buffers keep the clean one).
    ``disturbances`` (an ``armswing.agent.perturb.NoisePlan``, D-walk-34) adds its process-noise forces at every step
    and kicks each foot that touched down at the step before (contact flags 0 → 1 in the observation).
    """
    obs = reset_env(env, reset_seed, shared_slots)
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
    rows = np.arange(n)
    contact = obs[:, 0:2] > 0.5
    touchdown = np.zeros((n, 2), bool)
    for t in range(max_steps):
        if actor is None:
            actions = random_rng.uniform(-1.0, 1.0, (n, act_dim)).astype(np.float32)
        else:
            x = normalize_obs(obs, obs_mean, obs_var)
            if obs_noise is not None:
                x = x + obs_noise[t]  # float32 + float32
            x = torch.from_numpy(x).to(device)  # one transfer
            mean, log_std, state = actor(x, state, log_std=any_stochastic)
            if any_stochastic:
                noise = torch.randn(mean.shape, generator=generator, device=device)
                mean = torch.where(stochastic_t[:, None], mean + log_std.exp() * noise, mean)
            actions = torch.tanh(mean).cpu().numpy()
        if pushes is not None:
            for pushed, impulse in pushes.at(t):
                env.push(pushed, impulse)
        if disturbances is not None:
            torso_n, feet_n = disturbances.forces(t, rows, touchdown)
            env.apply_forces(rows, torso_n, feet_n)
        next_obs, reward, terminated, truncated, _ = env.step(actions, infos=False)  # the buffers need none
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
        now = obs[:, 0:2] > 0.5
        touchdown, contact = now & ~contact, now
    steps = int(lengths.max())
    return Rollout(**{k: v[:steps] for k, v in bufs.items()}, lengths=lengths)
