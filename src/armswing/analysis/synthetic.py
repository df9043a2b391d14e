"""Synthetic evaluation rollouts and learning curves with known answers (tests and report demos).

Nothing here comes from a simulation: a rollout is a closed-form walking pattern (constant forward
speed, sinusoidal joints, alternating foot contacts with a fixed stride period), written with the
same schema as ``armswing evaluate``. A report built from these files carries the "synthetic" banner.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from armswing.analysis.schema import (
    LEARNING_CURVE,
    REWARD_TERMS,
    active_joints,
    eval_schema,
    write_parquet,
)

CONTROL_DT_S = 0.025
#: forward speed per mode (m/s), loosely the paper's Table 7
BASE_SPEED_MPS = {"normal": 1.54, "anti_normal": 1.62, "fixed": 1.01}
#: peak joint torque per mode (N·m)
BASE_TORQUE_NM = {"normal": 40.0, "anti_normal": 38.0, "fixed": 30.0}
#: peak free moment per mode (N·m); fixed ≈ +63 % over normal as in Collins 2009
BASE_FREE_MOMENT_NM = {"normal": 4.0, "anti_normal": 6.0, "fixed": 6.5}
PLATEAU_RETURN = {"normal": 8760.0, "anti_normal": 8020.0, "fixed": 1540.0}


def make_rollout(mode: str, seed: int, terrain: str = "flat", *, horizon_s: float = 10.0,
                 speed_mps: float | None = None, torque_nm: float | None = None,
                 stride_period_s: float = 1.0, fall_at_s: float | None = None,
                 total_mass_kg: float = 42.5, initial_z_m: float = 1.54,
                 jitter: float = 0.03) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One rollout as (frame, metadata). With ``jitter=0`` every metric has a closed form:
    V_y = speed, |P| = Σ_j mean|τ_j θ̇_j|, right strides of ``stride_period_s``."""
    rng = np.random.default_rng([seed, sum(map(ord, mode)), sum(map(ord, terrain))])
    v = (speed_mps if speed_mps is not None else BASE_SPEED_MPS[mode]) * (1 + jitter * rng.standard_normal())
    tq = (torque_nm if torque_nm is not None else BASE_TORQUE_NM[mode]) * (1 + jitter * rng.standard_normal())
    n = int(round(horizon_s / CONTROL_DT_S))
    if fall_at_s is not None:
        n = max(1, min(n, int(round(fall_at_s / CONTROL_DT_S))))
    t = (np.arange(n) + 1) * CONTROL_DT_S
    w = 2 * np.pi / stride_period_s
    joints = active_joints(mode)
    cols: dict[str, Any] = {"t_s": t}
    cols["x_m"] = 0.05 * np.sin(w * t / 2) + jitter * rng.standard_normal()
    cols["y_m"] = v * t
    cols["z_m"] = initial_z_m - 0.05 + 0.02 * np.sin(2 * w * t)
    cols["vx_mps"] = 0.05 * (w / 2) * np.cos(w * t / 2)
    cols["vy_mps"] = np.full(n, v)
    cols["vz_mps"] = 0.02 * 2 * w * np.cos(2 * w * t)
    cols["roll_rad"] = 0.02 * np.sin(w * t)
    cols["pitch_rad"] = np.full(n, -0.05)
    cols["yaw_rad"] = 0.01 * np.sin(w * t)
    for k, j in enumerate(joints):
        side = 0.0 if j.startswith("right") else np.pi
        if mode == "normal" and j.endswith("shoulder"):
            side += np.pi  # contralateral: right arm with left leg
        amp = 0.3 + 0.05 * k
        phase = w * t + side + 0.3 * k
        q = amp * np.sin(phase) + 0.02 * jitter * rng.standard_normal(n)
        qd = amp * w * np.cos(phase)
        tau = tq * np.cos(phase)
        cols[f"q_{j}_rad"], cols[f"qd_{j}_radps"] = q, qd
        cols[f"tau_{j}_nm"], cols[f"power_{j}_w"] = tau, tau * qd
    cols["contact_right"] = np.sin(w * t) >= 0
    cols["contact_left"] = ~cols["contact_right"]
    weight = total_mass_kg * 9.81
    cols["force_right_n"] = np.where(cols["contact_right"], weight, 0.0)
    cols["force_left_n"] = np.where(cols["contact_left"], weight, 0.0)
    cols["free_moment_nm"] = BASE_FREE_MOMENT_NM[mode] * np.sin(w * t)
    cols["angmom_z"] = 0.5 * BASE_FREE_MOMENT_NM[mode] / 4 * np.sin(w * t)
    power = sum(cols[f"power_{j}_w"] for j in joints)
    terms = {
        "reward_duration": np.full(n, 0.025), "reward_forward": 2.0 * cols["vy_mps"],
        "reward_lateral": -5.0 * cols["x_m"] ** 2, "reward_vertical": -10.0 * cols["vz_mps"] ** 2,
        "reward_power": -0.0005 * power,
        "reward_arm_antiphase": np.zeros(n), "reward_arm_symmetry": np.zeros(n),
    }
    cols.update(terms)
    cols["reward"] = sum(terms[r] for r in REWARD_TERMS)
    fell = np.zeros(n, dtype=bool)
    if fall_at_s is not None:
        fell[-1] = True
    cols["fell"] = fell
    terrain_seed = -1 if terrain == "flat" else int(terrain.removeprefix("rough"))
    meta = {"mode": mode, "seed": int(seed), "terrain": terrain, "terrain_seed": terrain_seed,
            "horizon_steps": int(round(horizon_s / CONTROL_DT_S)), "control_dt_s": CONTROL_DT_S,
            "total_mass_kg": total_mass_kg, "initial_z_m": initial_z_m, "joints": list(joints),
            "policy": "synthetic"}
    return pd.DataFrame(cols), meta


def make_learning_curve(mode: str, seed: int, generations: int = 50) -> pd.DataFrame:
    """A saturating learning curve; normal plateaus earliest (time constant 8 vs 14 vs 10 generations)."""
    rng = np.random.default_rng([seed, sum(map(ord, mode)), 7])
    g = np.arange(generations)
    tau = {"normal": 8.0, "anti_normal": 14.0, "fixed": 10.0}[mode]
    level = PLATEAU_RETURN[mode] * (1 + 0.04 * rng.standard_normal())
    ret = level * (1 - np.exp(-g / tau)) + 50 * rng.standard_normal(generations)
    q0 = {"normal": 92.0, "anti_normal": 82.0, "fixed": 54.0}[mode] * (1 + 0.05 * rng.standard_normal())
    return pd.DataFrame({
        "generation": g.astype(np.int64), "env_steps": ((g + 1) * 24 * 400).astype(np.int64),
        "wall_s": (g + 1) * 30.0, "pop_return_mean": ret, "pop_return_max": ret * 1.1,
        "elite_return_mean": ret * 1.05, "sac_return": ret * 0.95,
        "q0": q0 * (1 - np.exp(-g / tau)), "alpha": 0.2 * np.exp(-g / 20), "critic_loss": 1 / (g + 1),
        "actor_loss": -ret / 100, "sigma": 0.25 * np.exp(-g / 20), "mean_episode_steps": 400 * (1 - np.exp(-g / tau)),
        "probe_vy_mps": np.full(generations, np.nan),
        "probe_distance_m": np.full(generations, np.nan), "probe_walks": np.full(generations, np.nan),
        "sac_injected": np.full(generations, np.nan), "pop_fitness_mean": ret,
    })


def build_fixture(root: str | Path, *, modes: tuple[str, ...] = ("normal", "anti_normal", "fixed"),
                  seeds: tuple[int, ...] = (0, 1), terrains: tuple[str, ...] = ("flat", "rough0", "rough1"),
                  horizon_s: float = 10.0, fall_at_s: float | None = None,
                  generations: int = 50) -> dict[str, list[Path]]:
    """Write ``root/eval/{mode}/seed{seed}/{terrain}.parquet`` and
    ``root/train/{mode}/seed{seed}/learning_curve.parquet``; return their paths."""
    root = Path(root)
    evals, curves = [], []
    for mode in modes:
        for seed in seeds:
            for terrain in terrains:
                df, meta = make_rollout(mode, seed, terrain, horizon_s=horizon_s, fall_at_s=fall_at_s)
                evals.append(write_parquet(df, root / "eval" / mode / f"seed{seed}" / f"{terrain}.parquet",
                                           eval_schema(mode), meta))
            curves.append(write_parquet(make_learning_curve(mode, seed, generations),
                                        root / "train" / mode / f"seed{seed}" / "learning_curve.parquet",
                                        LEARNING_CURVE, {"mode": mode, "seed": seed, "synthetic": True}))
    return {"eval": evals, "curves": curves}
