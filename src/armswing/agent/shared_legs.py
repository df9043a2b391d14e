"""Shared legs (not in paper, DEVIATIONS D-walk-33): a continuation's start from its fixed parent.

Under ``train.init: shared_legs`` the three modes of seed s continue from one parent, the from-scratch
fixed policy of seed s. :func:`init_from_parent` writes the continuation's linear actor:

- **leg rows** (the six leg actions, mean and log-std heads): the parent's weights on the observations
  the parent has, mapped by observation name; 0 on the observations it lacks (the shoulders');
- **shoulder rows of the mean head**: the mode's phase law (:func:`shoulder_law`) at gain g
  (``train.shared_legs.arm_gain``), a_shoulder = g · (forward swing of its partner hip about the hip's
  start angle) / (the shoulder's set-point half-range), the partner hip from the mode's phase
  (``armswing.modes.partner_hips``). Written in the normalised observation of the parent's statistics,
  into the pre-squash mean (tanh bends it by < 1 % at |a| ≤ 0.17). ES changes it freely: it is a start,
  never a trajectory the returned policy must follow;
- **shoulder rows of the log-std head**: the mean of its leg rows.

:func:`prior_stats` gives the running observation statistics their start: the parent's moments on the
mapped entries, weighted as ``train.shared_legs.obs_prior_samples`` observations (policy.pt stores no
count); the unmapped (shoulder) entries start from the continuation's own data (the trainer reseats
them after the warm start and after generation 0). Critics, replay and the SAC warm start are fresh.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np
import torch

from armswing.agent.policy import OBS_EPS
from armswing.modes import LEG_JOINTS, arm_mode, partner_hips
from armswing.sim.formulas import observation_names
from armswing.sim.model import INITIAL_JOINT_DEG, JOINT_RANGE_DEG


def phase_penalty_value(corr: float, weight: float, bar: float) -> float:
    """One episode's phase penalty (``train.phase_penalty``): weight × max(0, bar − c); an undefined c (NaN:
    an early fall, a still shoulder) counts as −1, fully out of phase, never as NaN."""
    c = float(corr) if np.isfinite(corr) else -1.0
    return float(weight) * max(0.0, float(bar) - c)


def parent_digest(parent: dict) -> str:
    """12 hex digits of a parent policy's weights and observation statistics (its network too): the
    continuation's checkpoint key, so that a retrained parent never resumes an old continuation."""
    h = hashlib.sha256(str(parent.get("network")).encode())
    for key in sorted(parent["actor_state_dict"]):
        h.update(key.encode())
        h.update(parent["actor_state_dict"][key].detach().cpu().numpy().astype(np.float32).tobytes())
    for key in ("obs_mean", "obs_var"):
        value = parent.get(key)
        h.update(b"none" if value is None else np.asarray(value, np.float32).tobytes())
    return h.hexdigest()[:12]


def parent_observation_names(parent: dict) -> list[str]:
    """The parent's observation names: a fixed-arms policy (legs only), as ``armswing.sim`` names them."""
    if parent.get("arm_mode") != "fixed" or parent.get("network") != "linear":
        raise ValueError(f"a shared-legs parent must be a linear fixed-mode policy, got arm_mode "
                         f"{parent.get('arm_mode')!r}, network {parent.get('network')!r}")
    names = observation_names(LEG_JOINTS)
    if len(names) != int(parent["obs_dim"]):
        raise ValueError(f"parent obs_dim {parent['obs_dim']} does not match the fixed mode's {len(names)} observations")
    return names


def observation_map(child: list[str], parent: list[str]) -> np.ndarray:
    """For each child observation index, the parent's index of the same name, or −1."""
    where = {name: i for i, name in enumerate(parent)}
    return np.array([where.get(name, -1) for name in child], np.int64)


def shoulder_law(mode: str, joint_names: list[str], obs_names: list[str], gain: float,
                 obs_mean: np.ndarray, obs_var: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mode's phase law as the shoulder rows of a linear map on the normalised observation:
    (weight (n_shoulders, obs_dim), bias (n_shoulders,)), shoulders in action order.

    The hip angle θ = μ + s·x (x the normalised entry, s = √(var + 1e-8)); its forward swing about the
    start angle θ0 is −(θ − θ0), so a = g·(−(μ − θ0) − s·x)/h, h the shoulder's set-point half-range."""
    partner = partner_hips(arm_mode(mode).arm_phase)
    lo, hi = JOINT_RANGE_DEG["shoulder"]
    half = math.radians(hi - lo) / 2.0
    hip0 = math.radians(INITIAL_JOINT_DEG["hip"])
    shoulders = [j for j in joint_names if j.endswith("shoulder")]
    weight = np.zeros((len(shoulders), len(obs_names)), np.float32)
    bias = np.zeros(len(shoulders), np.float32)
    for row, shoulder in enumerate(shoulders):
        k = obs_names.index(f"angle_{partner[shoulder]}")
        s = math.sqrt(float(obs_var[k]) + OBS_EPS)
        weight[row, k] = -gain * s / half
        bias[row] = -gain * (float(obs_mean[k]) - hip0) / half
    return weight, bias


def prior_stats(parent: dict, obs_map: np.ndarray, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """(mean, m2) of the continuation's running statistics at their start, weighted as ``samples``
    observations: the parent's moments on the mapped entries, 0 on the unmapped ones (reseated from data)."""
    mapped = obs_map >= 0
    mean, m2 = np.zeros(obs_map.size), np.zeros(obs_map.size)
    if parent.get("obs_mean") is not None:
        mean[mapped] = np.asarray(parent["obs_mean"], np.float64)[obs_map[mapped]]
        m2[mapped] = np.asarray(parent["obs_var"], np.float64)[obs_map[mapped]] * samples
    return mean, m2


def init_from_parent(actor, parent: dict, mode: str, joint_names: list[str], obs_names: list[str],
                     gain: float, obs_mean: np.ndarray, obs_var: np.ndarray) -> None:
    """Write the continuation's start into ``actor`` (a linear Actor of the child's sizes), in place
    (module docstring). ``obs_mean``/``obs_var``: the statistics the law is written in (the prior's)."""
    if actor.network != "linear":
        raise ValueError(f"shared legs need a linear actor, got {actor.network!r}")
    pnames = parent_observation_names(parent)
    omap = observation_map(obs_names, pnames)
    amap = np.array([list(LEG_JOINTS).index(j) if j in LEG_JOINTS else -1 for j in joint_names], np.int64)
    sd = parent["actor_state_dict"]
    cols = np.flatnonzero(omap >= 0)
    legs = np.flatnonzero(amap >= 0)
    with torch.no_grad():
        for head in ("mean_head", "log_std_head"):
            w_p, b_p = sd[f"{head}.weight"].float(), sd[f"{head}.bias"].float()
            w = torch.zeros(len(joint_names), len(obs_names))
            b = torch.zeros(len(joint_names))
            for i in legs:
                w[i, torch.from_numpy(cols)] = w_p[amap[i], torch.from_numpy(omap[cols])]
                b[i] = b_p[amap[i]]
            arms = np.flatnonzero(amap < 0)
            if arms.size and head == "log_std_head":
                w[torch.from_numpy(arms)] = w[torch.from_numpy(legs)].mean(0)
                b[torch.from_numpy(arms)] = b[torch.from_numpy(legs)].mean()
            elif arms.size:
                law_w, law_b = shoulder_law(mode, joint_names, obs_names, gain, obs_mean, obs_var)
                w[torch.from_numpy(arms)] = torch.from_numpy(law_w)
                b[torch.from_numpy(arms)] = torch.from_numpy(law_b)
            getattr(actor, head).weight.copy_(w)
            getattr(actor, head).bias.copy_(b)
