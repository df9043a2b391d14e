"""Deterministic evaluation rollout of a returned policy on flat ground or one rough terrain.

``armswing evaluate --config FILE --policy FILE --mode MODE --terrain flat|roughK --out FILE``

* ``roughK`` uses ``terrain_seed = config["terrain_seeds"][K]`` (K indexes the configured list, so
  every mode and policy seed meets the same K-th terrain; Table 8's protocol).
* The horizon is ``evaluate.horizon_s`` / ``env.control_dt_s`` control steps; the episode ends
  early on termination, and a fall sets ``fell`` on the last row.
* The reset noise is drawn from ``reset(seed=EVAL_RESET_SEED)``: every rollout starts from the same
  state, so two runs give identical files.
* Output: one row per control step, schema ``analysis.schema.eval_schema(mode)``; file facts (mode,
  seed, terrain, terrain_seed, horizon, mass, initial torso height, joints) in the Parquet metadata.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

import pandas as pd

from armswing.analysis.schema import ARM_MODES, REWARD_TERMS, active_joints, eval_schema, write_parquet
from armswing.gait import PolicyLike, episode_steps

EVAL_RESET_SEED = 0
_TERRAIN_RE = re.compile(r"^(flat|rough(\d+))$")


def parse_terrain(terrain: str, terrain_seeds: list[int]) -> tuple[str, int]:
    """'flat' -> ('flat', -1); 'roughK' -> ('rough', terrain_seeds[K])."""
    m = _TERRAIN_RE.match(terrain or "")
    if m is None:
        raise ValueError(f"--terrain must be 'flat' or 'rough<K>' (K = 0..{len(terrain_seeds) - 1}), got {terrain!r}")
    if m.group(2) is None:
        return "flat", -1
    k = int(m.group(2))
    if k >= len(terrain_seeds):
        raise ValueError(f"--terrain {terrain!r}: K = {k} but config terrain_seeds has {len(terrain_seeds)} "
                         f"entries (allowed rough0..rough{len(terrain_seeds) - 1})")
    return "rough", int(terrain_seeds[k])


def horizon_steps(config: dict[str, Any]) -> int:
    return int(round(float(config["evaluate"]["horizon_s"]) / float(config["env"]["control_dt_s"])))


def make_env(config: dict[str, Any], mode: str, terrain_kind: str, terrain_seed: int):
    import gymnasium as gym

    import armswing  # noqa: F401  (registers armswing/Walker-v0)

    return gym.make("armswing/Walker-v0", arm_mode=mode, terrain=terrain_kind,
                    terrain_seed=max(terrain_seed, 0), max_episode_steps=horizon_steps(config), **config["env"])


def total_mass_kg(env) -> float:
    """Total body mass from the compiled MuJoCo model (mj_getTotalmass)."""
    import mujoco

    return float(mujoco.mj_getTotalmass(env.unwrapped.model))


def step_row(t_s: float, info: dict[str, Any], reward: float, joints: tuple[str, ...]) -> dict[str, Any]:
    """One Parquet row from the env's ``info`` (DEVELOPING.md keys)."""
    pos, vel, euler = info["torso_pos_m"], info["torso_vel_mps"], info["torso_euler_rad"]
    row: dict[str, Any] = {
        "t_s": t_s, "x_m": pos[0], "y_m": pos[1], "z_m": pos[2],
        "vx_mps": vel[0], "vy_mps": vel[1], "vz_mps": vel[2],
        # env Euler angles are about x (sagittal pitch), y (roll), z (yaw)
        "pitch_rad": euler[0], "roll_rad": euler[1], "yaw_rad": euler[2],
    }
    for i, j in enumerate(joints):
        row[f"q_{j}_rad"] = info["joint_angle_rad"][i]
        row[f"qd_{j}_radps"] = info["joint_velocity_radps"][i]
        row[f"tau_{j}_nm"] = info["joint_torque_nm"][i]
        row[f"power_{j}_w"] = info["joint_power_w"][i]
    row["contact_right"], row["contact_left"] = bool(info["foot_contact"][0]), bool(info["foot_contact"][1])
    row["force_right_n"], row["force_left_n"] = info["foot_force_n"][0], info["foot_force_n"][1]
    row["free_moment_nm"] = info["free_moment_nm"]
    row["angmom_z"] = info["angular_momentum_z"]
    for r in REWARD_TERMS:
        row[r] = info[r]
    row["reward"] = reward
    row["fell"] = bool(info["fell"])
    return row


def rollout(env, policy: PolicyLike, mode: str, max_steps: int) -> tuple[pd.DataFrame, str]:
    """Run ``policy`` for up to ``max_steps`` control steps; return (frame, termination reason)."""
    joints = active_joints(mode)
    if list(env.unwrapped.joint_names) != list(joints):
        raise ValueError(f"env joints {env.unwrapped.joint_names} differ from the schema's {list(joints)}")
    dt = float(env.unwrapped.dt)
    rows, reason = [], "horizon"
    for k, (reward, terminated, truncated, info) in enumerate(episode_steps(env, policy, max_steps, EVAL_RESET_SEED)):
        rows.append(step_row((k + 1) * dt, info, reward, joints))
        if terminated or truncated:
            reason = info.get("termination_reason") or ("truncated" if truncated else "terminated")
    return pd.DataFrame(rows), reason


def evaluate(config: dict[str, Any], policy: PolicyLike, mode: str, terrain: str, out: str | Path,
             policy_seed: int, policy_path: str = "") -> Path:
    """Roll out and write ``out``; returns its path."""
    if mode not in ARM_MODES:
        raise ValueError(f"--mode must be one of {list(ARM_MODES)}, got {mode!r}")
    kind, terrain_seed = parse_terrain(terrain, list(config["terrain_seeds"]))
    env = make_env(config, mode, kind, terrain_seed)
    try:
        steps = horizon_steps(config)
        df, reason = rollout(env, policy, mode, steps)
        meta = {"mode": mode, "seed": int(policy_seed), "terrain": terrain, "terrain_seed": int(terrain_seed),
                "horizon_steps": steps, "control_dt_s": float(env.unwrapped.dt),
                "total_mass_kg": total_mass_kg(env), "initial_z_m": float(env.unwrapped.initial_torso_height_m),
                "joints": list(active_joints(mode)), "policy": str(policy_path), "termination_reason": reason,
                "reset_seed": EVAL_RESET_SEED, "n_steps": int(len(df))}
    finally:
        env.close()
    return write_parquet(df, out, eval_schema(mode), meta)


def _policy_seed(policy, path: str) -> int:
    seed = getattr(policy, "meta", {}).get("seed") if hasattr(policy, "meta") else None
    if seed is None:
        m = re.search(r"seed(\d+)", path)
        if m is None:
            raise ValueError(f"--policy {path!r}: no seed in the policy file or its path")
        seed = int(m.group(1))
    return int(seed)


def main(argv: list[str] | None = None) -> int:
    from armswing.agent.policy import load_policy
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing evaluate", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--policy", required=True)
    parser.add_argument("--mode", required=True, choices=list(ARM_MODES))
    parser.add_argument("--terrain", required=True, help="flat or rough<K>, K indexing config terrain_seeds")
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    policy = load_policy(args.policy)
    if getattr(policy, "arm_mode", None) not in (None, args.mode):
        raise ValueError(f"--policy {args.policy!r} was trained for arm_mode {policy.arm_mode!r}, not --mode {args.mode!r}")
    out = evaluate(config, policy, args.mode, args.terrain, args.out, _policy_seed(policy, args.policy), args.policy)
    print(f"armswing evaluate: wrote {out}", file=sys.stderr)
    return 0
