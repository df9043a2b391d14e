"""On which angle the rough-track falls end: each returned policy walked on the rough tracks
(terrain seeds 0..n-1, the evaluation's reset seed 0, deterministic, stopped at
`walk_check.rough_distance_m`), and for each rollout that ends on the tilt limit
(`env.max_tilt_rad`), which of the torso's angles reached it: pitch (about the lateral axis x, the
sagittal plane), roll (about the walking direction y) or yaw. Other endings are printed by their
termination reason, rollouts that reach the distance as `covered`. Prints a line per policy and
the total (DEVIATIONS D-walk-15). The package's fall-cause table (measure `fall_cause`, D-analysis-17)
gives the same ending per relief-ladder rollout, with the strides from the first large roll and the slope underfoot.

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/fall_axis.py --config config.yaml \
        --train-dir results/train [--modes normal] [--seeds 0,1] [--terrains 5]
"""

from __future__ import annotations

from collections import Counter

from _policies import policy_parser, trained_policies

from armswing.analysis.evaluate import make_env
from armswing.analysis.fall_cause import ending
from armswing.gait import episode_steps


def main(argv: list[str] | None = None) -> int:
    parser = policy_parser(__doc__)
    parser.add_argument("--terrains", type=int, default=5, help="terrain seeds 0..n-1 (default 5)")
    args = parser.parse_args(argv)
    config, policies = trained_policies(args)
    crit, limit = config["walk_check"], float(config["env"]["max_tilt_rad"])
    config["evaluate"]["horizon_s"] = crit["rough_max_s"]  # make_env's episode cap
    steps = int(round(crit["rough_max_s"] / config["env"]["control_dt_s"]))
    total: Counter = Counter()
    for mode, seed, policy in policies:
        counts: Counter = Counter()
        for t in range(args.terrains):
            env = make_env(config, mode, "rough", t)
            y0 = float(env.unwrapped.core.index.initial_qpos[1])
            info, covered = {}, False
            for _, terminated, truncated, info in episode_steps(env, policy, steps, 0):
                if not (terminated or truncated) and info["torso_pos_m"][1] - y0 >= crit["rough_distance_m"]:
                    covered = True
                    break
            env.close()
            counts[ending(info.get("termination_reason", ""), info.get("torso_euler_rad", (0, 0, 0)), covered,
                          limit)] += 1
        total.update(counts)
        print(f"{mode:<12} seed {seed}: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), flush=True)
    print("total: " + ", ".join(f"{k} {v}" for k, v in sorted(total.items())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
