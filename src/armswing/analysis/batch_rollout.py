"""The stability measures' rollout: n lockstep copies of one policy in one ``BatchWalker``.

Used by ``stability`` (step and push tolerance), ``sensitivity`` (gait sensitivity, D-analysis-16) and
``fall_cause`` (D-analysis-17). Every member starts from the same reset seed unless ``reset_seeds`` says
otherwise, so members are clones of one state until a disturbance (a push, a placed step) sets them apart.
"""

from __future__ import annotations

import copy
from collections.abc import Callable

import numpy as np

from armswing.analysis.evaluate import EVAL_RESET_SEED


def leg_length_m() -> float:
    """Hip-to-sole length of the straight leg: thigh + shank + ankle-to-sole (the model's figures)."""
    from armswing.sim import model

    sole = -min(p[2] for p in model.FOOT_SPHERES_M) + model.FOOT_SPHERE_RADIUS_M
    return model.THIGH_M + model.SHANK_M + sole


class RowwisePolicy:
    """``policy`` acting on one row at a time, each row with its own copy (and so its own LSTM state). A batched
    float32 forward pass can differ by an ulp between rows, so in one batch two clones of one state would drift
    apart by it; row by row, a member's action does not depend on its place in the batch, clones stay equal bit
    for bit, and each member acts exactly as in a one-robot rollout (``gait.rollout_policy``)."""

    def __init__(self, policy, n: int):
        self.copies = [copy.deepcopy(policy) for _ in range(n)]

    def reset(self) -> None:
        for c in self.copies:
            c.reset()

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.stack([c.act(o) for c, o in zip(self.copies, np.asarray(obs), strict=True)])


class BatchRollout:
    """n lockstep copies of one policy, ``BatchWalker`` (analysis info keys off).

    Args:
        policy: ``act((n, obs_dim)) -> (n, act_dim)``, ``reset()``.
        mode, config: the arm mode and the validated config (its ``env`` section, with ``env_overrides``).
        n, terrain, max_steps: members, terrain kind, episode cap in control steps.
        terrain_seed: the height map's seed (rough terrain).
        reset_seeds: one per member (default: evaluation's start state, reset seed 0, for all).
        rowwise: act row by row (:class:`RowwisePolicy`): clones stay bit-identical until a disturbance.
    """

    def __init__(self, policy, mode: str, config: dict, n: int, terrain: str, max_steps: int,
                 terrain_seed: int = 0, reset_seeds: list[int] | None = None, env_overrides: dict | None = None,
                 rowwise: bool = False):
        from armswing.sim.batch import BatchWalker

        # analysis off: no stability measure reads the free moment or the angular momentum
        self.walker = BatchWalker(n, mode, terrain, terrain_seed, max_episode_steps=max_steps, seed=0,
                                  analysis=False, **{**config["env"], **(env_overrides or {})})
        self.walker.seed_each(reset_seeds if reset_seeds is not None else [EVAL_RESET_SEED] * n)
        self.policy, self.n, self.dt = (RowwisePolicy(policy, n) if rowwise else policy), n, self.walker.dt

    def run(self, steps: int, before_step: Callable[[int], None] | None = None, stop=None,
            after_step: Callable[[int, dict], None] | None = None):
        """Step ``steps`` times (or until ``stop(k, failed, infos)`` is True); ``after_step(k, infos)`` sees
        every step's infos. Returns the per-step (failed, torso y, right contact) history as a list."""
        obs = self.walker.reset()
        self.policy.reset()
        history = []
        for k in range(steps):
            if before_step is not None:
                before_step(k)
            obs, _, term, trunc, infos = self.walker.step(np.asarray(self.policy.act(obs), dtype=np.float64))
            reason = infos["termination_reason"]
            failed = term & (reason != "track_end")
            history.append((failed.copy(), infos["torso_pos_m"][:, 1].copy(), infos["foot_contact"][:, 0].copy()))
            if after_step is not None:
                after_step(k, infos)
            if (term | trunc).all() or (stop is not None and stop(k, failed, infos)):
                break
        return history


class Recorder:
    """``BatchRollout.run``'s ``after_step``: keeps per step and member the failed flag, foot contacts
    (right, left), torso Euler angles (pitch, roll, yaw), torso position and qpos, as (T, n, …) arrays."""

    def __init__(self, walker):
        self.walker = walker
        self.rows: dict[str, list[np.ndarray]] = {k: [] for k in ("failed", "contact", "euler", "pos", "qpos", "reason")}

    def __call__(self, k: int, infos: dict) -> None:
        reason = infos["termination_reason"]
        self.rows["failed"].append(self.walker.terminated & (reason != "track_end"))
        self.rows["reason"].append(np.array(reason, dtype=object))
        self.rows["contact"].append(np.array(infos["foot_contact"], bool))
        self.rows["euler"].append(np.array(infos["torso_euler_rad"], float))
        self.rows["pos"].append(np.array(infos["torso_pos_m"], float))
        self.rows["qpos"].append(np.array(self.walker.core.qpos, float))

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.array(v) for k, v in self.rows.items()}
