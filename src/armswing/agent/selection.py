"""The returned policy (§4: "the highest-performing policy at the end of training"; ``select`` section,
D-agent-16, D-walk-20).

Returned policy (``select`` section, DEVIATIONS D-walk-20): a hall of fame keeps the 3 individuals
with the best single-episode fitness ever seen under the paper's reward (with their observation
statistics), and a probe archive the ``select.probe_candidates`` walk-probed members with the longest
probe distance. ``select.method: training_return`` re-evaluates the hall of fame and the final θ_c
deterministically, ⌊N/4⌋ episodes of the training horizon each, and saves the best mean return as
policy.pt. ``walk`` rolls every candidate (hall of fame, probe archive, final θ_c) out as walk-check does, from ``select.episodes`` reset-noise draws shared by every candidate:
the most episodes that meet walk-check's flat criterion (no fall, speed, |X|, alternation, the arm
phase the mode asks for, with both shoulders' phase correlation ≥ ``select.min_arm_phase_corr``, D-walk-27) wins, then the most survived, then the longest mean distance (D-walk-20).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

from armswing import gait
from armswing.agent import perturb
from armswing.agent.networks import Actor, PopulationActor, set_flat_params
from armswing.agent.policy import OBS_EPS, normalize_obs
from armswing.agent.population import rollout

HALL_OF_FAME_SIZE = 3
#: select.method walk draws its reset seeds at or above this: walk-check resets with the policy seed
#: (0–4 in the default config), the evaluation and the walk probe with 0
WALK_SELECT_MIN_RESET_SEED = 1000


@dataclass(frozen=True)
class Run:
    """What the returned policy's choice reads of a training run (``Trainer.selection_run`` builds it):
    the settings, the candidates and the streams and factories the re-evaluation draws from."""

    config: dict
    mode: str
    obs_dim: int
    act_dim: int
    n_members: int
    max_steps: int
    hall_of_fame: list[dict]
    probe_archive: list[dict]
    final: dict
    """the final θ_c as a candidate (:func:`candidate`'s keys)"""
    new_actor: Callable[[], Actor]
    """a fresh actor of the run's network and sizes, on the CPU"""
    template: Actor
    """the population's template network (``select.method training_return``)"""
    env_factory: Callable
    env_rng: np.random.Generator
    perturb_rng: np.random.Generator


def probe_archive_rank(candidate: dict) -> tuple:
    """Sort key of the probe archive: probes that met the flat criterion first, then the longest probe
    distance, then the earlier generation."""
    distance = candidate["probe_distance_m"]
    return (-candidate["probe_walks"], -(distance if np.isfinite(distance) else -np.inf), candidate["generation"])


def select_best(returns: np.ndarray, survived: np.ndarray | None = None, walked: np.ndarray | None = None,
                walked_check: np.ndarray | None = None) -> int:
    """Index of the returned policy: the highest mean return (``returns``: any score, higher is
    better); with ``survived`` (fraction of the re-evaluation episodes that reached the horizon) the
    most survived first; with ``walked_check`` (fraction that met walk-check's flat criterion) the most
    of those before that, and with ``walked`` (fraction that met it with ``select.min_arm_phase_corr``'s
    arm bar too) the most of those first. A remaining tie goes to the first candidate."""
    keys = ([np.asarray(k, float) for k in (walked, walked_check, survived) if k is not None]
            + [np.asarray(returns, float)])
    top = np.arange(len(keys[-1]))
    for key in keys:
        top = top[key[top] == key[top].max()]
    return int(top[0])


def candidate(params, fitness, generation, member, obs_mean, obs_var, **extra) -> dict:
    """A returned-policy candidate: copies of its parameters and observation statistics."""
    return {
        "fitness": float(fitness), "generation": generation, "member": member, "params": params.copy(),
        "obs_mean": None if obs_mean is None else obs_mean.copy(),
        "obs_var": None if obs_var is None else obs_var.copy(), **extra,
    }

def update_hall_of_fame(hall: list[dict], params, fitness, generation, obs_mean, obs_var) -> None:
    """Keep the best single-episode fitness of this generation among the :data:`HALL_OF_FAME_SIZE` best ever."""
    b = int(np.argmax(fitness))
    hall.append(candidate(params[b], fitness[b], generation, b, obs_mean, obs_var))
    hall.sort(key=lambda c: (-c["fitness"], c["generation"]))
    del hall[HALL_OF_FAME_SIZE:]

def update_probe_archive(archive: list[dict], keep: int, params, fitness, generation, member, probe, obs_mean,
                         obs_var) -> None:
    """Add a walk-probed member to the archive, which keeps the ``keep`` best by :func:`probe_archive_rank`."""
    if not keep:
        return
    archive.append(candidate(
        params, fitness, generation, member, obs_mean, obs_var,
        probe_distance_m=float(probe["probe_distance_m"]), probe_walks=float(probe["probe_walks"])))
    archive.sort(key=probe_archive_rank)
    del archive[keep:]


def returned_policy_candidates(run: Run, with_probes: bool) -> list[dict]:
    """What the returned policy is chosen among: the hall of fame, the probe archive (``with_probes``)
    and the final θ_c, each with its ``source``."""
    return ([{**c, "source": "hall_of_fame"} for c in run.hall_of_fame]
            + ([{**c, "source": "probe_archive"} for c in run.probe_archive] if with_probes else [])
            + [{**run.final, "source": "final_centre"}])

def _rows(run: Run, cands: list[dict], reps: int):
    """Each candidate's parameters and observation statistics repeated ``reps`` times (row c·reps + k):
    (params, obs_mean, obs_var), the statistics None when normalisation is off."""
    params = np.repeat(np.stack([c["params"] for c in cands]), reps, axis=0)
    if run.config["agent"]["obs_normalization"] == "none":
        return params, None, None
    dim = run.obs_dim

    def stat(key, fill):
        return np.repeat(np.stack([c[key] if c[key] is not None else np.full(dim, fill, np.float32)
                                   for c in cands]), reps, axis=0)

    return params, stat("obs_mean", 0.0), stat("obs_var", 1.0 - OBS_EPS)


def select_returned_policy(run: Run) -> tuple[Actor, dict, tuple]:
    """The returned policy among the run's candidates, by ``select.method`` (module docstring): its actor,
    the choice's record and the chosen candidate's observation statistics (obs_mean, obs_var)."""
    sel = run.config["select"]
    cands = returned_policy_candidates(run, with_probes=sel["method"] != "training_return")
    if sel["method"] == "walk":
        return _select_by_walk(run, cands)
    reps, steps = max(1, run.n_members // 4), run.max_steps
    env = run.env_factory(len(cands) * reps, int(run.env_rng.integers(2**31)))
    env.max_episode_steps = steps
    params, mean, var = _rows(run, cands, reps)
    roll = rollout(env, int(run.env_rng.integers(2**31)), steps, run.act_dim,
                   PopulationActor(run.template, torch.from_numpy(params)), mean, var)
    scores = roll.returns.reshape(len(cands), reps).mean(1)
    survived = (roll.lengths >= steps).reshape(len(cands), reps).mean(1)
    best = select_best(scores)
    chosen = cands[best]
    actor = run.new_actor()
    set_flat_params(actor, torch.from_numpy(chosen["params"]))
    info = {
        "method": sel["method"], "chosen": chosen["source"],
        "generation": int(chosen["generation"]), "member": int(chosen["member"]),
        "training_fitness": chosen["fitness"], "reevaluation_return_mean": float(scores[best]),
        "reevaluation_survived_fraction": float(survived[best]),
        "reevaluation_episodes": reps, "reevaluation_steps": steps,
        "candidates": [{"source": c["source"], "generation": int(c["generation"]),
                        "return_mean": float(sc), "survived_fraction": float(sv)}
                       for c, sc, sv in zip(cands, scores, survived, strict=True)],
    }
    return actor, info, (chosen["obs_mean"], chosen["obs_var"])

def _batched_walk_rollouts(run: Run, cands: list[dict], resets: list[int]) -> list[list[gait.Rollout]]:
    """Every candidate × reset in one lockstep batch (``gait.rollout_batch``), under pushes drawn once
    and shared by every candidate (``select.push_max_impulse_ns``, D-walk-25): row c·E + e is candidate
    c from reset e."""
    sel, env = run.config["select"], run.config["env"]
    n_eps = len(resets)
    params, mean, var = _rows(run, cands, n_eps)
    with torch.random.fork_rng(devices=[]):  # a fresh actor's init must not move the global stream
        template = run.new_actor()
    pop = PopulationActor(template, torch.from_numpy(params), device="cpu")
    state = [pop.initial_state()]

    @torch.no_grad()
    def act(obs):
        x = torch.from_numpy(normalize_obs(np.asarray(obs, np.float32), mean, var))
        mu, _, state[0] = pop(x, state[0])
        return torch.tanh(mu).numpy()

    steps = int(round(sel["horizon_s"] / env["control_dt_s"]))
    pushes = perturb.draw_push_plan(run.perturb_rng, len(cands), n_eps, steps, env["control_dt_s"],
                                    sel["push_interval_s"], sel["push_max_impulse_ns"])
    rolls = gait.rollout_batch(act, run.mode, [r for _ in cands for r in resets], env, sel["horizon_s"],
                               pushes=pushes, contact_debounce_s=run.config["metrics"]["contact_debounce_s"])
    return [rolls[c * n_eps:(c + 1) * n_eps] for c in range(len(cands))]


def _select_by_walk(run: Run, cands: list[dict]) -> tuple[Actor, dict, tuple]:
    """``select.method: walk``: every candidate rolled out from the same ``select.episodes``
    reset-noise draws (seeds ≥ WALK_SELECT_MIN_RESET_SEED, never walk-check's or the evaluation's),
    ``select.horizon_s`` on flat ground, the rollout walk-check does; the most episodes that meet
    walk-check's flat criterion wins, then the most that reach the horizon, then the longest mean
    distance. With ``select.min_arm_phase_corr`` > 0 an episode walks only when the arms reach it too;
    among candidates equal on that, walk-check's own criterion (arms in the mode's phase at all) ranks
    next, so a candidate of the mode still wins over one that only survives (D-walk-27)."""
    sel = run.config["select"]
    crit = {**run.config["walk_check"], "flat_horizon_s": sel["horizon_s"]}
    resets = [int(r) for r in run.env_rng.integers(WALK_SELECT_MIN_RESET_SEED, 2**31, size=sel["episodes"])]
    walked, walked_check, survived, distance = [], [], [], []
    for rolls in _batched_walk_rollouts(run, cands, resets):
        walked.append(float(np.mean([gait.flat_passes(r, crit, sel["min_arm_phase_corr"]) for r in rolls])))
        walked_check.append(float(np.mean([gait.flat_passes(r, crit) for r in rolls])))
        survived.append(float(np.mean([not r.fell and r.duration_s >= sel["horizon_s"] - 1e-6 for r in rolls])))
        distance.append(float(np.mean([r.distance_m for r in rolls])))
    best = select_best(distance, survived, walked, walked_check)
    chosen = cands[best]
    actor = run.new_actor()
    set_flat_params(actor, torch.from_numpy(chosen["params"]))
    info = {
        "method": "walk", "chosen": chosen["source"],
        "generation": int(chosen["generation"]), "member": int(chosen["member"]),
        "training_fitness": chosen["fitness"], "reevaluation_walk_fraction": walked[best],
        "reevaluation_walk_check_fraction": walked_check[best],
        "reevaluation_survived_fraction": survived[best], "reevaluation_distance_mean_m": distance[best],
        "reevaluation_episodes": len(resets), "reevaluation_steps": int(round(sel["horizon_s"] / run.config["env"]["control_dt_s"])),
        "reevaluation_reset_seeds": resets,
        "candidates": [{"source": c["source"], "generation": int(c["generation"]), "walk_fraction": w,
                        "walk_check_fraction": wc, "survived_fraction": sv, "distance_mean_m": d}
                       for c, w, wc, sv, d in zip(cands, walked, walked_check, survived, distance, strict=True)],
    }
    return actor, info, (chosen["obs_mean"], chosen["obs_var"])
