"""Pilot P6 (paper/notebook/stability.md): continue a shipped normal policy for 100 generations from
generation 850 under one arm's levers; the returned policy by the default walk selection.

    .venv/bin/python paper/notebook/pilots/p6.py ARM SEED OUT_DIR      (ARM: C, M, L or D; from the repo root)

C: the default; M: ``agent.network: residual`` (the shipped linear map is its prefix, the residual's
output layer 0; rejected and removed: run M at the commit before the one paper/REJECTED.md names); L: ``train.late_episode_steps: 2400`` (60 s episodes); D: contact softness and actuator
delay randomisation (time constant × U[1, 1.5], delay 0–2 of 3 physics steps). Training seed 7000 + SEED; θ_c
and the observation statistics (count 1e7, so they barely move) from the shipped policy.pt; no random
warm start. Writes OUT_DIR/policy.pt.
"""

import copy
import logging
import sys
import time
from pathlib import Path

import numpy as np
import torch

from armswing.agent.networks import get_flat_params, set_flat_params
from armswing.agent.policy import load_policy, save_policy
from armswing.agent.population import make_batch_walker
from armswing.agent.trainer import Trainer
from armswing.config import load_config, validate_config

SHIPPED = Path("paper/results")
ARMS = {"C": {}, "M": {("agent", "network"): "residual"}, "L": {("train", "late_episode_steps"): 2400},
        "D": {("train", "randomize_contact_softness"): 0.5, ("train", "actuator_delay_max_substeps"): 2}}


def main() -> None:
    arm, seed, out = sys.argv[1], int(sys.argv[2]), Path(sys.argv[3])
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", datefmt="%H:%M:%S")
    log = logging.getLogger("armswing.train")
    cfg = copy.deepcopy(load_config(SHIPPED / "config.yaml"))
    cfg["train"]["generations"] = 950
    cfg["train"]["walk_restarts"] = 0
    for (section, key), value in ARMS[arm].items():
        cfg[section][key] = value
    cfg = validate_config(cfg)
    torch.set_num_threads(1)
    pol = load_policy(SHIPPED / "train" / "normal" / f"seed{seed}" / "policy.pt")
    tr = Trainer(cfg, "normal", 7000 + seed, make_batch_walker(cfg, "normal"))
    lin = get_flat_params(pol.actor).numpy()
    centre = tr.es_centre().copy()
    centre[:lin.size] = lin  # a linear flat vector is the residual actor's prefix
    tr.centre = centre.astype(np.float32)
    set_flat_params(tr.actor, torch.from_numpy(tr.centre))
    tr.replay.stats_count = 1e7
    tr.replay.stats_mean = np.asarray(pol.obs_mean, np.float64).copy()
    tr.replay.stats_m2 = np.asarray(pol.obs_var, np.float64) * 1e7
    tr.warm_started = True
    tr.next_generation = 850
    t0 = time.perf_counter()
    while tr.next_generation < cfg["train"]["generations"]:
        row = tr.run_generation()
        if tr.next_generation % 10 == 0:
            log.info(f"{arm} seed {seed} gen {tr.next_generation} pop max {row['pop_return_max']:.1f} "
                     f"probe {row['probe_distance_m']:.1f} walks {row['probe_walks']} {time.perf_counter() - t0:.0f}s")
    actor, info = tr.select_returned_policy()
    mean, var = tr.returned_obs_stats
    out.mkdir(parents=True, exist_ok=True)
    save_policy(out / "policy.pt", actor, mean, var, "normal", seed, pol.meta["env_kwargs"], info)
    log.info(f"{arm} seed {seed} done in {(time.perf_counter() - t0) / 60:.1f} min: {info.get('chosen')} "
             f"generation {info.get('generation')}")


if __name__ == "__main__":
    main()
