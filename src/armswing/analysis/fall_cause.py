"""Why the relief ladder's rollouts fall (issue 39, D-analysis-17).

Each rollout of the relief ladder again (``stability.relief_ladder``'s: reset seed = policy seed, every terrain seed
at each level of ``evaluate.relief_ladder_m``, stopped at ``walk_check.rough_distance_m`` or
``walk_check.rough_max_s``), here in a ``BatchWalker`` (``batch_rollout.BatchRollout``), with per rollout:

* ``ending``: ``covered``; for a tilt fall the axis at ``env.max_tilt_rad`` (roll = about the walking axis y, pitch
  = about x, yaw); otherwise the termination reason (or ``horizon``) — :func:`ending`;
* for a fall, the strides (heel strikes / 2) from the first heel strike after ``metrics.steady_state_skip_s`` whose
  torso roll is more than the threshold from that foot's flat mean, to the fall; threshold =
  max(``large_roll_factor`` × s, ``large_roll_min_rad``), s the spread of roll at heel strikes (about each foot's
  mean) in a flat rollout of ``walk_check.flat_horizon_s`` after ``steady_state_skip_s`` — :func:`roll_reference`;
* the slope under the last stance feet: the least-squares plane through the height map under each foot's sole
  spheres at its last heel strike before the end — :func:`plane_slope_deg`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from armswing.analysis.batch_rollout import BatchRollout, Recorder
from armswing.analysis.schema import Column, Schema
from armswing.analysis.sensitivity import FootKinematics, merged_strikes
from armswing.gait import debounce_samples

AXES = ("pitch", "roll", "yaw")  # the env's torso_euler_rad order (about x, y, z)
SIDES = ("right", "left")

f, i, b, s = "float64", "int64", "bool", "string"
SCHEMA = Schema("stability_fall_cause", (
    Column("mode", s, "", "arm mode"), Column("seed", i, "", "policy seed"),
    Column("rms_m", f, "m", "terrain RMS height (evaluate.relief_ladder_m)"),
    Column("terrain_index", i, "", "K of terrain_seeds[K]"),
    Column("terrain_seed", i, "", "terrain seed"),
    Column("covers", b, "", "walk_check.rough_distance_m without a fall"),
    Column("fell", b, "", "ended in a termination other than track_end"),
    Column("distance_m", f, "m", "forward distance before the end"),
    Column("duration_s", f, "s", "rollout length"),
    Column("ending", s, "", "covered | roll | pitch | yaw | a termination reason | horizon"),
    Column("flat_roll_spread_rad", f, "rad", "SD of roll at heel strikes about each foot's mean, flat rollout"),
    Column("large_roll_threshold_rad", f, "rad", "max(large_roll_factor × spread, large_roll_min_rad)"),
    Column("first_large_roll_s", f, "s", "time of the first heel strike with a large roll deviation (NaN: none)"),
    Column("strides_large_roll_to_fall", f, "strides", "heel strikes after it up to the fall / 2 (NaN: none or no fall)"),
    *(Column(f"slope_{side}_deg", f, "deg", f"slope of the plane under the {side} foot at its last heel strike")
      for side in SIDES),
    *(Column(f"cross_slope_{side}_deg", f, "deg", "its cross-slope atan(∂h/∂x) (> 0: rising to +x)") for side in SIDES),
    Column("max_slope_deg", f, "deg", "the larger of the two feet's slopes"),
))
del f, i, b, s


# ------------------------------------------------------------------------------ pure pieces
def ending(reason: str, euler_rad: np.ndarray, covered: bool, max_tilt_rad: float) -> str:
    """``covered``, the tilt axis at the limit for a ``fell_tilt`` ending, else the termination reason."""
    if covered:
        return "covered"
    reason = reason or "horizon"
    if reason != "fell_tilt":
        return str(reason)
    over = np.abs(np.asarray(euler_rad, dtype=float)) >= max_tilt_rad - 1e-9
    return AXES[int(np.argmax(over))] if over.any() else "fell_tilt"


def roll_reference(feet: np.ndarray, roll_rad: np.ndarray) -> tuple[np.ndarray, float]:
    """Each foot's mean roll at its heel strikes and the spread (population SD of every strike's roll about its
    foot's mean); NaN where a foot has fewer than 2 strikes."""
    feet, roll = np.asarray(feet), np.asarray(roll_rad, float)
    means = np.array([roll[feet == side].mean() if (feet == side).sum() >= 2 else math.nan for side in (0, 1)])
    if not np.isfinite(means).all():
        return means, math.nan
    return means, float(np.std(roll - means[feet]))


def first_large(samples: np.ndarray, feet: np.ndarray, roll_rad: np.ndarray, means: np.ndarray,
                threshold: float, from_sample: int) -> int | None:
    """Index of the first strike at or after ``from_sample`` whose roll is more than ``threshold`` from its foot's
    mean, or None."""
    dev = np.abs(np.asarray(roll_rad, float) - np.asarray(means)[feet])
    hits = np.flatnonzero((np.asarray(samples) >= from_sample) & (dev > threshold))
    return int(hits[0]) if hits.size else None


def plane_slope_deg(x_m: np.ndarray, y_m: np.ndarray, z_m: np.ndarray) -> tuple[float, float]:
    """(slope, cross-slope) in degrees of the least-squares plane z = c + gx·x + gy·y through the points:
    atan(√(gx² + gy²)) and atan(gx)."""
    a = np.column_stack([np.ones(len(x_m)), x_m, y_m])
    (_, gx, gy), *_ = np.linalg.lstsq(a, np.asarray(z_m, float), rcond=None)
    return math.degrees(math.atan(math.hypot(gx, gy))), math.degrees(math.atan(gx))


# ------------------------------------------------------------------------------ the measure
def _flat_reference(policy, mode: str, seed: int, config: dict, debounce: int) -> tuple[np.ndarray, float]:
    dt = float(config["env"]["control_dt_s"])
    steps = int(round(float(config["walk_check"]["flat_horizon_s"]) / dt))
    batch = BatchRollout(policy, mode, config, 1, "flat", steps, reset_seeds=[seed])
    rec = Recorder(batch.walker)
    batch.run(steps, None, lambda k, failed, infos: bool(failed.any()), rec)
    r = rec.arrays()
    samples, feet = merged_strikes(r["contact"][:, 0], debounce)
    keep = samples >= int(round(float(config["metrics"]["steady_state_skip_s"]) / dt))
    return roll_reference(feet[keep], r["euler"][samples[keep], 0, 1])


def fall_cause(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    crit, fc = config["walk_check"], config["stability"]["fall_cause"]
    dt = float(config["env"]["control_dt_s"])
    debounce = debounce_samples(config["metrics"]["contact_debounce_s"], dt)
    skip = int(round(float(config["metrics"]["steady_state_skip_s"]) / dt))
    max_tilt = float(config["env"]["max_tilt_rad"])
    means, spread = _flat_reference(policy, mode, seed, config, debounce)
    threshold = float(fc["large_roll_min_rad"])
    if math.isfinite(spread):
        threshold = max(float(fc["large_roll_factor"]) * spread, threshold)
    if not np.isfinite(means).all():
        means = np.zeros(2)  # no flat gait to compare with: deviations from level
    steps = int(round(float(crit["rough_max_s"]) / dt))
    rows = []
    for rms in [float(v) for v in config["evaluate"]["relief_ladder_m"]]:  # checked by stability.run_measure
        for k, ts in enumerate(config["terrain_seeds"]):
            batch = BatchRollout(policy, mode, config, 1, "rough", steps, terrain_seed=int(ts), reset_seeds=[seed],
                                 env_overrides={"terrain_rms_height_m": rms})
            walker = batch.walker
            y0 = float(walker.core.index.initial_qpos[1])
            rec = Recorder(walker)

            def stop(step, failed, infos, y0=y0):
                return bool(failed.any() or infos["torso_pos_m"][0, 1] - y0 >= crit["rough_distance_m"])

            batch.run(steps, None, stop, rec)
            r = rec.arrays()
            fell = bool(r["failed"][-1, 0])
            distance = float(r["pos"][-1, 0, 1] - y0)
            covers = bool(not fell and distance >= crit["rough_distance_m"] - 1e-6)
            reason = str(r["reason"][-1, 0]) if walker.terminated[0] else ""
            row = {"mode": mode, "seed": seed, "rms_m": rms, "terrain_index": k, "terrain_seed": int(ts),
                   "covers": covers, "fell": fell, "distance_m": distance, "duration_s": len(r["pos"]) * dt,
                   "ending": ending(reason, r["euler"][-1, 0], covers, max_tilt), "flat_roll_spread_rad": spread,
                   "large_roll_threshold_rad": threshold, "first_large_roll_s": math.nan,
                   "strides_large_roll_to_fall": math.nan, "max_slope_deg": math.nan,
                   **{f"{p}slope_{side}_deg": math.nan for side in SIDES for p in ("", "cross_")}}
            if fell:
                row.update(_cause(r, walker, means, threshold, skip, debounce, dt))
            rows.append(row)
            log(f"fall_cause {mode} seed {seed}: rms {rms} m terrain {ts}: {row['ending']}, {distance:.2f} m, "
                f"strides from large roll {row['strides_large_roll_to_fall']}, max slope {row['max_slope_deg']:.3g}°")
    return pd.DataFrame(rows)


def _cause(r: dict, walker, means: np.ndarray, threshold: float, skip: int, debounce: int, dt: float) -> dict:
    samples, feet = merged_strikes(r["contact"][:, 0], debounce)
    roll = r["euler"][samples, 0, 1]
    out: dict = {}
    j = first_large(samples, feet, roll, means, threshold, skip)
    if j is not None:
        out["first_large_roll_s"] = float((samples[j] + 1) * dt)
        out["strides_large_roll_to_fall"] = float(len(samples) - 1 - j) / 2.0
    planes = walker.core.tangent_planes
    kin = FootKinematics(walker)
    slopes = []
    for side, name in enumerate(SIDES):
        own = samples[feet == side]
        if not own.size or planes is None:
            continue
        _, spheres = kin(r["qpos"][own[-1], 0])
        pts = spheres[0, side]
        z, _, _ = planes.surface(pts[:, 0], pts[:, 1])
        slope, cross = plane_slope_deg(pts[:, 0], pts[:, 1], z)
        out[f"slope_{name}_deg"], out[f"cross_slope_{name}_deg"] = slope, cross
        slopes.append(slope)
    if slopes:
        out["max_slope_deg"] = float(max(slopes))
    return out
