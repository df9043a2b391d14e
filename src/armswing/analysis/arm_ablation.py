"""The arms alone, on identical legs (issue 38): each fixed-mode policy's legs drive the anti-normal body
while a scripted law moves the shoulders (``arm_laws.ScriptedArms``). No training: the legs are the same
for every law, so what changes between laws is what the arms do.

``armswing arm-ablation --config FILE --policy FILE --out-dir DIR [--log FILE]`` measures one parent with
every law of config ``arm_ablation`` and writes ``DIR/{flat,push_tolerance,relief_ladder}.parquet``;
``armswing arm-ablation-gather --inputs FILE... --out-dir DIR`` concatenates the parents' files and writes
``summary.csv`` (law × measure, per-parent medians, :func:`summary`). ``armswing arm-ablation --calibrate
--policy FILE... --numbers numbers.json --out FILE`` records the rule behind the matched gain
(:func:`calibrate_gain`).

Laws (:func:`laws`): held (set-points 0, the start pose), D-walk-27's held asymmetric posture (right
+``posture_rad``, left −), and the ipsilateral and contralateral phase laws at each of ``gains``.
Measures per parent × law, each by the project's own code:

* ``flat``: ``flat_horizon_s`` on flat ground from ``flat_start_states`` start states (reset seeds 2000…,
  stability's), in lockstep (``gait.rollout_batch``): survival, speed, each shoulder's correlation with
  its same-side hip (the anti-normal phase, ``modes.arm_leg_phase_correlation``) and range, the mean per
  step of every Table 3 reward term of the anti-normal reward (the env's own), and ``metrics.rollout_metrics``'
  CoT and vertical free moment over the steady-state window;
* ``push_tolerance``: ``stability.push_tolerance`` at ``push_phases`` with ``bisection_iterations``;
* ``relief_ladder``: ``stability.relief_ladder`` at ``relief_ladder_m`` on the config's terrain seeds.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from armswing.analysis.evaluate import _policy_seed
from armswing.analysis.schema import REWARD_TERMS, Column, Schema, read_parquet, write_parquet
from armswing.arm_laws import ArmLaw, ScriptedArms
from armswing.gait import debounce_samples, rollout_batch

#: the body and reward every law runs in: anti-normal's Table 3 reward (D-walk-27's evidence)
BODY_MODE = "anti_normal"
MEASURES = ("flat", "push_tolerance", "relief_ladder")

_F, _I, _B, _S = "float64", "int64", "bool", "string"
LAW_COLUMNS = (
    Column("law", _S, "", "the arm law's name (arm_ablation.laws)"),
    Column("law_kind", _S, "", "held | posture | phase"),
    Column("law_phase", _S, "", "ipsilateral | contralateral | none"),
    Column("law_gain", _F, "rad/rad", "g: shoulder set-point per rad of hip forward swing (0 unless phase)"),
)
_PER_STEP = tuple(Column(f"per_step_{t}", _F, "", f"mean per control step of the weighted {t}")
                  for t in REWARD_TERMS)


def _schemas() -> dict[str, Schema]:
    from armswing.analysis.stability import SCHEMAS

    flat = Schema("arm_ablation_flat", (
        Column("mode", _S, "", "the body (anti_normal)"), Column("seed", _I, "", "the parent's (fixed policy's) seed"),
        *LAW_COLUMNS,
        Column("reset_seed", _I, "", "start state (2000 + k)"),
        Column("survives", _B, "", "arm_ablation.flat_horizon_s without a fall or termination"),
        Column("duration_s", _F, "s", "rollout length"),
        Column("distance_m", _F, "m", "forward distance"),
        Column("mean_vy_mps", _F, "m/s", "distance / duration"),
        Column("alternation", _F, "", "fraction of heel strikes that switch feet"),
        Column("ipsi_corr_right", _F, "", "corr of the right shoulder with the right hip's forward swing"),
        Column("ipsi_corr_left", _F, "", "corr of the left shoulder with the left hip's forward swing"),
        Column("shoulder_range_rad", _F, "rad", "the larger shoulder range of motion over the rollout"),
        Column("episode_return", _F, "", "sum of the anti-normal reward"),
        Column("reward_per_step", _F, "", "episode_return / control steps"),
        *_PER_STEP,
        Column("CoT", _F, "", "mechanical cost of transport over the steady-state window (metrics)"),
        Column("free_moment_rms_nm", _F, "N·m", "RMS vertical free moment over the steady-state window"),
        Column("free_moment_peak_nm", _F, "N·m", "peak |vertical free moment| over the steady-state window"),
    ))
    extra = (*LAW_COLUMNS,)
    return {"flat": flat,
            "push_tolerance": Schema("arm_ablation_push_tolerance", SCHEMAS["push_tolerance"].columns + extra),
            "relief_ladder": Schema("arm_ablation_relief_ladder", SCHEMAS["relief_ladder"].columns + extra)}



def law_name(phase: str, gain: float) -> str:
    return f"{phase}_g{gain:g}"


def laws(section: dict) -> list[ArmLaw]:
    """The laws of config ``arm_ablation``: held, posture, then ipsilateral and contralateral per gain."""
    p = float(section["posture_rad"])
    out = [ArmLaw("held", "held"), ArmLaw("posture", "posture", posture_rad=(p, -p))]
    for g in section["gains"]:
        out += [ArmLaw(law_name(ph, float(g)), "phase", ph, float(g)) for ph in ("ipsilateral", "contralateral")]
    return out


def _law_columns(law: ArmLaw) -> dict:
    return {"law": law.name, "law_kind": law.kind, "law_phase": law.phase, "law_gain": float(law.gain)}


def measure_config(config: dict) -> dict:
    """``config`` with the stability and relief settings the arm ablation measures at (its own sizes)."""
    ab = config["arm_ablation"]
    return {**config, "stability": {**config["stability"], "phases": list(ab["push_phases"]),
                                    "bisection_iterations": int(ab["bisection_iterations"])},
            "evaluate": {**config["evaluate"], "relief_ladder_m": list(ab["relief_ladder_m"])}}


# ------------------------------------------------------------------------------------ flat
class _Steps:
    """What ``gait.rollout_batch``'s ``on_step`` sees, kept per step for the per-rollout frames."""

    KEYS = ("torso_pos_m", "torso_vel_mps", "joint_power_w", "joint_torque_nm", "foot_contact", "free_moment_nm",
            "angular_momentum_z", "fell", *REWARD_TERMS)

    def __init__(self) -> None:
        self.rows: list[dict[str, np.ndarray]] = []

    def __call__(self, t: int, reward: np.ndarray, alive: np.ndarray, infos: dict) -> None:
        self.rows.append({"reward": np.where(alive, reward, 0.0), "alive": alive,
                          **{k: np.array(infos[k], copy=True) for k in self.KEYS}})

    def frame(self, k: int, joints: list[str], dt: float) -> pd.DataFrame:
        """Robot k's steps as an evaluation-style frame (the columns ``metrics.rollout_metrics`` reads)."""
        rows = [r for r in self.rows if r["alive"][k]]
        col = {key: np.array([r[key][k] for r in rows]) for key in ("reward", *self.KEYS)}
        n = len(rows)
        pos = col["torso_pos_m"].reshape(n, 3)
        vel = col["torso_vel_mps"].reshape(n, 3)
        data = {"t_s": (np.arange(n) + 1) * dt, "x_m": pos[:, 0], "y_m": pos[:, 1], "z_m": pos[:, 2],
                "vx_mps": vel[:, 0], "vy_mps": vel[:, 1], "vz_mps": vel[:, 2]}
        for key, prefix in (("joint_power_w", "power"), ("joint_torque_nm", "tau")):
            x = col[key].reshape(n, len(joints))
            data.update({f"{prefix}_{j}_{key.rsplit('_', 1)[1]}": x[:, c] for c, j in enumerate(joints)})
        contact = col["foot_contact"].reshape(n, 2).astype(bool)
        data.update(contact_right=contact[:, 0], contact_left=contact[:, 1], free_moment_nm=col["free_moment_nm"],
                    angmom_z=col["angular_momentum_z"], reward=col["reward"], fell=col["fell"].astype(bool),
                    **{t: col[t] for t in REWARD_TERMS})
        return pd.DataFrame(data)


def body_facts(env_kwargs: dict) -> dict:
    """The body's total mass (kg) and start torso height (m), as an evaluation file records them."""
    import mujoco

    from armswing.analysis.stability import margin_model

    m, index, _ = margin_model(BODY_MODE, env_kwargs)
    return {"total_mass_kg": float(mujoco.mj_getTotalmass(m)), "initial_z_m": float(index.initial_torso_height_m)}


def flat_rollouts(policy: ScriptedArms, seed: int, config: dict, facts: dict) -> pd.DataFrame:
    """One row per start state: the ``flat`` measure of one parent × law (module docstring)."""
    from armswing.analysis.metrics import rollout_metrics
    from armswing.analysis.stability import FLAT_60S_FIRST_RESET_SEED
    from armswing.modes import arm_mode

    ab, env = config["arm_ablation"], config["env"]
    dt = float(env["control_dt_s"])
    resets = [FLAT_60S_FIRST_RESET_SEED + k for k in range(int(ab["flat_start_states"]))]
    steps = _Steps()
    policy.reset()
    rolls = rollout_batch(policy.act, BODY_MODE, resets, env, float(ab["flat_horizon_s"]),
                          contact_debounce_s=config["metrics"]["contact_debounce_s"], on_step=steps)
    joints = list(arm_mode(BODY_MODE).joints)
    meta = {"joints": joints, **facts,
            "contact_debounce_steps": debounce_samples(config["metrics"]["contact_debounce_s"], dt)}
    rows = []
    for k, r in enumerate(rolls):
        df = steps.frame(k, joints, dt)
        m = rollout_metrics(df, meta, float(config["metrics"]["steady_state_skip_s"]))
        n = max(len(df), 1)
        rows.append({"mode": BODY_MODE, "seed": int(seed), **_law_columns(policy.law), "reset_seed": resets[k],
                     "survives": not r.fell, "duration_s": r.duration_s, "distance_m": r.distance_m,
                     "mean_vy_mps": r.mean_vy_mps, "alternation": r.alternation,
                     "ipsi_corr_right": r.arm_phase_corr_right, "ipsi_corr_left": r.arm_phase_corr_left,
                     "shoulder_range_rad": r.shoulder_range_rad, "episode_return": float(df["reward"].sum()),
                     "reward_per_step": float(df["reward"].sum()) / n,
                     **{f"per_step_{t}": float(df[t].sum()) / n for t in REWARD_TERMS},
                     "CoT": m["CoT"], "free_moment_rms_nm": m["free_moment_rms"],
                     "free_moment_peak_nm": m["free_moment_peak"]})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ one parent
def run_parent(legs, seed: int, config: dict, out_dir: str | Path, log=print) -> list[Path]:
    """Every law on one parent's legs; writes ``out_dir/{measure}.parquet`` (CPU seconds per law and measure
    in the metadata, ``seconds``)."""
    from armswing.analysis.stability import push_tolerance, relief_ladder

    cfg = measure_config(config)
    facts = body_facts(config["env"])
    frames: dict[str, list[pd.DataFrame]] = {m: [] for m in MEASURES}
    seconds: dict[str, dict[str, float]] = {}
    for law in laws(config["arm_ablation"]):
        policy = ScriptedArms(legs, law, BODY_MODE, config["env"])
        seconds[law.name] = {}
        for measure in MEASURES:
            t0 = time.process_time()
            if measure == "flat":
                df = flat_rollouts(policy, seed, config, facts)
            else:
                fn = push_tolerance if measure == "push_tolerance" else relief_ladder
                df = fn(policy, BODY_MODE, seed, cfg, lambda line: None).assign(**_law_columns(law))
            seconds[law.name][measure] = round(time.process_time() - t0, 2)
            frames[measure].append(df)
        flat = frames["flat"][-1]
        log(f"arm-ablation seed {seed} {law.name}: flat up {int(flat['survives'].sum())} of {len(flat)}, "
            f"{flat['reward_per_step'].mean():.3f} a step; {sum(seconds[law.name].values()):.1f} CPU s "
            f"{seconds[law.name]}")
    schemas = _schemas()
    meta = {"seed": int(seed), "body_mode": BODY_MODE, "arm_ablation": config["arm_ablation"],
            "stability": cfg["stability"], "terrain_seeds": config["terrain_seeds"], "seconds": seconds}
    return [write_parquet(pd.concat(frames[m], ignore_index=True), Path(out_dir) / f"{m}.parquet", schemas[m], meta)
            for m in MEASURES]


# ------------------------------------------------------------------------------ the table
def _median(x) -> float:
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    return float(np.median(x)) if x.size else math.nan


def per_parent(tables: dict[str, pd.DataFrame], relief_rms_m: float | None = None) -> pd.DataFrame:
    """One row per parent × law: survival of the flat starts, medians over the surviving starts (reward
    terms, corr, range, CoT, free moment), the median return over all starts, the median push tolerance
    over phases per direction, and relief coverage (fraction of tracks) at each RMS height."""
    flat, push, relief = tables["flat"], tables["push_tolerance"], tables["relief_ladder"]
    rows = []
    for (seed, law), g in flat.groupby(["seed", "law"], sort=False):
        up = g[g["survives"]]
        row = {"seed": int(seed), "law": law, "law_kind": g["law_kind"].iloc[0], "law_phase": g["law_phase"].iloc[0],
               "law_gain": float(g["law_gain"].iloc[0]), "flat_up": int(g["survives"].sum()), "flat_n": len(g),
               "episode_return": _median(g["episode_return"])}
        for c in ("mean_vy_mps", "ipsi_corr_right", "ipsi_corr_left", "shoulder_range_rad", "reward_per_step",
                  *(c.name for c in _PER_STEP), "CoT", "free_moment_rms_nm", "free_moment_peak_nm"):
            row[c] = _median(up[c])
        p = push[(push["seed"] == seed) & (push["law"] == law)]
        for d, pg in p.groupby("direction"):
            row[f"push_{d}_ns"] = _median(pg["tolerance_ns"])
        r = relief[(relief["seed"] == seed) & (relief["law"] == law)]
        for rms, rg in r.groupby("rms_m"):
            row[f"relief_{rms * 100:g}cm"] = float(rg["covers"].mean())
        rows.append(row)
    return pd.DataFrame(rows)


def summary(tables: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Law × measure: the median over parents of :func:`per_parent` (flat survival summed over parents),
    and each law's CoT and RMS free moment against the contralateral law, per parent then the median:
    a phase law against the contralateral law at its own gain, held and posture against the
    contralateral law at the largest gain (the shipped anti-normal's range): Collins et al.'s comparison."""
    pp = per_parent(tables)
    if pp.empty:
        return pp
    gains = sorted(pp.loc[pp["law_kind"] == "phase", "law_gain"].unique())
    for q in ("CoT", "free_moment_rms_nm"):
        ref = []
        for _, r in pp.iterrows():
            g = r["law_gain"] if r["law_kind"] == "phase" else (gains[-1] if gains else math.nan)
            m = pp[(pp["seed"] == r["seed"]) & (pp["law"] == law_name("contralateral", g))] if gains else pp.iloc[:0]
            ref.append(100.0 * (r[q] / m[q].iloc[0] - 1.0) if len(m) and m[q].iloc[0] else math.nan)
        pp[f"{q}_vs_contralateral_pct"] = ref
    numeric = [c for c in pp.columns if c not in ("seed", "law", "law_kind", "law_phase", "flat_up", "flat_n")]
    rows = []
    for law, g in pp.groupby("law", sort=False):
        row = {"law": law, "law_kind": g["law_kind"].iloc[0], "law_phase": g["law_phase"].iloc[0],
               "parents": len(g), "flat_up": int(g["flat_up"].sum()), "flat_n": int(g["flat_n"].sum())}
        row.update({c: _median(g[c]) for c in numeric})
        rows.append(row)
    return pd.DataFrame(rows)


def gather(inputs: list[str | Path], out_dir: str | Path) -> list[Path]:
    """Concatenate the parents' files into ``out_dir/{measure}.parquet`` and write ``out_dir/summary.csv``."""
    from armswing.io import atomic_write

    schemas = _schemas()
    by: dict[str, list[pd.DataFrame]] = {m: [] for m in MEASURES}
    seconds = {}
    for p in inputs:
        m = Path(p).stem
        if m not in MEASURES:
            raise ValueError(f"--inputs: {p!r} is not one of {[f'{x}.parquet' for x in MEASURES]}")
        df, meta = read_parquet(p, schemas[m])
        by[m].append(df)
        seconds[str(meta.get("seed"))] = meta.get("seconds")
    missing = [m for m in MEASURES if not by[m]]
    if missing:
        raise ValueError(f"--inputs holds no {missing} file")
    tables = {m: pd.concat(by[m], ignore_index=True).sort_values(["seed"], kind="stable") for m in MEASURES}
    out = [write_parquet(tables[m], Path(out_dir) / f"{m}.parquet", schemas[m], {"measure": m, "seconds": seconds})
           for m in MEASURES]
    table = summary(tables)
    out.append(atomic_write(Path(out_dir) / "summary.csv", lambda tmp: table.to_csv(tmp, index=False)))
    return out


# ----------------------------------------------------------------------- the matched gain
def eval_rom_rad(policy: ScriptedArms, config: dict) -> float:
    """The mean of the two shoulders' range of motion over the steady-state window of the flat evaluation
    rollout (reset seed 0, ``evaluate.horizon_s``): the measure of stats' ``median_rom_rad``."""
    from armswing.analysis.evaluate import horizon_steps, make_env, rollout
    from armswing.analysis.metrics import arm_swing_metrics
    from armswing.modes import arm_mode

    env = make_env(config, BODY_MODE, "flat", 0)
    try:
        df, _ = rollout(env, policy, BODY_MODE, horizon_steps(config))
    finally:
        env.close()
    m = arm_swing_metrics(df, {"mode": BODY_MODE, "joints": list(arm_mode(BODY_MODE).joints)},
                          float(config["metrics"]["steady_state_skip_s"]))
    return float(np.mean([m["shoulder_rom_right_rad"], m["shoulder_rom_left_rad"]]))


def calibrate_gain(parents: list, config: dict, target_rom_rad: float, phase: str = "ipsilateral"):
    """The matched gain's rule: the ``phase`` law's :func:`eval_rom_rad` on every parent at each of
    ``arm_ablation.calibration_gains``, its median over parents, and the gain where that median first
    reaches ``target_rom_rad`` by linear interpolation (NaN if it never does). Returns (table, gain)."""
    rows = []
    for seed, legs in parents:
        for g in config["arm_ablation"]["calibration_gains"]:
            law = ArmLaw(law_name(phase, float(g)), "phase", phase, float(g))
            rows.append({"seed": int(seed), "gain": float(g),
                         "rom_rad": eval_rom_rad(ScriptedArms(legs, law, BODY_MODE, config["env"]), config)})
    table = pd.DataFrame(rows)
    med = table.groupby("gain")["rom_rad"].median()
    gains, rom = med.index.to_numpy(float), med.to_numpy(float)
    gain = math.nan
    for k in range(1, len(gains)):
        if rom[k - 1] < target_rom_rad <= rom[k]:
            gain = float(gains[k - 1] + (target_rom_rad - rom[k - 1]) * (gains[k] - gains[k - 1]) / (rom[k] - rom[k - 1]))
            break
    return table, gain


# ------------------------------------------------------------------------------------ CLI
def _logger(path: str | None):
    fh = open(path, "a") if path else None  # noqa: SIM115

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)
        if fh:
            print(line, file=fh, flush=True)
    return log, fh


def main(argv: list[str] | None = None) -> int:
    from armswing.agent.policy import load_policy
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing arm-ablation", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--policy", required=True, nargs="+", help="fixed-mode policy.pt (one; several with --calibrate)")
    parser.add_argument("--out-dir", help="where {flat,push_tolerance,relief_ladder}.parquet go")
    parser.add_argument("--log", default=None, help="also append progress lines to this file")
    parser.add_argument("--calibrate", action="store_true", help="print and write the matched gain's measurement")
    parser.add_argument("--numbers", help="with --calibrate: numbers.json holding arm_phase.median_rom_rad")
    parser.add_argument("--out", help="with --calibrate: the CSV of range against gain")
    args = parser.parse_args(argv)
    config = load_config(args.config)
    parents = []
    for path in args.policy:
        legs = load_policy(path)
        if getattr(legs, "arm_mode", None) != "fixed":
            raise ValueError(f"--policy {path!r}: arm_mode must be 'fixed' (the legs), got {legs.arm_mode!r}")
        parents.append((_policy_seed(legs, path), legs))
    log, fh = _logger(args.log)
    try:
        if args.calibrate:
            if not (args.numbers and args.out):
                parser.error("--calibrate needs --numbers and --out")
            target = float(json.loads(Path(args.numbers).read_text())["arm_phase"]["median_rom_rad"][BODY_MODE])
            table, gain = calibrate_gain(parents, config, target)
            from armswing.io import atomic_write

            atomic_write(Path(args.out), lambda tmp: table.to_csv(tmp, index=False))
            log(table.groupby("gain")["rom_rad"].median().to_string())
            log(f"armswing arm-ablation: target {target:.4f} rad -> matched gain {gain:.4f}; wrote {args.out}")
            return 0
        if len(parents) != 1 or not args.out_dir:
            parser.error("one --policy and --out-dir (or --calibrate)")
        seed, legs = parents[0]
        for p in run_parent(legs, seed, config, args.out_dir, log):
            log(f"armswing arm-ablation: wrote {p}")
    finally:
        if fh:
            fh.close()
    return 0


def gather_main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing arm-ablation-gather",
                                     description="Concatenate the parents' arm-ablation files; write summary.csv.")
    parser.add_argument("--inputs", nargs="+", required=True, help="results/arm_ablation/seed{s}/{measure}.parquet")
    parser.add_argument("--out-dir", required=True)
    args = parser.parse_args(argv)
    for p in gather(args.inputs, args.out_dir):
        print(f"armswing arm-ablation-gather: wrote {p}", file=sys.stderr)
    return 0
