"""Walking probe: Augmented Random Search (Mania et al. 2018, "Simple random search provides a
competitive approach to reinforcement learning") with a linear policy on ``BatchWalker``.

Not the paper's agent: a cheap yardstick for issue 4, to measure which environment levers
(assist damping and its curriculum, set-point stiffness, the zero-action pose, termination
thresholds) make walking reachable at all, before spending ES–SAC budgets on them. Prints, every
10 iterations: env steps, population return, and the centre policy's deterministic return,
episode length and distance; optionally saves the centre policy (``--save``).

    OMP_NUM_THREADS=1 .venv/bin/python bench/ars_probe.py --minutes 3
    OMP_NUM_THREADS=1 .venv/bin/python bench/ars_probe.py --env '{"torso_world_damping": 1000}' --minutes 5
    OMP_NUM_THREADS=1 .venv/bin/python bench/ars_probe.py --env '{"torso_world_damping": 1000}' \\
        --assist linear --anneal-fraction 0.7 --minutes 12
    OMP_NUM_THREADS=1 .venv/bin/python bench/ars_probe.py --env '{"torso_world_damping": 1000}' \\
        --assist adaptive --minutes 15 --save /tmp/ars_centre.npz
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from armswing.agent.es import weighted_mixing
from armswing.config import load_config
from armswing.sim.batch import BatchWalker
from armswing.sim.model import set_torso_world_damping


class LinearPolicy:
    """A saved ARS centre as a walk-check policy (``reset``/``act``)."""

    def __init__(self, npz: str) -> None:
        d = np.load(npz)
        self.mu, self.var = d["mu"], d["var"]
        self.ad, self.od = int(d["act_dim"]), int(d["obs_dim"])
        self.w = d["theta"][: self.ad * self.od].reshape(self.ad, self.od)
        self.b = d["theta"][self.ad * self.od:]

    def reset(self) -> None:
        pass

    def act(self, obs: np.ndarray) -> np.ndarray:
        z = np.clip((obs - self.mu) / np.sqrt(self.var + 1e-8), -5, 5)
        return np.tanh(self.w @ z + self.b)


def evaluate(npz: str, mode: str, env_kwargs: dict, crit: dict, debounce_s: float) -> None:
    from armswing.analysis.walk_check import flat_passes, rollout_policy

    r, _ = rollout_policy(LinearPolicy(npz), mode, 0, "flat", 0, env_kwargs, crit["flat_horizon_s"],
                          contact_debounce_s=debounce_s)
    print(f"flat {r.duration_s:.2f} s: fell={r.fell} ({r.termination_reason or 'time limit'}) distance {r.distance_m:.2f} m "
          f"V_y {r.mean_vy_mps:.2f} m/s |X| {r.mean_abs_x_m:.2f} m strikes/s {r.step_frequency_hz:.2f} "
          f"alternation {r.alternation:.2f} corr(Rs, contra hip) {r.corr_rs_contra_hip:.2f} "
          f"corr(Rs, ipsi hip) {r.corr_rs_ipsi_hip:.2f} walks={flat_passes(r, crit)}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="config.yaml")
    p.add_argument("--env", default="{}", help="JSON overrides of the config's env section")
    p.add_argument("--mode", default="normal")
    p.add_argument("--steps", type=int, default=400, help="episode cap (control steps)")
    p.add_argument("--directions", type=int, default=12)
    p.add_argument("--top", type=int, default=6)
    p.add_argument("--sigma", type=float, default=0.03)
    p.add_argument("--lr", type=float, default=0.02)
    p.add_argument("--minutes", type=float, default=3.0)
    p.add_argument("--assist", choices=["constant", "linear", "adaptive"], default="constant",
                   help="how the env's torso_world_damping evolves: constant; linear decay to 0 over "
                        "--anneal-fraction of the time; adaptive ×0.8 whenever the centre survives the "
                        "episode and covers ≥ 0.8 m/s × episode time (--factor, --floor)")
    p.add_argument("--anneal-fraction", type=float, default=0.7)
    p.add_argument("--factor", type=float, default=0.8, help="adaptive: damping multiplier per success")
    p.add_argument("--floor", type=float, default=20.0, help="adaptive: below this the assist switches off")
    p.add_argument("--rotations-only", action="store_true", help="assist the torso rotations, not z")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--update", choices=["ars", "cem"], default="ars",
                   help="ars: Mania et al.'s antithetic step; cem: the trainer's weighted mixing of the "
                        "best half (the paper's ES step) with --sigma as the absolute noise")
    p.add_argument("--save", default=None, help="npz path for the final centre policy")
    p.add_argument("--evaluate", default=None, metavar="NPZ",
                   help="train nothing: roll a saved centre policy out with walk-check's flat rollout (20 s)")
    args = p.parse_args()

    config = load_config(args.config)
    env_kwargs = {**config["env"], **json.loads(args.env)}
    if args.evaluate:
        evaluate(args.evaluate, args.mode, env_kwargs, config["walk_check"], config["metrics"]["contact_debounce_s"])
        return
    d0 = float(env_kwargs.get("torso_world_damping", 0.0))
    n = args.directions
    env = BatchWalker(2 * n, args.mode, max_episode_steps=args.steps, seed=args.seed, **env_kwargs)
    od, ad = env.obs_dim, env.act_dim
    rng = np.random.default_rng(args.seed)
    theta = np.zeros(ad * od + ad)
    mu, var, count = np.zeros(od), np.ones(od), 1e-4

    def act(params: np.ndarray, obs: np.ndarray) -> np.ndarray:
        z = np.clip((obs - mu) / np.sqrt(var + 1e-8), -5, 5)
        w = params[:, : ad * od].reshape(-1, ad, od)
        return np.tanh(np.einsum("nao,no->na", w, z) + params[:, ad * od:])

    damping, t0, it, total = d0, time.time(), 0, 0
    while time.time() - t0 < args.minutes * 60:
        if args.assist == "linear":
            damping = d0 * max(0.0, 1 - (time.time() - t0) / (args.anneal_fraction * args.minutes * 60))
        set_torso_world_damping(env.model, damping, 0.0 if args.rotations_only else damping)
        eps = rng.standard_normal((n, theta.size))
        params = np.concatenate([theta + args.sigma * eps, theta - args.sigma * eps])
        obs, ret, alive, seen = env.reset(), np.zeros(2 * n), np.ones(2 * n, bool), []
        for _ in range(args.steps):
            obs, r, term, trunc, _ = env.step(act(params, obs))
            ret += r
            seen.append(obs[alive])
            total += int(alive.sum())
            alive = ~(term | trunc)
            if not alive.any():
                break
        x = np.concatenate(seen)  # running observation statistics (ARS-V2)
        m, v, k = x.mean(0), x.var(0), len(x)
        delta, new = m - mu, count + k
        mu, var = mu + delta * k / new, (var * count + v * k + delta**2 * count * k / new) / new
        count = new
        if args.update == "ars":
            rp, rm = ret[:n], ret[n:]
            best = np.argsort(-np.maximum(rp, rm))[: args.top]
            sd = np.concatenate([rp[best], rm[best]]).std() + 1e-8
            theta = theta + args.lr / (args.top * sd) * ((rp[best] - rm[best])[:, None] * eps[best]).sum(0)
        else:  # the trainer's ES step: log-rank weighted mix of the best half (es.weighted_mixing)
            theta = weighted_mixing(params, ret, 0.5, "log_rank").astype(np.float64)
        it += 1
        if it % 10 == 0:
            obs, rc, length, y = env.reset(), 0.0, 0, 0.0
            centre = np.tile(theta, (2 * n, 1))
            for _ in range(args.steps):
                obs, r, term, trunc, info = env.step(act(centre, obs))
                rc, length, y = rc + r[0], length + 1, float(info["torso_pos_m"][0, 1])
                if term[0] or trunc[0]:
                    break
            if args.assist == "adaptive" and length >= args.steps and y >= 0.8 * args.steps * env.dt:
                damping = damping * args.factor if damping > args.floor else 0.0
            print(f"iter {it} t={time.time() - t0:.0f}s env_steps={total} pop_return mean={ret.mean():.1f} "
                  f"max={ret.max():.1f} | damping={damping:.0f} centre return={rc:.1f} steps={length} "
                  f"y={y:.2f} m", flush=True)
    if args.save:
        np.savez(args.save, theta=theta, mu=mu, var=var, act_dim=ad, obs_dim=od)


if __name__ == "__main__":
    main()
