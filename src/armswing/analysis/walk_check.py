"""Does each returned policy walk? Measured rollouts, never a claim without one (issue 4).

``armswing walk-check --config FILE --train-dir results/train --out-dir results/walk_check``
loads every ``{train_dir}/{mode}/seed{seed}/policy.pt`` the config names, rolls each one out
deterministically (mean action) and prints, per mode and seed:

- flat ground, ``walk_check.flat_horizon_s`` (20 s = 800 control steps): fell?, mean forward
  speed V_y = Δy / T, mean |X|, heel strikes per second (step frequency), the fraction of
  consecutive heel strikes that alternate feet, and the shoulder–hip correlations that say whether
  the arms do what the mode asks (Eq 3.7's sign convention: forward-positive hip = −θ_hip);
- rough terrain, for each terrain seed: did the policy cover ``rough_distance_m`` (20 m) without a
  fall?
- robustness: from how many of ``walk_check.robustness_start_states`` other start states (reset
  seeds 100, 101, …) each policy also meets the flat criterion; reported, not part of the verdict;
- the time-to-walk of each run: the wall time until the trainer's walk probe (the same flat
  criterion, on each ``train.walk_probe_every``-th generation's best member) first passed, read from
  ``provenance.json``.

It writes ``walk_check.csv`` (one row per policy × terrain), ``summary.json`` (the criteria of
issue 4, each with its measured value and pass/fail) and side-view gait filmstrips
``filmstrip_{mode}.png`` for the first walking seed of each mode, else its first checked seed
(``summary.json`` ``filmstrip_seeds``; rendered in a child process from saved states: rendering
beside torch in one process has segfaulted on these machines).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd

from armswing.config import load_config, runs
from armswing.gait import (  # noqa: F401  (walk_check.* names)
    Rollout,
    alternation_fraction,
    flat_passes,
    heel_strikes,
    rollout_policy,
    rough_covers,
)
from armswing.modes import arm_mode

#: issue 4's criteria live in config.yaml's ``walk_check:`` section (schema defaults)
ROBUSTNESS_FIRST_RESET_SEED = 100


def robustness_reset_seeds(crit: dict) -> list[int]:
    """The other start states walk-check also tries each policy from (``robustness_start_states`` of
    them): reset seeds 100, 101, …, never the walk-check rollout's (the policy seed), the
    evaluation's (0) or a returned-policy choice's (≥ 1000, ``select.method: walk``)."""
    return [ROBUSTNESS_FIRST_RESET_SEED + k for k in range(int(crit["robustness_start_states"]))]


def summarise(rows: list[Rollout], modes: list[str], crit: dict, n_seeds: int | dict[str, int] | None = None,
              missing: list[str] | None = None) -> dict:
    """Issue 4's verdicts. A mode passes when ``min_passing_seeds`` of its seeds walk, counted against
    ``n_seeds`` configured seeds (an int, or one per mode; default: the rolled-out ones), so untrained
    (``missing``) seeds count as not walking."""
    out: dict = {"criteria": dict(crit), "modes": {}, "missing_policies": list(missing or [])}
    for mode in modes:
        flat = [r for r in rows if r.mode == mode and r.terrain == "flat"]
        passing = [r.seed for r in flat if flat_passes(r, crit)]
        configured = len(flat) if n_seeds is None else n_seeds[mode] if isinstance(n_seeds, dict) else n_seeds
        out["modes"][mode] = {
            "flat_passing_seeds": passing,
            "flat_trained_seeds": sorted(r.seed for r in flat),
            "flat_pass": len(passing) >= min(crit["min_passing_seeds"], configured) and len(flat) > 0,
            "median_vy_mps": float(np.median([r.mean_vy_mps for r in flat])) if flat else float("nan"),
            "median_step_frequency_hz": float(np.median([r.step_frequency_hz for r in flat])) if flat else float("nan"),
        }
    rough = [rough_covers(r, crit) for r in rows if r.terrain != "flat"]
    out["rough_success_fraction"] = float(np.mean(rough)) if rough else float("nan")
    out["rough_pass"] = bool(out["rough_success_fraction"] >= crit["min_rough_success_fraction"])
    out["all_pass"] = bool(all(m["flat_pass"] for m in out["modes"].values()) and out["rough_pass"])
    return out


def _per_run(train_dir: Path, pairs: list[tuple[str, int]], read) -> dict:
    """``{mode: {str(seed): read(provenance)}}`` over the (mode, seed) runs' ``provenance.json``; None for a
    missing run."""
    out: dict = {}
    for mode, seed in pairs:
        prov = train_dir / mode / f"seed{seed}" / "provenance.json"
        out.setdefault(mode, {})[str(seed)] = read(json.loads(prov.read_text())) if prov.is_file() else None
    return out


def _attempts_of(doc: dict) -> dict:
    attempts = doc.get("attempts")
    if not attempts:
        return {"trained": 1, "returned": 0, "minutes": None}
    return {"trained": len(attempts), "returned": doc["returned_policy"]["attempt"],
            "minutes": [round(a["wall_s"] / 60, 1) for a in attempts]}


def training_attempts(train_dir: Path, pairs: list[tuple[str, int]]) -> dict:
    """Per mode and seed, the attempts the run trained and the one it returned (``provenance.json``
    ``attempts``, ``train.walk_restarts``, D-walk-23): ``{"trained": n, "returned": k, "minutes": [...]}``;
    a run without restarts counts as one attempt, 0 returned; None when the run is missing."""
    return _per_run(train_dir, pairs, _attempts_of)


def time_to_walk(train_dir: Path, pairs: list[tuple[str, int]]) -> dict:
    """Per mode and seed, the trainer's first walk-probe pass (``provenance.json`` ``time_to_walk``:
    generation, wall_s, env_steps; with ``train.walk_restarts`` also the attempt, and wall_s counts the
    earlier attempts, D-walk-23) or None when no probe passed or the run predates the probe."""
    return _per_run(train_dir, pairs, lambda doc: doc.get("time_to_walk"))


def render_filmstrip(states: np.ndarray, mode: str, env_kwargs: dict, out_png: Path, every_s: float = 0.15,
                     n_frames: int = 8) -> None:
    """Render a side-view filmstrip from saved qpos states in a child process."""
    with tempfile.TemporaryDirectory() as tmp:
        npz = Path(tmp) / "states.npz"
        np.savez(npz, qpos=states)
        cmd = [sys.executable, "-m", "armswing.analysis.filmstrip", "--states", str(npz), "--mode", mode,
               "--env-kwargs", json.dumps(env_kwargs), "--every-s", str(every_s), "--frames", str(n_frames),
               "--out", str(out_png)]
        subprocess.run(cmd, check=True, env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing walk-check", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--train-dir", required=True, type=Path)
    parser.add_argument("--out-dir", required=True, type=Path)
    parser.add_argument("--no-filmstrip", action="store_true", help="skip the rendered filmstrips")
    parser.add_argument("--skip-missing", action="store_true",
                        help="check the policies that exist and list the missing ones (they count as not walking)")
    args = parser.parse_args(argv)
    from armswing.agent.policy import load_policy

    config = load_config(args.config)
    env_kwargs = dict(config["env"])
    crit = config["walk_check"]
    debounce = config["metrics"]["contact_debounce_s"]
    rows: list[Rollout] = []
    film_states: dict[str, np.ndarray] = {}
    film_walks: set[str] = set()
    film_seed: dict[str, int] = {}
    missing: list[str] = []
    robustness: dict[str, dict[str, int]] = {}
    pairs = runs(config)
    for mode, seed in pairs:
        path = args.train_dir / mode / f"seed{seed}" / "policy.pt"
        if not path.is_file() and args.skip_missing:
            missing.append(str(path))
            print(f"{mode:<12} seed {seed}: no policy at {path} (not trained; counts as not walking)")
            continue
        if not path.is_file():
            raise FileNotFoundError(f"--train-dir: no policy at {path} (train {mode} seed {seed} first)")
        policy = load_policy(path)
        r, states = rollout_policy(policy, mode, seed, "flat", 0, env_kwargs, crit["flat_horizon_s"],
                                   record_states=mode not in film_walks, contact_debounce_s=debounce)
        rows.append(r)
        walks = flat_passes(r, crit)
        others = [flat_passes(rollout_policy(policy, mode, reset, "flat", 0, env_kwargs, crit["flat_horizon_s"],
                                             contact_debounce_s=debounce)[0], crit)
                  for reset in robustness_reset_seeds(crit)]
        robustness.setdefault(mode, {})[str(seed)] = int(sum(others))
        if states is not None and (mode not in film_states or walks):
            film_states[mode] = states  # the first walking seed's gait, else the first seed's
            film_seed[mode] = seed
            if walks:
                film_walks.add(mode)
        for ts in config["terrain_seeds"]:
            rr, _ = rollout_policy(policy, mode, seed, "rough", ts, env_kwargs, crit["rough_max_s"],
                                   stop_at_y_m=crit["rough_distance_m"], contact_debounce_s=debounce)
            rows.append(rr)
        print(f"{mode:<12} seed {seed}: flat fell={r.fell} V_y={r.mean_vy_mps:.2f} m/s |X|={r.mean_abs_x_m:.2f} m "
              f"steps/s={r.step_frequency_hz:.2f} alternation={r.alternation:.2f} "
              f"arm-leg phase corr ({arm_mode(mode).arm_phase}) R={r.arm_phase_corr_right:.2f} L={r.arm_phase_corr_left:.2f} "
              f"flat_pass={walks} walks from {sum(others)} of {len(others)} other start states", flush=True)
    configured = {mode: sum(m == mode for m, _ in pairs) for mode in config["modes"]}
    summary = summarise(rows, config["modes"], crit, n_seeds=configured, missing=missing)
    summary["time_to_walk"] = time_to_walk(args.train_dir, pairs)
    summary["training_attempts"] = training_attempts(args.train_dir, pairs)
    summary["filmstrip_seeds"] = film_seed
    summary["robustness"] = {"reset_seeds": robustness_reset_seeds(crit), "flat_walks_from": robustness}
    for mode, by_seed in summary["time_to_walk"].items():
        for seed, t in by_seed.items():
            attempt = (f", attempt {t['attempt']}, whose own {t['attempt_wall_s'] / 60:.1f} min"
                       if t and t.get("attempt") else "")
            print(f"time-to-walk {mode} seed {seed}: "
                  + (f"{t['wall_s'] / 60:.1f} min (generation {t['generation'] + 1}, {t['env_steps']} env steps"
                     f"{attempt})" if t else "never (no walk probe met the flat criterion)")
                  + (f"; {a['trained']} attempts trained ({a['minutes']} min), attempt {a['returned']} returned"
                     if (a := summary["training_attempts"][mode][seed]) and a["trained"] > 1 else ""))
    args.out_dir.mkdir(parents=True, exist_ok=True)
    df = pd.DataFrame([asdict(r) for r in rows])
    df.to_csv(args.out_dir / "walk_check.csv", index=False)
    (args.out_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(df.groupby(["mode", "terrain"])[["fell", "mean_vy_mps", "mean_abs_x_m", "distance_m",
                                                "step_frequency_hz", "alternation"]].mean().round(3))
    print(json.dumps(summary, indent=2))
    if not args.no_filmstrip:
        for mode, states in film_states.items():
            render_filmstrip(states, mode, env_kwargs, args.out_dir / f"filmstrip_{mode}.png")
    return 0
