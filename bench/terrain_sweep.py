"""How rough can the ground be: each returned policy (trained on flat ground, §4) walked on the
rough track with its relief scaled to several RMS heights (`env.terrain_rms_height_m`; the height
map is re-normalised to exactly that RMS, so every other terrain statistic keeps its shape), over
terrain seeds 0..n-1, with walk-check's rough rollout (deterministic, stop at
`walk_check.rough_distance_m`, at most `walk_check.rough_max_s`). Prints, per policy and RMS, how
many terrain seeds are covered without a fall, the mean distance and the termination reasons.
Terrain seeds 0..n-1 are the evaluation's own seeds: this is a diagnostic, not a selection step.

`--levelled` replaces every row of each height map by its mean across the track (then re-scales the
rough part to the requested RMS): the same relief along the walking direction, no lateral slope.
The robot has no frontal-plane joint (§2: hip, knee, ankle and shoulder all turn about x), so this
separates the sideways tilt it cannot correct from the rest of the relief (DEVIATIONS D-walk-15).

    OMP_NUM_THREADS=1 .venv/bin/python bench/terrain_sweep.py --config config.yaml \
        --train-dir results/train [--modes fixed] [--seeds 1,2] [--rms 0.005,0.01,0.02] [--terrains 5] \
        [--levelled]
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from _policies import policy_parser, trained_policies
from armswing.analysis.walk_check import rollout_policy, rough_covers
from armswing.sim import terrain as terrain_mod


def level_rows(make_heightmap):
    """``make_heightmap`` with each row (fixed y) set to its mean across x, re-scaled to the RMS."""

    def levelled(*args, **kwargs):
        heights, meta = make_heightmap(*args, **kwargs)
        rows = np.repeat(heights.mean(axis=1, keepdims=True), heights.shape[1], axis=1)
        rough_rms = rows[meta.rough_from_row :].std()
        return rows * (kwargs.get("rms_height_m", 0.02) / max(rough_rms, 1e-12)), meta

    return levelled


def main(argv: list[str] | None = None) -> int:
    parser = policy_parser(__doc__)
    parser.add_argument("--rms", default="0.005,0.01,0.02", help="comma-separated RMS heights in metres")
    parser.add_argument("--terrains", type=int, default=5, help="terrain seeds 0..n-1 (default 5)")
    parser.add_argument("--first-terrain", type=int, default=0,
                        help="terrain seeds first..first+n-1 (default 0: the evaluation's; e.g. a training track)")
    parser.add_argument("--levelled", action="store_true", help="no lateral slope: each row at its mean height")
    args = parser.parse_args(argv)
    if args.levelled:
        terrain_mod.make_heightmap = level_rows(terrain_mod.make_heightmap)
    config, policies = trained_policies(args)
    crit = config["walk_check"]
    for mode, seed, policy in policies:
        for rms in (float(r) for r in args.rms.split(",")):
            env = {**config["env"], "terrain_rms_height_m": rms}
            covered, dist, reasons = 0, [], Counter()
            for t in range(args.first_terrain, args.first_terrain + args.terrains):
                r, _ = rollout_policy(policy, mode, seed, "rough", t, env, crit["rough_max_s"],
                                      stop_at_y_m=crit["rough_distance_m"],
                                      contact_debounce_s=config["metrics"]["contact_debounce_s"])
                covered += int(rough_covers(r, crit))
                dist.append(r.distance_m)
                reasons[r.termination_reason or "none"] += 1
            print(f"{mode:<12} seed {seed} rms {rms * 100:4.1f} cm: {covered}/{args.terrains} cover "
                  f"{crit['rough_distance_m']:.0f} m | mean distance {sum(dist) / len(dist):5.1f} m | "
                  + ", ".join(f"{k} {v}" for k, v in sorted(reasons.items())), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
