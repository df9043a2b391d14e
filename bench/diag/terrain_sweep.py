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

`--torso-damping D` damps the torso to the world in the rollouts only (the policies were trained
without it), on the torso's own rotation axes `--damping-axes`: `roll` (its forward axis, the
sideways tilt the body has no joint for) or `rotations` (all three, MATLAB's assist without its
vertical part), N·m·s/rad. It asks whether an external stabiliser alone carries the flat-trained
gaits over the relief (D-walk-15).

`--run-up Y` keeps the ground flat up to y = Y m (the default map: 1 m, then 1 m of blend) and asks
for `walk_check.rough_distance_m` of relief beyond the blend, so that the robot meets the relief in
its steady gait rather than in its first steps from standstill.

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/terrain_sweep.py --config config.yaml \
        --train-dir results/train [--modes fixed] [--seeds 1,2] [--rms 0.005,0.01,0.02] [--terrains 5] \
        [--levelled] [--torso-damping 100 --damping-axes roll]
"""

from __future__ import annotations

from collections import Counter

import numpy as np
from _policies import policy_parser, trained_policies

from armswing.gait import flat_passes, rollout_policy, rough_covers
from armswing.sim import model as model_mod
from armswing.sim import terrain as terrain_mod

FLAT_START_DEFAULT_M = terrain_mod.FLAT_START_UNTIL_Y_M

#: the torso free joint's rotational DoFs (angular velocity in the torso's frame: x lateral, y forward, z up)
DAMPING_AXES = {"roll": [4], "rotations": [3, 4, 5]}


def level_rows(make_heightmap):
    """``make_heightmap`` with each row (fixed y) set to its mean across x, re-scaled to the RMS."""

    def levelled(*args, **kwargs):
        heights, meta = make_heightmap(*args, **kwargs)
        rows = np.repeat(heights.mean(axis=1, keepdims=True), heights.shape[1], axis=1)
        rough_rms = rows[meta.rough_from_row :].std()
        return rows * (kwargs.get("rms_height_m", 0.02) / max(rough_rms, 1e-12)), meta

    return levelled


def damp_torso(set_damping, damping: float, dofs: list[int]):
    """``set_torso_world_damping`` that also sets rotational DoFs ``dofs`` of the torso to ``damping``."""

    def damped(model, *args, **kwargs):
        set_damping(model, *args, **kwargs)
        model.dof_damping[dofs] = damping

    return damped


def main(argv: list[str] | None = None) -> int:
    parser = policy_parser(__doc__)
    parser.add_argument("--rms", default="0.005,0.01,0.02", help="comma-separated RMS heights in metres")
    parser.add_argument("--terrains", type=int, default=5, help="terrain seeds 0..n-1 (default 5)")
    parser.add_argument("--first-terrain", type=int, default=0,
                        help="terrain seeds first..first+n-1 (default 0: the evaluation's; e.g. a training track)")
    parser.add_argument("--levelled", action="store_true", help="no lateral slope: each row at its mean height")
    parser.add_argument("--torso-damping", type=float, default=0.0,
                        help="N·m·s/rad: torso-to-world damping in the rollouts only (default 0 = off)")
    parser.add_argument("--damping-axes", choices=sorted(DAMPING_AXES), default="roll",
                        help="which torso rotations --torso-damping damps (default roll)")
    parser.add_argument("--flat", action="store_true",
                        help="also walk-check's flat rollout (20 s), under the same --torso-damping")
    parser.add_argument("--run-up", type=float, default=None,
                        help="flat ground up to this y (m) before the 1 m blend (default: the map's 1 m)")
    args = parser.parse_args(argv)
    if args.run_up is not None and not args.run_up >= 0:
        parser.error(f"--run-up must be >= 0, got {args.run_up}")
    if not args.torso_damping >= 0:
        parser.error(f"--torso-damping must be >= 0, got {args.torso_damping}")
    if args.run_up is not None:
        terrain_mod.FLAT_START_UNTIL_Y_M = args.run_up
    extra_m = terrain_mod.FLAT_START_UNTIL_Y_M - FLAT_START_DEFAULT_M  # beyond the default map's run-up
    damped = f" damping {args.damping_axes} {args.torso_damping:g}" if args.torso_damping else ""
    run_up = f" run-up {terrain_mod.FLAT_START_UNTIL_Y_M:g} m" if args.run_up is not None else ""
    if args.levelled:
        terrain_mod.make_heightmap = level_rows(terrain_mod.make_heightmap)
    if args.torso_damping:
        model_mod.set_torso_world_damping = damp_torso(model_mod.set_torso_world_damping, args.torso_damping,
                                                       DAMPING_AXES[args.damping_axes])
    config, policies = trained_policies(args)
    crit = dict(config["walk_check"])
    crit["rough_distance_m"] += extra_m  # with --run-up: the same distance of relief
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
            print(f"{mode:<12} seed {seed} rms {rms * 100:4.1f} cm{damped}{run_up}: {covered}/{args.terrains} cover "
                  f"{crit['rough_distance_m']:.0f} m | mean distance {sum(dist) / len(dist):5.1f} m | "
                  + ", ".join(f"{k} {v}" for k, v in sorted(reasons.items())), flush=True)
        if args.flat:
            r, _ = rollout_policy(policy, mode, seed, "flat", 0, config["env"], crit["flat_horizon_s"],
                                  contact_debounce_s=config["metrics"]["contact_debounce_s"])
            print(f"{mode:<12} seed {seed} flat{damped}: {'walks' if flat_passes(r, crit) else 'fails'} "
                  f"({'fell' if r.fell else 'no fall'} at {r.duration_s:.1f} s, V_y {r.mean_vy_mps:.2f} m/s)",
                  flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
