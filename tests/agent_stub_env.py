"""A tiny BatchWalker stand-in for the agent tests: N point masses on a line, in lockstep.

State (x, v) per copy; action a ∈ [-1, 1] (first action component) accelerates the mass;
reward = 1 − x² − 0.01·a²; terminated when |x| > 1.5; truncated at ``max_episode_steps``.
Observation = [x, v, x·v, padding zeros] (``obs_dim`` long). Same API as BatchWalker.
"""

from __future__ import annotations

import copy

import numpy as np

from armswing.config import LEVER_DEFAULTS


def stub_levers_off(config: dict) -> dict:
    """``config`` (a partial config) with every :data:`~armswing.config.LEVER_DEFAULTS` lever at its old
    value unless the config sets it: the point masses have no MuJoCo model to push or randomise, no
    shoulders and no 37-long observation. A test of a lever sets the lever."""
    out = copy.deepcopy(config)
    for (section, key), value in LEVER_DEFAULTS.items():
        out.setdefault(section, {}).setdefault(key, copy.deepcopy(value))
    return out


class PointMassBatchEnv:
    def __init__(self, n: int, seed: int, obs_dim: int = 4, act_dim: int = 2, max_episode_steps: int = 20):
        self.n, self.obs_dim, self.act_dim = n, obs_dim, act_dim
        self.max_episode_steps = max_episode_steps
        self.rng = np.random.default_rng(seed)
        self.x = np.zeros(n)
        self.v = np.zeros(n)
        self.t = np.zeros(n, np.int64)

    def _obs(self) -> np.ndarray:
        obs = np.zeros((self.n, self.obs_dim), np.float32)
        obs[:, 0], obs[:, 1], obs[:, 2] = self.x, self.v, self.x * self.v
        return obs

    def seed(self, seed: int | None) -> None:
        self.rng = np.random.default_rng(seed)

    def reset(self, ids=None) -> np.ndarray:
        ids = np.arange(self.n) if ids is None else np.asarray(ids)
        self.x[ids] = self.rng.uniform(-0.5, 0.5, ids.size)
        self.v[ids] = 0.0
        self.t[ids] = 0
        return self._obs()

    def step(self, actions: np.ndarray, infos: bool = True):
        a = np.asarray(actions, np.float64)[:, 0]
        self.v = 0.9 * self.v + 0.1 * a
        self.x = self.x + 0.1 * self.v
        self.t += 1
        reward = 1.0 - self.x**2 - 0.01 * a**2
        terminated = np.abs(self.x) > 1.5
        truncated = (self.t >= self.max_episode_steps) & ~terminated
        return self._obs(), reward, terminated, truncated, {} if infos else None


def stub_factory(n: int, seed: int) -> PointMassBatchEnv:
    return PointMassBatchEnv(n, seed)
