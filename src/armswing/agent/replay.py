"""Shared replay buffer (§3.2): transitions with episode ids, uniform and sequence sampling.

Episodes are written contiguously (one finished episode at a time) into a circular buffer; each
slot records its episode id and its step index inside the episode, so a sampled window can be
checked against episode boundaries and against slots already overwritten.

Sampling (one layout for both networks, see ``sac.py``):
- mlp: ``sample(batch, rng, sequence_length=1, burn_in=0)`` = uniform transitions.
- lstm: a training start slot ``s`` is drawn uniformly over all stored transitions; the window
  begins up to ``burn_in`` steps earlier but never before the episode's first stored step, and runs
  ``burn_in + sequence_length`` slots; steps after the episode's end are padding with mask 0.
  The networks start each window from a zero hidden state (no stored hidden states): exact when
  the window begins at the episode start (as at deployment), otherwise the burn-in steps warm the
  state up and are excluded from the losses (mask 0). A window never crosses an episode boundary.

Bootstrapping: ``terminated`` (a fall) is stored per transition; truncation is not, because a
time-limit cut bootstraps from the stored final observation ``next_obs`` like any other step.

Observation statistics (``obs_mean``, ``obs_var``) are running moments over every observation
ever added (float64, Chan et al.'s parallel update), used for observation normalisation.
"""

from __future__ import annotations

import numpy as np

_FIELDS = ("obs", "next_obs", "actions", "rewards", "terminated", "episode_id", "step")


class ReplayBuffer:
    def __init__(self, capacity: int, obs_dim: int, act_dim: int) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.capacity, self.obs_dim, self.act_dim = int(capacity), int(obs_dim), int(act_dim)
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.actions = np.zeros((capacity, act_dim), np.float32)
        self.rewards = np.zeros(capacity, np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.episode_id = np.full(capacity, -1, np.int64)
        self.step = np.zeros(capacity, np.int64)
        self.ptr = 0  # next slot to write
        self.size = 0
        self.n_episodes = 0
        self.stats_count = 0
        self.stats_mean = np.zeros(obs_dim)
        self.stats_m2 = np.zeros(obs_dim)

    def __len__(self) -> int:
        return self.size

    # ------------------------------------------------------------------ writing
    def update_obs_stats(self, obs: np.ndarray) -> None:
        """Merge the moments of ``obs`` (T, obs_dim) into the running mean/variance."""
        obs = np.asarray(obs, np.float64).reshape(-1, self.obs_dim)
        n = obs.shape[0]
        if n == 0:
            return
        mean_b = obs.mean(0)
        m2_b = ((obs - mean_b) ** 2).sum(0)
        total = self.stats_count + n
        delta = mean_b - self.stats_mean
        self.stats_mean = self.stats_mean + delta * n / total
        self.stats_m2 = self.stats_m2 + m2_b + delta**2 * self.stats_count * n / total
        self.stats_count = total

    @property
    def obs_mean(self) -> np.ndarray:
        return self.stats_mean.astype(np.float32)

    @property
    def obs_var(self) -> np.ndarray:
        if self.stats_count == 0:
            return np.ones(self.obs_dim, np.float32)
        return (self.stats_m2 / self.stats_count).astype(np.float32)

    def add_episode(self, obs, actions, rewards, next_obs, terminated) -> int:
        """Store one episode's T transitions contiguously; returns its episode id.

        obs, next_obs (T, obs_dim); actions (T, act_dim); rewards, terminated (T,).
        """
        obs = np.asarray(obs, np.float32)
        t = obs.shape[0]
        if t == 0:
            raise ValueError("an episode must hold at least one transition")
        if t > self.capacity:
            raise ValueError(f"episode of {t} steps does not fit a replay capacity of {self.capacity}")
        ep = self.n_episodes
        self.n_episodes += 1
        slots = (self.ptr + np.arange(t)) % self.capacity
        self.obs[slots] = obs
        self.next_obs[slots] = next_obs
        self.actions[slots] = actions
        self.rewards[slots] = rewards
        self.terminated[slots] = terminated
        self.episode_id[slots] = ep
        self.step[slots] = np.arange(t)
        self.ptr = int((self.ptr + t) % self.capacity)
        self.size = min(self.capacity, self.size + t)
        self.update_obs_stats(obs)
        return ep

    # ------------------------------------------------------------------ sampling
    def sample(
        self, batch_size: int, rng: np.random.Generator, sequence_length: int = 1, burn_in: int = 0
    ) -> dict[str, np.ndarray]:
        """Windows of L = burn_in + sequence_length steps (L = 1: uniform transitions).

        Returns obs_seq (B, L+1, obs_dim) = [s_0, s'_0, …, s'_{L-1}], actions (B, L, act_dim),
        rewards, terminated, mask (B, L) float32 and episode_id, step (B, L) int64 (for checks).
        """
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        if sequence_length < 1 or burn_in < 0:
            raise ValueError(f"sequence_length must be >= 1 and burn_in >= 0, got {sequence_length}, {burn_in}")
        cap, length = self.capacity, burn_in + sequence_length
        start = rng.integers(0, self.size, size=batch_size)  # slots 0..size-1 are the filled ones
        ep = self.episode_id[start]
        # how many earlier steps of the same episode are still stored (at most burn_in)
        back = np.zeros(batch_size, np.int64)
        ok = np.ones(batch_size, bool)
        for j in range(1, burn_in + 1):
            prev = (start - j) % cap
            ok &= (self.episode_id[prev] == ep) & (self.step[prev] == self.step[start] - j)
            back += ok
        first = start - back
        slots = (first[:, None] + np.arange(length)[None, :]) % cap
        same = (self.episode_id[slots] == ep[:, None]) & (
            self.step[slots] == self.step[first % cap][:, None] + np.arange(length)[None, :]
        )
        same = np.cumprod(same, axis=1).astype(bool)
        k = np.arange(length)[None, :]
        train = (k >= back[:, None]) & (k < back[:, None] + sequence_length)
        mask = (same & train).astype(np.float32)
        obs_seq = np.concatenate([self.obs[slots[:, :1]], self.next_obs[slots]], axis=1)
        return {
            "obs_seq": obs_seq,
            "actions": self.actions[slots],
            "rewards": self.rewards[slots],
            "terminated": self.terminated[slots],
            "mask": mask,
            "episode_id": np.where(same, self.episode_id[slots], -1),
            "step": self.step[slots],
        }

    # ------------------------------------------------------------------ checkpointing
    def state_dict(self) -> dict:
        n = self.size
        # slots 0..size-1 are filled (the buffer fills from slot 0, then wraps)
        state = {f: getattr(self, f)[:n].copy() for f in _FIELDS}
        state.update(
            capacity=self.capacity, ptr=self.ptr, size=self.size, n_episodes=self.n_episodes,
            stats_count=self.stats_count, stats_mean=self.stats_mean.copy(), stats_m2=self.stats_m2.copy(),
        )
        return state

    def load_state_dict(self, state: dict) -> None:
        if state["capacity"] != self.capacity:
            raise ValueError(f"checkpoint replay capacity {state['capacity']} != configured {self.capacity}")
        n = state["size"]
        for f in _FIELDS:
            getattr(self, f)[:n] = state[f]
        self.ptr, self.size, self.n_episodes = state["ptr"], n, state["n_episodes"]
        self.stats_count = state["stats_count"]
        self.stats_mean, self.stats_m2 = state["stats_mean"].copy(), state["stats_m2"].copy()
