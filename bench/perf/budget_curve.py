"""What a shorter training budget would have held: walking quality of θ_c against the generation (issue 26).

A run's checkpoint keeps θ_c and its observation statistics at every checkpoint (``centre_history``,
``armswing.agent.run.snapshot_centre``), with the env steps and trainer seconds spent by then. For every
``--every``-th snapshot this rolls θ_c out with the analysis layer's own measures, on the nominal model:

- walk-check's flat criterion from walk-check's reset (the policy seed),
- ``stability.flat_60s``: 60 s flat from ``stability.flat_start_states`` fresh start states,
- ``stability.relief_ladder`` at the ``--rms`` levels (m; default 0.01) on the config's terrain seeds,

and prints one row per snapshot: generation, env steps, trainer minutes, and the three results. θ_c is
not the returned policy (``select`` chooses among the hall of fame, the probe archive and the final
θ_c), so this bounds what a run stopped at generation G would return; it trains nothing and writes only
``--out``. A measurement for the budget trade-off, never a selection: no run's policy is chosen here.

    OMP_NUM_THREADS=1 .venv/bin/python bench/perf/budget_curve.py --config results/config/<hash>.yaml \
        --checkpoint results/checkpoints/normal/seed0/<key> --mode normal --seed 0 --every 10 --out /tmp/curve.csv
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import pandas as pd

from armswing.agent.checkpoint import load_checkpoint, unpack_arrays
from armswing.agent.population import make_batch_walker
from armswing.agent.trainer import Trainer
from armswing.analysis.stability import flat_60s, relief_ladder
from armswing.config import load_config
from armswing.gait import flat_passes, rollout_policy


def snapshot_rows(config: dict, mode: str, seed: int, state: dict, every: int, rms: list[float],
                  log=print) -> pd.DataFrame:
    """One row per ``every``-th snapshot of ``state["centre_history"]`` (and always the last)."""
    history = state.get("centre_history") or []
    if not history:
        raise ValueError("the checkpoint holds no centre_history (written by armswing from 2026-12-18 on)")
    picked = [h for k, h in enumerate(history) if k % every == every - 1 or k == len(history) - 1]
    trainer = Trainer(config, mode, seed, make_batch_walker(config, mode))
    crit, debounce = config["walk_check"], config["metrics"]["contact_debounce_s"]
    ladder_config = copy.deepcopy(config)
    ladder_config["evaluate"]["relief_ladder_m"] = list(rms)
    rows, quiet = [], (lambda *_: None)
    for h in picked:
        t0 = time.perf_counter()
        policy = trainer.candidate_policy(h["params"], h["obs_mean"], h["obs_var"])
        r, _ = rollout_policy(policy, mode, seed, "flat", 0, dict(config["env"]), crit["flat_horizon_s"],
                              contact_debounce_s=debounce)
        flat = flat_60s(policy, mode, seed, config, log=quiet)
        ladder = relief_ladder(policy, mode, seed, ladder_config, log=quiet)
        row = {"generation": h["generation"], "env_steps": h["env_steps"], "trainer_min": h["wall_s"] / 60,
               "walk_check_pass": flat_passes(r, crit), "walk_check_vy_mps": r.mean_vy_mps,
               # walk-check's other clauses, so that a failure names its cause (an arm clause is > 0 on both sides)
               "walk_check_fell": r.fell, "walk_check_alternation": r.alternation,
               "walk_check_arm_phase_r": r.arm_phase_corr_right, "walk_check_arm_phase_l": r.arm_phase_corr_left,
               "flat_60s_walked": int(flat["survives"].sum()), "flat_60s_starts": len(flat)}
        for level, g in ladder.groupby("rms_m"):
            row[f"covers_{level * 1000:g}mm"] = int(g["covers"].sum())
            row[f"median_m_{level * 1000:g}mm"] = float(g["distance_m"].median())
        rows.append(row)
        log(f"generation {h['generation'] + 1:4d} | {h['env_steps'] / 1e6:5.1f} M steps | {row['trainer_min']:5.1f} min"
            f" | walk-check {'pass' if row['walk_check_pass'] else 'fail'} ({r.mean_vy_mps:.2f} m/s, "
            f"arms {r.arm_phase_corr_right:+.2f} / {r.arm_phase_corr_left:+.2f})"
            f" | 60 s flat {row['flat_60s_walked']}/{row['flat_60s_starts']}"
            + "".join(f" | {k}: {v}" for k, v in row.items() if k.startswith("covers_"))
            + f" [{time.perf_counter() - t0:.0f} s]")
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True, help="the run's resolved config (results/config/<hash>.yaml)")
    parser.add_argument("--checkpoint", required=True, type=Path,
                        help="the folder holding the run's checkpoint.pt, or a file: a checkpoint.pt or a "
                             "torch-saved {'centre_history': [...]} taken from one (`git show 3c97f4c:paper/retrain/<mode>/seed<n>/centre_history.pt`)")
    parser.add_argument("--mode", required=True)
    parser.add_argument("--seed", required=True, type=int, help="the run's seed (an attempt's: seed + 1000·k)")
    parser.add_argument("--every", type=int, default=10, help="every k-th snapshot (checkpoint_every generations apart)")
    parser.add_argument("--rms", type=float, nargs="+", default=[0.01], help="relief levels, m RMS")
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)
    if args.every < 1:
        parser.error(f"--every must be an integer >= 1, got {args.every}")
    if args.checkpoint.is_file():  # a checkpoint.pt, or a file of {"centre_history": [...]} taken from one
        import torch

        state = unpack_arrays(torch.load(args.checkpoint, map_location="cpu", weights_only=False))
    else:
        state = load_checkpoint(args.checkpoint)
    if state is None:
        parser.error(f"--checkpoint {str(args.checkpoint)!r} holds no checkpoint.pt")
    config = load_config(args.config)
    try:
        df = snapshot_rows(config, args.mode, args.seed, state, args.every, args.rms)
    except ValueError as exc:
        print(f"budget_curve: {exc}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(args.out, index=False)
    print(f"wrote {args.out} ({len(df)} snapshots)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
