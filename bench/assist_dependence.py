"""How much does a trained policy lean on the torso-to-world assist? (issue 4 diagnosis)

Rolls a ``policy.pt`` out deterministically on flat ground at each requested torso-to-world damping
(``env.torso_world_damping``, N·s/m and N·m·s/rad; 0 = the unassisted task that walk-check judges) and
prints steps survived, distance, mean forward speed, the termination reason, heel strikes per second
and the fraction of alternating heel strikes.

    OMP_NUM_THREADS=1 .venv/bin/python bench/assist_dependence.py results/train/normal/seed0/policy.pt \\
        --damping 1000 300 100 30 10 0
"""

from __future__ import annotations

import argparse

from armswing.agent.policy import load_policy
from armswing.analysis.walk_check import rollout_policy


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("policy")
    p.add_argument("--damping", type=float, nargs="+", default=[1000.0, 300.0, 100.0, 30.0, 10.0, 0.0])
    p.add_argument("--horizon-s", type=float, default=20.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--debounce-s", type=float, default=0.05, help="foot-contact debounce (config metrics.contact_debounce_s)")
    args = p.parse_args()
    policy = load_policy(args.policy)
    env_kwargs = dict(policy.meta["env_kwargs"])
    mode = policy.meta["arm_mode"]
    for d in args.damping:
        r, _ = rollout_policy(policy, mode, args.seed, "flat", 0, {**env_kwargs, "torso_world_damping": d},
                              args.horizon_s, contact_debounce_s=args.debounce_s)
        print(f"damping {d:7.1f}: {r.steps:4d} steps ({r.duration_s:5.2f} s) distance {r.distance_m:6.2f} m "
              f"V_y {r.mean_vy_mps:5.2f} m/s end: {r.termination_reason or 'time limit'} "
              f"strikes/s {r.step_frequency_hz:4.2f} alternation {r.alternation:.2f}", flush=True)


if __name__ == "__main__":
    main()
