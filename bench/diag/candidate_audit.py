"""Would another returned-policy choice walk? A diagnostic: for each finished run of the config,
re-create every candidate that `select` chooses among (hall of fame, probe archive, final θ_c) from
the run's checkpoint and roll each one out with walk-check's flat criterion, from walk-check's own
reset (reset seed = the policy seed) and from --extra-resets other reset seeds (100, 101, …: never
walk-check's). Prints, per run, the candidate chosen by policy.pt (when the run has finished), each
candidate's pass count and its shoulders' phase correlation in the mode's phase (right / left, from the
walk-check reset; D-walk-27); writes one CSV row per candidate × reset. Works on a running run's
checkpoint too (`--checkpoint-root` holding `{mode}/seed{s}/checkpoint.pt`). Trains nothing;
checkpoints are read, never written.

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/candidate_audit.py --config config.yaml \
        --modes fixed --seeds 1 2 3 --extra-resets 8 --out /tmp/audit.csv
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import asdict
from pathlib import Path

import pandas as pd

from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.policy import load_policy
from armswing.agent.population import make_batch_walker
from armswing.agent.selection import returned_policy_candidates
from armswing.agent.trainer import Trainer
from armswing.config import load_config
from armswing.gait import flat_passes, rollout_policy


def load_matching_checkpoint(trainer: Trainer, run_dir: Path) -> bool:
    """Load the checkpoint under ``run_dir`` (one folder per settings digest) that this config wrote."""
    for folder in sorted({p.parent for p in [*run_dir.glob("checkpoint.pt"), *run_dir.glob("*/checkpoint.pt")]}):
        state = load_checkpoint(folder)
        try:
            trainer.load_state_dict(state)
        except ValueError:
            continue
        return True
    return False


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--modes", nargs="+", default=None)
    parser.add_argument("--seeds", nargs="+", type=int, default=None)
    parser.add_argument("--extra-resets", type=int, default=8)
    parser.add_argument("--checkpoint-root", type=Path, default=Path("results/checkpoints"))
    parser.add_argument("--train-dir", type=Path, default=Path("results/train"))
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    crit, debounce = config["walk_check"], config["metrics"]["contact_debounce_s"]
    rows = []
    t0 = time.perf_counter()
    for mode in args.modes or config["modes"]:
        for seed in args.seeds if args.seeds is not None else config["seeds"]:
            trainer = Trainer(config, mode, seed, make_batch_walker(config, mode))
            if not load_matching_checkpoint(trainer, args.checkpoint_root / mode / f"seed{seed}"):
                print(f"{mode} seed {seed}: no checkpoint of this config under {args.checkpoint_root}", file=sys.stderr)
                continue
            policy_pt = args.train_dir / mode / f"seed{seed}" / "policy.pt"
            chosen = load_policy(policy_pt).meta.get("info", {}) if policy_pt.is_file() else {}
            for i, c in enumerate(returned_policy_candidates(trainer.selection_run(), with_probes=True)):
                policy = trainer.candidate_policy(c["params"], c["obs_mean"], c["obs_var"])
                resets = [seed] + [100 + k for k in range(args.extra_resets)]
                passes, phase = [], None
                for reset in resets:
                    r, _ = rollout_policy(policy, mode, reset, "flat", 0, dict(config["env"]), crit["flat_horizon_s"],
                                          contact_debounce_s=debounce)
                    ok = flat_passes(r, crit)
                    passes.append(ok)
                    phase = phase or (r.arm_phase_corr_right, r.arm_phase_corr_left)
                    rows.append({**asdict(r), "seed": seed, "reset_seed": reset, "candidate": i,
                                 "source": c["source"], "generation": int(c["generation"]), "flat_pass": ok})
                is_chosen = (c["source"] == chosen.get("chosen") and int(c["generation"]) == chosen.get("generation")
                             and int(c["member"]) == chosen.get("member"))
                print(f"{mode:<12} seed {seed} gen {trainer.next_generation} cand {i:2d} {c['source']:<13} gen {int(c['generation']):4d}"
                      f"{' CHOSEN' if is_chosen else '       '} walk-check reset: {'pass' if passes[0] else 'FAIL'}"
                      f"  other resets: {sum(passes[1:])}/{len(passes) - 1}"
                      f"  arm phase R {phase[0]:+.2f} L {phase[1]:+.2f}"
                      f"  [{time.perf_counter() - t0:.0f} s]", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(args.out, index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
