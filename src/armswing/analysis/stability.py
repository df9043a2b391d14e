"""Stability of a returned policy (issue 24): relief ladder, flat staying power, step and push tolerance, margins.

``armswing stability --config FILE --policy FILE --mode MODE --measure MEASURE --out FILE`` writes one
policy's ``results/stability/{mode}/seed{seed}/{measure}.parquet``; ``armswing stability-gather
--inputs FILE... --out-dir DIR`` concatenates them into ``{measure}.parquet`` per measure.

Measures (``MEASURES``; the schemas below give every column and unit):

* ``relief_ladder`` — every terrain seed (config ``terrain_seeds``) at each RMS height of
  ``evaluate.relief_ladder_m``, rolled out as walk-check's rough check does (reset seed = policy seed,
  ``walk_check.rough_max_s``, stopped at ``walk_check.rough_distance_m``): covers 20 m?, distance before
  a fall (D-analysis-12).
* ``flat_60s`` — ``stability.flat_horizon_s`` on flat ground from ``stability.flat_start_states``
  start states (reset seeds 2000, 2001, …; no other stage uses them), with the margins of each
  rollout: the smallest gap to the pitch limit (``env.max_tilt_rad`` − max |pitch|) and Hof's
  medio-lateral margin of stability (D-analysis-15), over the steady-state window
  (``metrics.steady_state_skip_s`` on).
* ``step_tolerance`` — the largest step down / up (height h across the track, edge at
  ``stability.step_y_m`` shifted by phase × stride length) the policy passes by ``stability.step_pass_m``
  without a termination, found by bisection, at each phase of ``stability.phases`` (D-analysis-13); in
  mm and % of leg length.
* ``push_tolerance`` — the largest lateral (+x) and sagittal (+y) torso impulse (N·s, one control step,
  ``BatchWalker.push``) after which the policy goes ``stability.survive_s`` without a termination, by
  bisection at each phase (D-analysis-14).
* ``sensitivity`` — gait sensitivity (issue 39, D-analysis-16; ``analysis.sensitivity``): one row per policy.
* ``fall_cause`` — the relief ladder's rollouts with the axis each ends on, the strides from the first large roll
  deviation and the slope under the last stance feet (D-analysis-17; ``analysis.fall_cause``).

A phase φ is the time t_hs + φ·T after the first right heel strike t_hs at or after ``stability.settle_s``
of the undisturbed rollout (evaluation's reset seed 0), T its median right-stride period. A policy
without two right heel strikes after ``settle_s`` has no steady gait: its tolerances are 0 (status
``no_steady_gait``); one that fails undisturbed has 0 (``fails_undisturbed``); one that survives the top
of the bracket has the top (``at_upper_bound``, a lower bound).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from armswing.analysis import fall_cause as fall_cause_mod
from armswing.analysis import sensitivity as sensitivity_mod
from armswing.analysis.batch_rollout import BatchRollout, leg_length_m
from armswing.analysis.evaluate import _policy_seed
from armswing.analysis.schema import ARM_MODES, Column, Schema, read_parquet, write_parquet
from armswing.gait import debounce_samples, flat_passes, heel_strikes, rollout_policy, rough_covers

MEASURES = ("relief_ladder", "flat_60s", "step_tolerance", "push_tolerance", "sensitivity", "fall_cause")
FLAT_60S_FIRST_RESET_SEED = 2000
"""Start states of the flat staying-power rollouts: reset seeds 2000 … 2999, which no other stage uses
(evaluation 0, walk-check the policy seed and 100 …, the returned-policy choice ≥ 1000 drawn at random)."""
GRAVITY_MPS2 = 9.81
PUSH_DIRECTIONS = {"lateral": (1.0, 0.0, 0.0), "sagittal": (0.0, 1.0, 0.0)}
STEP_SIGNS = {"down": -1.0, "up": 1.0}

f, i, b, s = "float64", "int64", "bool", "string"
_KEY = (Column("mode", s, "", "arm mode"), Column("seed", i, "", "policy seed"))
SCHEMAS = {
    "relief_ladder": Schema("stability_relief_ladder", _KEY + (
        Column("rms_m", f, "m", "terrain RMS height (evaluate.relief_ladder_m)"),
        Column("terrain_index", i, "", "K of terrain_seeds[K]"),
        Column("terrain_seed", i, "", "terrain seed"),
        Column("covers", b, "", "walk_check.rough_distance_m without a fall"),
        Column("fell", b, "", "the rollout ended in a fall (or another termination)"),
        Column("distance_m", f, "m", "forward distance before the fall or the stop"),
        Column("duration_s", f, "s", "rollout length"),
        Column("mean_vy_mps", f, "m/s", "distance / duration"),
        Column("mean_abs_x_m", f, "m", "mean |torso x|"),
        Column("termination_reason", s, "", "env termination reason ('' = none)"),
    )),
    "flat_60s": Schema("stability_flat_60s", _KEY + (
        Column("reset_seed", i, "", "start state (2000 + k)"),
        Column("survives", b, "", "stability.flat_horizon_s without a fall or termination"),
        Column("passes_walk_check", b, "", "walk-check's flat criterion on this rollout"),
        Column("duration_s", f, "s", "rollout length"),
        Column("distance_m", f, "m", "forward distance"),
        Column("mean_vy_mps", f, "m/s", "distance / duration"),
        Column("termination_reason", s, "", "env termination reason ('' = none)"),
        Column("pitch_margin_min_rad", f, "rad", "env.max_tilt_rad − max |pitch| over the steady-state window"),
        Column("mos_ml_min_m", f, "m", "smallest medio-lateral margin of stability (Hof) in stance"),
        Column("mos_ml_mean_m", f, "m", "mean medio-lateral margin of stability in stance"),
    )),
    "step_tolerance": Schema("stability_step_tolerance", _KEY + (
        Column("direction", s, "", "down | up"),
        Column("phase", f, "", "stride fraction after a right heel strike"),
        Column("step_y_m", f, "m", "the edge's forward position"),
        Column("tolerance_m", f, "m", "largest step height passed"),
        Column("tolerance_mm", f, "mm", "the same in mm"),
        Column("tolerance_pct_leg", f, "%", "the same in % of leg length"),
        Column("status", s, "", "bisected | at_upper_bound | fails_undisturbed | no_steady_gait"),
    )),
    "push_tolerance": Schema("stability_push_tolerance", _KEY + (
        Column("direction", s, "", "lateral (+x) | sagittal (+y)"),
        Column("phase", f, "", "stride fraction after a right heel strike"),
        Column("push_time_s", f, "s", "start of the push's control step"),
        Column("tolerance_ns", f, "N·s", "largest torso impulse survived"),
        Column("status", s, "", "bisected | at_upper_bound | fails_undisturbed | no_steady_gait"),
    )),
    "sensitivity": sensitivity_mod.SCHEMA,
    "fall_cause": fall_cause_mod.SCHEMA,
}
del f, i, b, s


def check_measure(measure: str) -> str:
    if measure not in MEASURES:
        raise ValueError(f"--measure must be one of {list(MEASURES)}, got {measure!r}")
    return measure


def check_ladder(levels) -> list[float]:
    """``evaluate.relief_ladder_m`` as floats; ValueError naming the key unless every level is > 0."""
    out = []
    for v in levels:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"evaluate.relief_ladder_m: every level must be an RMS height in m > 0, got {v!r} "
                             f"in {list(levels)}")
        out.append(float(v))
    return out


# ------------------------------------------------------------------------------ pure pieces
def xcom(x_m: np.ndarray, v_mps: np.ndarray, leg_length: float, g: float = GRAVITY_MPS2) -> np.ndarray:
    """Hof's extrapolated centre of mass x + v / ω0, ω0 = √(g / l)."""
    return np.asarray(x_m, float) + np.asarray(v_mps, float) / math.sqrt(g / leg_length)


def mos_ml(xcom_m: np.ndarray, right_edge_m: np.ndarray, left_edge_m: np.ndarray, right_stance: np.ndarray,
           left_stance: np.ndarray) -> np.ndarray:
    """Medio-lateral margin of stability per sample (m): right stance → right foot's outer (+x) edge − XcoM;
    left stance → XcoM − left foot's outer (−x) edge; double stance → the smaller; flight → NaN."""
    r = np.asarray(right_edge_m, float) - xcom_m
    le = xcom_m - np.asarray(left_edge_m, float)
    rs, ls = np.asarray(right_stance, bool), np.asarray(left_stance, bool)
    return np.where(rs & ls, np.minimum(r, le), np.where(rs, r, np.where(ls, le, np.nan)))


def bisect_largest(survives: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray,
                   iterations: int) -> tuple[np.ndarray, list[str]]:
    """The largest disturbance survived in [lo, hi] for n branches at once.

    ``survives(x, active)`` judges disturbances ``x`` (n,) for the ``active`` branches (others may return
    anything; it is never called with no active branch). Tests lo, then hi, then halves [survived, failed]
    ``iterations`` times. Returns the largest value known to survive (lo where lo fails) and a status per
    branch: ``bisected``, ``at_upper_bound`` or ``fails_undisturbed``."""
    lo, hi = np.asarray(lo, float).copy(), np.asarray(hi, float).copy()
    every = np.ones(lo.shape, bool)
    ok_lo = np.asarray(survives(lo, every), bool)
    ok_hi = (np.asarray(survives(hi, ok_lo), bool) if ok_lo.any() else np.zeros(lo.shape, bool)) & ok_lo
    a, z = lo.copy(), hi.copy()
    active = ok_lo & ~ok_hi
    for _ in range(int(iterations)):
        if not active.any():
            break
        mid = (a + z) / 2
        ok = np.asarray(survives(mid, active), bool)
        a = np.where(active & ok, mid, a)
        z = np.where(active & ~ok, mid, z)
    value = np.where(ok_hi, hi, a)
    status = ["at_upper_bound" if h else "bisected" if o else "fails_undisturbed" for o, h in zip(ok_lo, ok_hi,
                                                                                                   strict=True)]
    return value, status


def gait_timing(right_contact: np.ndarray, y_m: np.ndarray, dt: float, settle_s: float,
                debounce_steps: int) -> dict[str, float] | None:
    """First right heel strike at or after ``settle_s`` (s), median right-stride period T (s) and stride
    length (m) from an undisturbed rollout; None without two right strikes after ``settle_s``."""
    strikes = heel_strikes(np.asarray(right_contact, bool), debounce_steps)
    strikes = strikes[strikes * dt >= settle_s - 1e-9]
    if len(strikes) < 2:
        return None
    y = np.asarray(y_m, float)
    return {"t_strike_s": float(strikes[0] * dt), "period_s": float(np.median(np.diff(strikes)) * dt),
            "stride_m": float(np.median(np.diff(y[strikes]))), "y_strike_m": float(y[strikes[0]])}


def _undisturbed_timing(policy, mode: str, config: dict, terrain: str = "flat") -> dict[str, float] | None:
    st = config["stability"]
    dt = float(config["env"]["control_dt_s"])
    steps = int(round((st["settle_s"] + 3.0) / dt)) + 1  # settle, then room for two strides of ≤ 1.5 s
    batch = BatchRollout(policy, mode, config, 1, terrain, steps)
    hist = batch.run(steps)
    if any(h[0][0] for h in hist):
        failed_at = next(k for k, h in enumerate(hist) if h[0][0])
        hist = hist[:failed_at]
    if not hist:
        return None
    contact = np.array([h[2][0] for h in hist])
    y = np.array([h[1][0] for h in hist])
    return gait_timing(contact, y, dt, st["settle_s"], debounce_samples(config["metrics"]["contact_debounce_s"], dt))


def push_tolerance(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    st = config["stability"]
    dt = float(config["env"]["control_dt_s"])
    branches = [(d, p) for d in st["push_directions"] for p in st["phases"]]
    timing = _undisturbed_timing(policy, mode, config)
    rows = []
    if timing is None:
        log(f"push_tolerance {mode} seed {seed}: no steady gait after {st['settle_s']} s; tolerances 0")
        return pd.DataFrame([{"mode": mode, "seed": seed, "direction": d, "phase": float(p), "push_time_s": math.nan,
                              "tolerance_ns": 0.0, "status": "no_steady_gait"} for d, p in branches])
    push_step = np.array([int(round((timing["t_strike_s"] + p * timing["period_s"]) / dt)) for _, p in branches])
    unit = np.array([PUSH_DIRECTIONS[d] for d, _ in branches])
    window = int(round(st["survive_s"] / dt))
    max_steps = int(push_step.max()) + window + 1

    def survives(x: np.ndarray, active: np.ndarray) -> np.ndarray:
        idx = np.flatnonzero(active)
        batch = BatchRollout(policy, mode, config, len(idx), "flat", max_steps)

        def before(k: int) -> None:
            hit = np.flatnonzero(push_step[idx] == k)
            if hit.size:
                batch.walker.push(hit, x[idx][hit, None] * unit[idx][hit])

        hist = batch.run(max_steps, before)
        failed = np.zeros(len(idx), bool)
        for k, (f, _, _) in enumerate(hist):
            failed |= f & (k <= push_step[idx] + window)
        out = np.zeros(len(x), bool)
        out[idx] = ~failed
        log(f"push_tolerance {mode} seed {seed}: tried {np.round(x[idx], 3).tolist()} N·s -> survived "
            f"{(~failed).tolist()}")
        return out

    n = len(branches)
    value, status = bisect_largest(survives, np.zeros(n), np.full(n, float(st["push_max_impulse_ns"])),
                                   st["bisection_iterations"])
    for (d, p), k, v, stt in zip(branches, push_step, value, status, strict=True):
        rows.append({"mode": mode, "seed": seed, "direction": d, "phase": float(p), "push_time_s": float(k * dt),
                     "tolerance_ns": float(v), "status": stt})
    return pd.DataFrame(rows)


def step_tolerance(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    st = config["stability"]
    dt = float(config["env"]["control_dt_s"])
    branches = [(d, p) for d in st["step_directions"] for p in st["phases"]]
    leg = leg_length_m()
    timing = _undisturbed_timing(policy, mode, config)
    stride = timing["stride_m"] if timing is not None else 0.0
    edge = np.array([float(st["step_y_m"]) + p * stride for _, p in branches])
    sign = np.array([STEP_SIGNS[d] for d, _ in branches])
    if timing is None:
        log(f"step_tolerance {mode} seed {seed}: no steady gait after {st['settle_s']} s; tolerances 0")
        value, status = np.zeros(len(branches)), ["no_steady_gait"] * len(branches)
    else:
        max_steps = int(round(float(st["step_max_s"]) / dt))

        def survives(h: np.ndarray, active: np.ndarray) -> np.ndarray:
            idx = np.flatnonzero(active)
            batch = BatchRollout(policy, mode, config, len(idx), "step", max_steps)
            goal = edge[idx] + float(st["step_pass_m"])
            reached = np.zeros(len(idx), bool)
            failed = np.zeros(len(idx), bool)

            def before(k: int) -> None:
                if k == 0:  # after the reset: each member's own step
                    batch.walker.place_step(np.arange(len(idx)), edge[idx], sign[idx] * h[idx])

            def stop(k, f, infos):
                nonlocal reached, failed
                failed |= f & ~reached
                reached |= (infos["torso_pos_m"][:, 1] >= goal) & ~failed
                return bool((reached | failed).all())

            batch.run(max_steps, before, stop)
            out = np.zeros(len(h), bool)
            out[idx] = reached & ~failed
            log(f"step_tolerance {mode} seed {seed}: tried {np.round(sign[idx] * h[idx], 4).tolist()} m -> passed "
                f"{out[idx].tolist()}")
            return out

        n = len(branches)
        value, status = bisect_largest(survives, np.zeros(n), np.full(n, float(st["step_max_height_m"])),
                                       st["bisection_iterations"])
    return pd.DataFrame([{"mode": mode, "seed": seed, "direction": d, "phase": float(p), "step_y_m": float(e),
                          "tolerance_m": float(v), "tolerance_mm": 1000.0 * float(v),
                          "tolerance_pct_leg": 100.0 * float(v) / leg, "status": stt}
                         for (d, p), e, v, stt in zip(branches, edge, value, status, strict=True)])


# ---------------------------------------------------------------------- rollout-based measures
def relief_ladder(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    crit = config["walk_check"]
    rows = []
    for rms in check_ladder(config["evaluate"]["relief_ladder_m"]):
        env_kwargs = {**config["env"], "terrain_rms_height_m": rms}
        for k, ts in enumerate(config["terrain_seeds"]):
            r, _ = rollout_policy(policy, mode, seed, "rough", int(ts), env_kwargs, crit["rough_max_s"],
                                  stop_at_y_m=crit["rough_distance_m"],
                                  contact_debounce_s=config["metrics"]["contact_debounce_s"])
            rows.append({"mode": mode, "seed": seed, "rms_m": rms, "terrain_index": k, "terrain_seed": int(ts),
                         "covers": rough_covers(r, crit), "fell": r.fell, "distance_m": r.distance_m,
                         "duration_s": r.duration_s, "mean_vy_mps": r.mean_vy_mps, "mean_abs_x_m": r.mean_abs_x_m,
                         "termination_reason": r.termination_reason})
            log(f"relief_ladder {mode} seed {seed}: rms {rms} m terrain {ts}: {r.distance_m:.2f} m "
                f"covers={rows[-1]['covers']}")
    return pd.DataFrame(rows)


def margin_model(mode: str, env_kwargs: dict):
    """(MjModel, its ModelIndex, EnvParams) of ``mode`` on flat ground: what :func:`margins` replays a
    rollout's states on, built once per policy."""
    from armswing.sim import model as model_mod
    from armswing.sim.core import EnvParams

    params = EnvParams.from_kwargs(env_kwargs)
    m = model_mod.load_model(mode, "flat", 0, **params.model_kwargs())
    return m, model_mod.index_model(m, mode), params


def margins(states: np.ndarray, model, dt: float, skip_s: float, contact_height_m: float) -> dict[str, float]:
    """Pitch and medio-lateral margins of a flat rollout from its qpos history (one row per control step),
    replayed on ``model`` (:func:`margin_model`)."""
    import mujoco

    from armswing.sim import model as model_mod
    from armswing.sim.core import quat_to_euler

    m, index, params = model
    d = mujoco.MjData(m)
    r = model_mod.FOOT_SPHERE_RADIUS_M
    n = len(states)
    com = np.empty(n)
    edges = np.empty((n, 2))
    low = np.empty((n, 2))
    for k, q in enumerate(states):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        com[k] = d.subtree_com[0, 0]
        for side, ids in enumerate(index.foot_geom_ids):
            p = d.geom_xpos[ids]
            edges[k, side] = p[:, 0].max() + r if side == 0 else p[:, 0].min() - r
            low[k, side] = p[:, 2].min() - r
    start = int(round(skip_s / dt))
    if n - start < 3:
        return {"pitch_margin_min_rad": math.nan, "mos_ml_min_m": math.nan, "mos_ml_mean_m": math.nan}
    v = np.gradient(com, dt)
    mos = mos_ml(xcom(com, v, leg_length_m()), edges[:, 0], edges[:, 1], low[:, 0] < contact_height_m,
                 low[:, 1] < contact_height_m)[start:]
    pitch = quat_to_euler(np.asarray(states)[start:, 3:7])[:, 0]
    finite = mos[np.isfinite(mos)]
    return {"pitch_margin_min_rad": float(params.max_tilt_rad - np.abs(pitch).max()),
            "mos_ml_min_m": float(finite.min()) if finite.size else math.nan,
            "mos_ml_mean_m": float(finite.mean()) if finite.size else math.nan}


def flat_60s(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    st = config["stability"]
    dt = float(config["env"]["control_dt_s"])
    rows = []
    crit = config["walk_check"]
    model = margin_model(mode, config["env"])
    for k in range(int(st["flat_start_states"])):
        reset = FLAT_60S_FIRST_RESET_SEED + k
        r, states = rollout_policy(policy, mode, reset, "flat", 0, config["env"], st["flat_horizon_s"],
                                   record_states=True, contact_debounce_s=config["metrics"]["contact_debounce_s"])
        mg = margins(states, model, dt, config["metrics"]["steady_state_skip_s"], st["contact_height_m"])
        rows.append({"mode": mode, "seed": seed, "reset_seed": reset, "survives": not r.fell,
                     "passes_walk_check": flat_passes(r, crit), "duration_s": r.duration_s,
                     "distance_m": r.distance_m, "mean_vy_mps": r.mean_vy_mps,
                     "termination_reason": r.termination_reason, **mg})
        log(f"flat_60s {mode} seed {seed}: start state {reset}: {r.duration_s:.1f} s, {r.distance_m:.1f} m, "
            f"pitch margin {mg['pitch_margin_min_rad']:.3f} rad, MoS_ML min {mg['mos_ml_min_m']:.3f} m")
    return pd.DataFrame(rows)


MEASURE_FUNCTIONS = {"relief_ladder": relief_ladder, "flat_60s": flat_60s, "step_tolerance": step_tolerance,
                     "push_tolerance": push_tolerance, "sensitivity": sensitivity_mod.sensitivity,
                     "fall_cause": fall_cause_mod.fall_cause}


def run_measure(policy, mode: str, seed: int, measure: str, config: dict, out: str | Path, log=print) -> Path:
    check_measure(measure)
    if mode not in ARM_MODES:
        raise ValueError(f"--mode must be one of {list(ARM_MODES)}, got {mode!r}")
    check_ladder(config["evaluate"]["relief_ladder_m"])
    df = MEASURE_FUNCTIONS[measure](policy, mode, seed, config, log)
    meta = {"measure": measure, "mode": mode, "seed": int(seed), "stability": config["stability"],
            "relief_ladder_m": config["evaluate"]["relief_ladder_m"], "terrain_seeds": config["terrain_seeds"],
            "leg_length_m": leg_length_m()}
    return write_parquet(df, out, SCHEMAS[measure], meta)


def measure_of(path: str | Path) -> str:
    """The measure a per-policy file holds, from its name (``{measure}.parquet``)."""
    return check_measure(Path(path).stem)


def gather(inputs: list[str | Path], out_dir: str | Path) -> list[Path]:
    """Concatenate per-policy files into ``out_dir/{measure}.parquet`` for every measure present."""
    by_measure: dict[str, list[pd.DataFrame]] = {}
    for p in inputs:
        m = measure_of(p)
        by_measure.setdefault(m, []).append(read_parquet(p, SCHEMAS[m])[0])
    written = []
    for m in MEASURES:
        if m in by_measure:
            df = pd.concat(by_measure[m], ignore_index=True).sort_values(["mode", "seed"], kind="stable")
            written.append(write_parquet(df, Path(out_dir) / f"{m}.parquet", SCHEMAS[m], {"measure": m}))
    return written


def load_stability(stability_dir: str | Path) -> dict[str, pd.DataFrame]:
    """Every gathered ``{measure}.parquet`` in ``stability_dir`` (missing ones are left out)."""
    out = {}
    for m in MEASURES:
        p = Path(stability_dir) / f"{m}.parquet"
        if p.is_file():
            out[m] = read_parquet(p, SCHEMAS[m])[0]
    return out


def main(argv: list[str] | None = None) -> int:
    from armswing.agent.policy import load_policy
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing stability", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--policy", required=True)
    parser.add_argument("--mode", required=True, choices=list(ARM_MODES))
    parser.add_argument("--measure", required=True, help=f"one of {list(MEASURES)}")
    parser.add_argument("--out", required=True)
    parser.add_argument("--log", default=None, help="also append progress lines to this file")
    args = parser.parse_args(argv)
    check_measure(args.measure)
    config = load_config(args.config)
    policy = load_policy(args.policy)
    if getattr(policy, "arm_mode", None) not in (None, args.mode):
        raise ValueError(f"--policy {args.policy!r} was trained for arm_mode {policy.arm_mode!r}, not --mode {args.mode!r}")
    log_fh = open(args.log, "a") if args.log else None  # noqa: SIM115

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)
        if log_fh:
            print(line, file=log_fh, flush=True)

    try:
        out = run_measure(policy, args.mode, _policy_seed(policy, args.policy), args.measure, config, args.out, log)
        log(f"armswing stability: wrote {out}")
    finally:
        if log_fh:
            log_fh.close()
    return 0


def gather_main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing stability-gather",
                                     description="Concatenate per-policy stability files into one per measure.")
    parser.add_argument("--inputs", nargs="+", required=True, help="results/stability/{mode}/seed{seed}/{measure}.parquet")
    parser.add_argument("--out-dir", required=True)
    args = parser.parse_args(argv)
    for p in gather(args.inputs, args.out_dir):
        print(f"armswing stability-gather: wrote {p}", file=sys.stderr)
    return 0


