"""The returned policy: ``policy.pt`` format, ``save_policy`` and ``load_policy`` (no trainer import).

``policy.pt`` is a ``torch.save``d dict (DEVELOPING.md): ``{"format": "armswing-policy-v1",
"network", "obs_dim", "act_dim", "hidden_size", "lstm_hidden_size", "actor_state_dict",
"obs_mean", "obs_var" (or None), "arm_mode", "seed", "env_kwargs"}`` plus the optional extras
``log_std_min``, ``log_std_max`` and ``info`` (how the policy was chosen).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from armswing.agent.networks import Actor
from armswing.io import atomic_write

POLICY_FORMAT = "armswing-policy-v1"
OBS_CLIP = 10.0  # normalised observations are clipped to ±10 standard deviations
OBS_EPS = 1e-8


def normalize_obs(obs: np.ndarray, mean: np.ndarray | None, var: np.ndarray | None) -> np.ndarray:
    """(obs − mean)/√(var + 1e-8), clipped to ±10; identity when mean is None."""
    obs = np.asarray(obs, np.float32)
    if mean is None:
        return obs
    return np.clip((obs - mean) / np.sqrt(var + OBS_EPS), -OBS_CLIP, OBS_CLIP).astype(np.float32)


def atomic_torch_save(obj, path: Path) -> None:
    """torch.save to a temporary file in the same folder, then rename over ``path``."""
    atomic_write(path, lambda tmp: torch.save(obj, tmp))


def save_policy(
    path: Path,
    actor: Actor,
    obs_mean: np.ndarray | None,
    obs_var: np.ndarray | None,
    arm_mode: str,
    seed: int,
    env_kwargs: dict,
    info: dict | None = None,
) -> None:
    """Write ``actor`` (on any device; saved as CPU tensors) and its observation normalisation as a
    policy.pt (atomic)."""
    atomic_torch_save(
        {
            "format": POLICY_FORMAT,
            "network": actor.network,
            "obs_dim": actor.obs_dim,
            "act_dim": actor.act_dim,
            "hidden_size": actor.hidden_size,
            "lstm_hidden_size": actor.lstm_hidden_size,
            "log_std_min": actor.log_std_min,
            "log_std_max": actor.log_std_max,
            "actor_state_dict": {k: v.detach().cpu().clone() for k, v in actor.state_dict().items()},
            "obs_mean": None if obs_mean is None else np.asarray(obs_mean, np.float32),
            "obs_var": None if obs_var is None else np.asarray(obs_var, np.float32),
            "arm_mode": arm_mode,
            "seed": int(seed),
            "env_kwargs": dict(env_kwargs),
            "info": dict(info or {}),
        },
        path,
    )


class Policy:
    """A deterministic controller: ``reset()`` at each episode start, then ``act(obs)`` per step."""

    def __init__(self, actor: Actor, obs_mean, obs_var, meta: dict) -> None:
        self.actor = actor.eval()
        self.obs_mean = None if obs_mean is None else np.asarray(obs_mean, np.float32)
        self.obs_var = None if obs_var is None else np.asarray(obs_var, np.float32)
        self.meta = meta
        self.arm_mode = meta.get("arm_mode")
        self.obs_dim, self.act_dim = actor.obs_dim, actor.act_dim
        self._hidden = None

    def reset(self) -> None:
        """Clear the LSTM state (start of a new episode)."""
        self._hidden = None

    @torch.no_grad()
    def act(self, obs: np.ndarray) -> np.ndarray:
        """Mean action tanh(μ(s)) in [-1, 1] for one observation (obs_dim,) or a batch (B, obs_dim).

        A batch is treated as B parallel episodes (the LSTM state then has B rows).
        """
        obs = np.asarray(obs, np.float32)
        single = obs.ndim == 1
        x = normalize_obs(obs.reshape(-1, self.obs_dim), self.obs_mean, self.obs_var)
        mean, _, self._hidden = self.actor(torch.from_numpy(x).unsqueeze(1), self._hidden)
        action = torch.tanh(mean[:, 0]).numpy().astype(np.float64)
        return action[0] if single else action


def load_policy_file(path: str | Path) -> dict:
    """The dict a policy.pt holds (``save_policy``), checked for its format."""
    if not Path(path).is_file():
        raise ValueError(f"policy file {str(path)!r} does not exist")
    data = torch.load(Path(path), map_location="cpu", weights_only=False)
    if not isinstance(data, dict) or data.get("format") != POLICY_FORMAT:
        raise ValueError(f"{path}: not an {POLICY_FORMAT} file")
    return data


def load_policy(path: str | Path) -> Policy:
    """Load a policy.pt written by ``save_policy``."""
    data = load_policy_file(path)
    actor = Actor(
        data["obs_dim"], data["act_dim"], data["hidden_size"], data["lstm_hidden_size"], data["network"],
        data.get("log_std_min", -5.0), data.get("log_std_max", 2.0),
    )
    actor.load_state_dict(data["actor_state_dict"])
    return Policy(actor, data["obs_mean"], data["obs_var"], data)
