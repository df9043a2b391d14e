"""Seconds per training generation of a real run, continued from one of its checkpoints (issue 26).

Loads a training checkpoint folder (``results/checkpoints/<mode>/seed<S>/<key>[/attemptK]``) with the
resolved config it was trained under (``results/config/<hash>.yaml``), then times ``--generations``
calls of the trainer's own ``Trainer.run_generation`` (population rollout, SAC phase, ES update, walk
probe), one torch thread. With σ constant the run can be continued past its last generation, so a
finished run's checkpoint serves. To compare two trees on the same checkpoint, run it from each with
``PYTHONPATH=<tree>/src``, alternately, on a quiet machine:

    OMP_NUM_THREADS=1 .venv/bin/python bench/perf/generation_time.py --config results/config/<hash>.yaml \\
        --checkpoint-dir results/checkpoints/normal/seed2/<key>/attempt3 --generations 10
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch

import armswing
from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.population import make_batch_walker
from armswing.agent.trainer import Trainer
from armswing.config import horizon_free, load_config


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True, help="the run's resolved config (results/config/<hash>.yaml)")
    parser.add_argument("--checkpoint-dir", required=True, type=Path)
    parser.add_argument("--generations", type=int, default=10)
    args = parser.parse_args()
    torch.set_num_threads(1)
    config = load_config(args.config)
    state = load_checkpoint(args.checkpoint_dir)
    if state is None:
        parser.exit(2, f"{args.checkpoint_dir}: no checkpoint there\n")
    start_gen = int(state["next_generation"])
    if start_gen + args.generations > config["train"]["generations"]:
        if not horizon_free(config):
            parser.exit(2, "the run's σ is scheduled (es.sigma_init != es.sigma_final): it cannot be continued "
                           f"past train.generations ({config['train']['generations']})\n")
        config["train"]["generations"] = start_gen + args.generations
    trainer = Trainer(config, state["mode"], state["seed"], make_batch_walker(config, state["mode"]))
    trainer.load_state_dict(state)
    steps0, t0 = trainer.env_steps, time.perf_counter()
    for _ in range(args.generations):
        row = trainer.run_generation()
    wall = time.perf_counter() - t0
    print(f"armswing {Path(armswing.__file__).parent}: {state['mode']} seed {state['seed']}, generations "
          f"{start_gen}–{trainer.next_generation - 1}: {wall:.1f} s, {wall / args.generations:.2f} s a generation, "
          f"{(trainer.env_steps - steps0) / wall:.0f} env steps/s; last best return {row['pop_return_max']:.3f}")


if __name__ == "__main__":
    main()
