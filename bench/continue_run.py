"""Continue a finished run's checkpoint with one thing changed, a diagnostic: --generations more
generations with `train.lateral_tilt_std_deg` = --tilt-deg (a flat ground sloped sideways, an
Ornstein–Uhlenbeck tilt per member, DEVIATIONS D-walk-18), or with training episodes of
--max-episode-steps control steps, or under the other swinging mode (--as-mode, with --mirror-arms
negating the shoulder rows first), or with Table 2's arm weights w_a1, w_a2 multiplied by
--arm-weight-scale (a screen of a larger arm term; the paper's weights are 1 and −1), or on rough
track --train-terrain-seed S instead of the flat ground (generation g on track S + (g mod
--train-terrain-count); D-walk-24: a diagnostic of the body, §4 trains on flat ground only). It
writes the returned policy (the config's `select`) to {out}/{mode}/seed{seed}/policy.pt (select.method
walk ranks flat-ground walking, so after rough training read the --snapshot-every policies instead),
where `bench/terrain_sweep.py --train-dir {out}` and `bench/candidate_audit.py`-style rollouts read it. --tilt-deg 0 without other flags is the control:
the same continuation unchanged. The checkpoint is read, never written.

    OMP_NUM_THREADS=1 .venv/bin/python bench/continue_run.py --config config.yaml \
        --checkpoint results/checkpoints/fixed/seed1/<digest> --mode fixed --seed 1 \
        --generations 150 --tilt-deg 2 --out /tmp/tilt2 [--tilt-time-s 0.5] [--max-episode-steps 800]
        [--train-terrain-seed 100 --train-terrain-count 20] [--snapshot-every 50]

--snapshot-every k also writes the ES centre θ_c every k added generations to
{out}/g{added}/{mode}/seed{seed}/policy.pt and after the last to {out}/final/{mode}/seed{seed}/policy.pt.
"""

from __future__ import annotations

import argparse
import copy
import logging
import sys
import time
from pathlib import Path

import torch

from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.networks import param_slices, set_flat_params
from armswing.agent.policy import save_policy
from armswing.agent.trainer import MODES, Trainer, make_batch_walker
from armswing.config import load_config


def save_centre(trainer: Trainer, path: Path, mode: str, seed: int, env_kwargs: dict) -> None:
    """The trainer's current ES centre θ_c and observation statistics as a policy.pt."""
    actor = trainer._new_actor()
    set_flat_params(actor, torch.from_numpy(trainer.es_centre()))
    obs_mean, obs_var = trainer.obs_stats()
    path.parent.mkdir(parents=True, exist_ok=True)
    save_policy(path, actor, obs_mean, obs_var, mode, seed, env_kwargs,
                {"chosen": "final_centre", "generation": trainer.next_generation - 1})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--checkpoint", required=True, type=Path, help="a checkpoint folder of a finished run")
    parser.add_argument("--mode", required=True, choices=MODES)
    parser.add_argument("--seed", required=True, type=int)
    parser.add_argument("--generations", required=True, type=int, help="generations to add")
    parser.add_argument("--tilt-deg", type=float, default=0.0)
    parser.add_argument("--as-mode", choices=MODES, default=None, help="continue under this mode's reward "
                        "(same joints: normal <-> anti_normal only)")
    parser.add_argument("--mirror-arms", action="store_true", help="negate the mean head's shoulder weight rows first")
    parser.add_argument("--tilt-time-s", type=float, default=0.5)
    parser.add_argument("--max-episode-steps", type=int, default=None,
                        help="training episode cap for the added generations (default: the config's)")
    parser.add_argument("--arm-weight-scale", type=float, default=1.0,
                        help="factor on env.arm_antiphase_weight and env.arm_symmetry_weight for the added generations")
    parser.add_argument("--train-terrain-seed", type=int, default=None,
                        help="train the added generations on this rough track (default generator) instead of "
                             "the flat ground: a diagnostic of the body, not the paper's protocol (§4 trains on flat "
                             "only); pick a seed outside terrain_seeds")
    parser.add_argument("--train-terrain-count", type=int, default=1,
                        help="with --train-terrain-seed S: generation g trains on rough track S + (g mod this), "
                             "a different realisation each generation (default 1: track S only)")
    parser.add_argument("--snapshot-every", type=int, default=0,
                        help="also write the ES centre θ_c every this many added generations, to "
                             "{out}/g{added}/{mode}/seed{seed}/policy.pt ({out}/final/... after the last)")
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", datefmt="%H:%M:%S", stream=sys.stderr)

    config = load_config(args.config)
    state = load_checkpoint(args.checkpoint)
    if state is None:
        parser.error(f"--checkpoint: no checkpoint in {args.checkpoint}")
    config["train"]["generations"] = max(config["train"]["generations"], state["next_generation"])
    mode = args.as_mode or args.mode
    if (mode == "fixed") != (args.mode == "fixed"):
        parser.error("--as-mode: fixed mode has other joints; only normal <-> anti_normal")
    trainer = Trainer(config, mode, args.seed, make_batch_walker(config, mode))
    state["mode"] = mode  # the two swinging modes share body, observation and action
    trainer.load_state_dict(state)
    start = trainer.next_generation
    if args.mirror_arms:
        flat = trainer.es_centre()
        sl, shape = param_slices(trainer.actor)["mean_head.weight"]
        block = flat[sl].reshape(tuple(shape))
        block[trainer.arm_dims] *= -1.0
        trainer.centre = flat.copy()
        set_flat_params(trainer.actor, torch.from_numpy(flat))
        trainer.hall_of_fame, trainer.probe_archive = [], []  # candidates of the unmirrored run are not this run's
    tilted = copy.deepcopy(config)
    tilted["train"]["lateral_tilt_std_deg"] = args.tilt_deg
    tilted["train"]["lateral_tilt_time_s"] = args.tilt_time_s
    factory = make_batch_walker(tilted, mode)
    track_envs: dict[int, object] = {}
    if args.train_terrain_seed is not None:
        factory = make_batch_walker(tilted, mode, "rough", args.train_terrain_seed)
    trainer.env_factory = factory  # the returned-policy choice is tilted too, as in a tilted run
    trainer.env = factory(trainer.n_members * trainer.evals, int(trainer.env_rng.integers(2**31)))
    if args.max_episode_steps is not None:  # through the late-episode schedule, which sets each generation's cap
        trainer.train_cfg = {**trainer.train_cfg, "late_episode_steps": args.max_episode_steps,
                             "late_episode_from_generation": start}
    policy_env = copy.deepcopy(config["env"])  # the policy's env: the paper's reward weights
    if args.arm_weight_scale != 1.0:  # after loading: the checkpoint was trained with the config's weights
        trainer.config = copy.deepcopy(config)
        for key in ("arm_antiphase_weight", "arm_symmetry_weight"):
            trainer.config["env"][key] = args.arm_weight_scale * config["env"][key]
    trainer.generations = start + args.generations
    t0 = time.perf_counter()
    while trainer.next_generation < trainer.generations:
        if args.train_terrain_seed is not None and args.train_terrain_count > 1:
            track = args.train_terrain_seed + trainer.next_generation % args.train_terrain_count
            if track not in track_envs:  # one population env per training track, built on first use
                track_envs[track] = make_batch_walker(tilted, mode, "rough", track)(
                    trainer.n_members * trainer.evals, int(trainer.env_rng.integers(2**31)))
            trainer.env = track_envs[track]
        row = trainer.run_generation()
        done = trainer.next_generation - start
        if done % 10 == 0:
            eta = (trainer.generations - trainer.next_generation) * (time.perf_counter() - t0) / done
            logging.info(f"gen {trainer.next_generation}/{trainer.generations} | pop max {row['pop_return_max']:.1f} "
                         f"| mean steps {row['mean_episode_steps']:.0f} | probe {row['probe_distance_m']:.1f} m "
                         f"| ETA {eta / 60:.1f} min")
        if args.snapshot_every and (done % args.snapshot_every == 0 or trainer.next_generation == trainer.generations):
            tag = "final" if trainer.next_generation == trainer.generations else f"g{done}"
            save_centre(trainer, args.out / tag / mode / f"seed{args.seed}" / "policy.pt", mode, args.seed, policy_env)
    actor, info = trainer.select_returned_policy()
    logging.info(f"returned policy: {info['chosen']} (generation {info['generation']}), "
                 f"survived {info['reevaluation_survived_fraction']:.2f} of the 20 s tests")
    obs_mean, obs_var = trainer.returned_obs_stats
    out = args.out / mode / f"seed{args.seed}"
    out.mkdir(parents=True, exist_ok=True)
    save_policy(out / "policy.pt", actor, obs_mean, obs_var, mode, args.seed, policy_env, info)
    print(f"wrote {out / 'policy.pt'} after generations {start}..{trainer.generations - 1} ({mode}, tilt "
          f"{args.tilt_deg} deg, mirrored arms {args.mirror_arms}, episode cap {trainer.episode_cap(start)} steps, "
          f"arm weights × {args.arm_weight_scale}, training track "
          f"{'flat' if args.train_terrain_seed is None else f'rough{args.train_terrain_seed}'}"
          f"{f' + {args.train_terrain_count - 1} more' if args.train_terrain_count > 1 else ''})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
