"""How much a walk-check verdict depends on the start state: each returned policy rolled out on flat
ground from several reset seeds (the env's initial-state noise, `env.reset_noise_scale`), with
walk-check's deterministic rollout. walk-check itself uses one reset (seed = the policy's seed);
this prints, per policy, duration and distance for reset seeds 0..n-1 and how many reach the
horizon without a fall.

    OMP_NUM_THREADS=1 .venv/bin/python bench/reset_robustness.py --config config.yaml \
        --train-dir results/train [--modes normal,anti_normal,fixed] [--seeds 0,1,2,3,4] [--resets 10]
"""

from __future__ import annotations

from _policies import policy_parser, trained_policies
from armswing.analysis.walk_check import rollout_policy


def main(argv: list[str] | None = None) -> int:
    parser = policy_parser(__doc__)
    parser.add_argument("--resets", type=int, default=10, help="reset seeds 0..n-1 (default 10)")
    args = parser.parse_args(argv)
    config, policies = trained_policies(args)
    horizon = config["walk_check"]["flat_horizon_s"]
    for mode, seed, policy in policies:
        cells, full = [], 0
        for reset in range(args.resets):
            r, _ = rollout_policy(policy, mode, reset, "flat", 0, config["env"], horizon,
                                  contact_debounce_s=config["metrics"]["contact_debounce_s"])
            full += int(not r.fell and r.duration_s >= horizon - 1e-6)
            cells.append(f"{r.duration_s:4.1f}s/{r.distance_m:4.1f}m")
        print(f"{mode:<12} seed {seed}: {full}/{args.resets} reach {horizon:.0f} s | " + " ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
