"""Gait sensitivity (issue 39, D-analysis-16): how a gait answers one small disturbance, stride after stride.

Hobbelen & Wisse's Gait Sensitivity Norm (IEEE T-RO 2007) is the 2-norm, over the heel strikes after a
floor-height step e, of the change of step time and step length per unit e. This measure keeps that and adds
torso roll at each heel strike and a lateral torso impulse (this project's extension, not theirs):

* copies of the policy in one ``BatchWalker`` (``batch_rollout.BatchRollout``), all reset from evaluation's start
  state (reset seed 0): a **twin** per disturbance on the same ``step`` terrain at h = 0 (the same edge), and the
  disturbed copies — a floor step ±``floor_step_m`` under the landing of heel strike k+1, and a lateral impulse
  ±``lateral_impulse_ns`` in the control step after heel strike k, at ``starts`` consecutive strikes k after
  ``stability.settle_s``;
* at the ``2 × horizon_strides`` heel strikes k+1 … the difference from the twin's strike of the same index
  (same foot) of step time / the twin's median step time, step length (ankle to ankle) / its median and torso roll
  / ``env.max_tilt_rad``; a copy's norm n = √ΣΔ² / ê with ê = h / leg length or J / (M √(g · leg));
* per kind GSN = √(mean n²) over its copies; ``gait_sensitivity`` = √((GSN_floor² + GSN_push²) / 2).

A copy that falls, changes the foot order or stops stepping gets the cap √(3 · strikes) / ê; a policy without a
steady gait gets it for every copy. See :func:`copy_norms`, :func:`half_peak_strides`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from armswing.analysis.batch_rollout import BatchRollout, Recorder, leg_length_m
from armswing.analysis.schema import Column, Schema
from armswing.gait import debounce_samples, heel_strikes

GRAVITY_MPS2 = 9.81
KINDS = ("floor_step", "lateral_push")
INDICATORS = ("step_time", "step_length", "roll")
FAR_EDGE_AHEAD_M = 70.0
"""The push copies' and the pilot's edge (h = 0): this far ahead of the start, beyond any horizon's walk."""

f, i, s = "float64", "int64", "string"
SCHEMA = Schema("stability_sensitivity", (
    Column("mode", s, "", "arm mode"), Column("seed", i, "", "policy seed"),
    Column("status", s, "", "ok | no_steady_gait | fails_undisturbed"),
    Column("gait_sensitivity", f, "", "√((gsn_floor_step² + gsn_lateral_push²) / 2), dimensionless"),
    Column("gsn_floor_step", f, "", "RMS over the floor copies of √ΣΔ² / ê (step time, length, roll)"),
    Column("gsn_lateral_push", f, "", "RMS over the push copies of √ΣΔ² / ê"),
    Column("gsn_hw", f, "", "Hobbelen & Wisse's GSN proper: floor step, step time and length only"),
    *(Column(f"{k}_{ind}", f, "", f"{ind}'s part of gsn_{k}") for k in KINDS for ind in INDICATORS),
    *(Column(f"roll_half_peak_strides_{k}", f, "strides",
             "median over the copies: strides until the roll envelope is below half its peak (16 = not within 15)")
      for k in KINDS),
    *(Column(f"n_capped_{k}", i, "", "copies that fell, changed foot order or stopped (given the cap)") for k in KINDS),
    Column("n_copies", i, "", "disturbed copies per kind"),
    Column("nominal_step_time_s", f, "s", "the push twin's median step time over the horizon"),
    Column("nominal_step_length_m", f, "m", "the push twin's median step length"),
    Column("floor_edge_gap_min_m", f, "m", "smallest gap between stance toe and landing heel at the placed edges"),
    Column("cap_floor_step", f, "", "the value of a capped floor copy, √(3·strikes)/ê"),
    Column("cap_lateral_push", f, "", "the value of a capped push copy"),
))
del f, i, s


# ------------------------------------------------------------------------------ pure pieces
def merged_strikes(contact: np.ndarray, debounce_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Steps: heel strikes of both feet in time order from (T, 2) [right, left] contact flags, (samples, feet) with
    feet 0 = right, 1 = left. A strike of the same foot as the step before (the foot came down twice) is not a new
    step, so the feet alternate; a tie puts the right foot first."""
    events = sorted([(int(t), foot) for foot in (0, 1) for t in heel_strikes(contact[:, foot], debounce_steps)])
    steps = [e for k, e in enumerate(events) if k == 0 or e[1] != events[k - 1][1]]
    return (np.array([e[0] for e in steps], dtype=np.int64), np.array([e[1] for e in steps], dtype=np.int64))


def strike_indicators(samples: np.ndarray, feet: np.ndarray, ankle_y_m: np.ndarray, roll_rad: np.ndarray,
                      dt: float) -> np.ndarray:
    """(m, 3) step time (s; NaN for the first strike), step length (striking ankle's y − the other's, m) and
    torso roll (rad) at each strike; ``ankle_y_m`` (m, 2) the ankles' y at the strikes, ``roll_rad`` (m,)."""
    m = len(samples)
    out = np.full((m, 3), np.nan)
    if m:
        out[1:, 0] = np.diff(samples) * dt
        rows = np.arange(m)
        out[:, 1] = ankle_y_m[rows, feet] - ankle_y_m[rows, 1 - feet]
        out[:, 2] = roll_rad
    return out


def copy_norms(delta: np.ndarray, scales: np.ndarray, e_hat: float) -> tuple[float, np.ndarray]:
    """A disturbed copy's norm √(Σ_j Σ_i (Δ_ji / scale_i)²) / ê and each indicator's part √(Σ_j (Δ_ji/scale_i)²) / ê;
    ``delta`` (strikes, indicators)."""
    z = np.asarray(delta, float) / np.asarray(scales, float)
    parts = np.sqrt((z ** 2).sum(axis=0)) / e_hat
    return float(np.sqrt((parts ** 2).sum())), parts


def cap_value(strikes: int, n_indicators: int, e_hat: float) -> float:
    """A capped copy's norm: every indicator off by its full scale at every strike, √(indicators · strikes) / ê."""
    return math.sqrt(n_indicators * strikes) / e_hat


def half_peak_strides(roll_delta: np.ndarray) -> int:
    """Strides (from the disturbance, 1-based) until the roll envelope — per stride the larger |Δroll| of its two
    strikes — first falls below half its peak after the peak; strides + 1 when it never does (or has no peak)."""
    d = np.abs(np.asarray(roll_delta, float))
    n = len(d) // 2
    env = d[: 2 * n].reshape(n, 2).max(axis=1)
    if n == 0 or not np.isfinite(env).all() or env.max() <= 0:
        return n + 1
    peak = int(np.argmax(env))
    below = np.flatnonzero(env[peak + 1:] < env[peak] / 2)
    return int(peak + 1 + below[0] + 1) if below.size else n + 1


def rms(x) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean(x ** 2))) if x.size else math.nan


def combine(norms: dict[str, list[float]]) -> float:
    """The headline: √((GSN_floor² + GSN_push²) / 2), each GSN the RMS of its copies' norms."""
    return float(math.sqrt(np.mean([rms(norms[k]) ** 2 for k in KINDS])))


# ------------------------------------------------------------------------------ geometry
class FootKinematics:
    """Ankle and sole-sphere positions of qpos rows, replayed on the rollout's model (``mj_kinematics``)."""

    def __init__(self, walker):
        import mujoco

        from armswing.sim import model as model_mod

        self.m, self.index = walker.model, walker.core.index
        self.d = mujoco.MjData(self.m)
        self.r = model_mod.FOOT_SPHERE_RADIUS_M
        self._kin = mujoco.mj_kinematics

    def __call__(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rows, 2, 3) ankle (foot body) positions and (rows, 2, spheres, 3) sole-sphere centres [right, left]."""
        qpos = np.atleast_2d(qpos)
        ankles = np.empty((len(qpos), 2, 3))
        spheres = np.empty((len(qpos), 2, len(self.index.foot_geom_ids[0]), 3))
        for k, q in enumerate(qpos):
            self.d.qpos[:] = q
            self._kin(self.m, self.d)
            for side in (0, 1):
                ankles[k, side] = self.d.xpos[self.index.foot_body_ids[side]]
                spheres[k, side] = self.d.geom_xpos[self.index.foot_geom_ids[side]]
        return ankles, spheres


def edge_between(stance_spheres: np.ndarray, landing_spheres: np.ndarray, radius: float) -> tuple[float, float]:
    """(edge y, gap): midway between the stance foot's front (max sphere y + r) and the landing foot's back
    (min sphere y − r); the gap is back − front (m)."""
    front = float(np.max(stance_spheres[:, 1]) + radius)
    back = float(np.min(landing_spheres[:, 1]) - radius)
    return (front + back) / 2.0, back - front


# ------------------------------------------------------------------------------ the measure
def _strikes_of(rec: dict, member: int, debounce: int, limit: int | None = None):
    contact = rec["contact"][:limit, member]
    return merged_strikes(contact, debounce)


def _indicators(rec: dict, member: int, samples, feet, kin: FootKinematics, dt: float) -> np.ndarray:
    ankles, _ = kin(rec["qpos"][samples, member]) if len(samples) else (np.zeros((0, 2, 3)), None)
    return strike_indicators(samples, feet, ankles[:, :, 1], rec["euler"][samples, member, 1], dt)


def _fail_sample(rec: dict, member: int) -> int:
    """First sample at which ``member`` failed (a termination other than track_end), else a huge number."""
    f = np.flatnonzero(rec["failed"][:, member])
    return int(f[0]) if f.size else 1 << 60


def sensitivity(policy, mode: str, seed: int, config: dict, log=print) -> pd.DataFrame:
    st, sc = config["stability"], config["stability"]["sensitivity"]
    dt = float(config["env"]["control_dt_s"])
    debounce = debounce_samples(config["metrics"]["contact_debounce_s"], dt)
    n_strikes, starts = 2 * int(sc["horizon_strides"]), int(sc["starts"])
    leg = leg_length_m()
    e_hat = {"floor_step": float(sc["floor_step_m"]) / leg}
    # the pilot: the push twin alone, until it shows the strikes every copy needs
    max_steps = int(round(float(sc["max_s"]) / dt))
    pilot = BatchRollout(policy, mode, config, 1, "step", max_steps, rowwise=True)
    mass = float(pilot.walker.model.body_subtreemass[pilot.walker.core.index.torso_body_id])
    e_hat["lateral_push"] = float(sc["lateral_impulse_ns"]) / (mass * math.sqrt(GRAVITY_MPS2 * leg))
    caps = {k: cap_value(n_strikes, len(INDICATORS), e_hat[k]) for k in KINDS}
    y0 = float(pilot.walker.core.index.initial_qpos[1])
    far = y0 + FAR_EDGE_AHEAD_M
    settle = int(round(float(st["settle_s"]) / dt))
    need = starts + n_strikes + 1  # strikes from the first start on (+1: debouncing at the series' end)
    prec = Recorder(pilot.walker)

    def pilot_done(k, failed, infos):
        if failed.any():
            return True
        if k % 40 == 0:
            samples, _ = merged_strikes(np.array(prec.rows["contact"])[:, 0], debounce)
            return int((samples >= settle).sum()) >= need
        return False

    pilot.run(max_steps, lambda k: pilot.walker.place_step([0], far, 0.0) if k == 0 else None, pilot_done, prec)
    p = prec.arrays()
    samples, feet = _strikes_of(p, 0, debounce)
    first = int(np.searchsorted(samples, settle))
    ok_pilot = not p["failed"][:, 0].any() and len(samples) - first >= need
    base = {"mode": mode, "seed": seed, "n_copies": 2 * starts, "cap_floor_step": caps["floor_step"],
            "cap_lateral_push": caps["lateral_push"]}
    if not ok_pilot:
        status = "fails_undisturbed" if p["failed"][:, 0].any() else "no_steady_gait"
        log(f"sensitivity {mode} seed {seed}: {status} (pilot: {len(samples) - first} strikes after settle_s)")
        return _capped_row(base, status, caps, n_strikes)
    kin = FootKinematics(pilot.walker)
    ks = [first + j for j in range(starts)]
    _, spheres = kin(p["qpos"][samples[[k + 1 for k in ks]], 0])
    edges, gaps = [], []
    for j, k in enumerate(ks):
        stance, landing = feet[k], feet[k + 1]
        e, g = edge_between(spheres[j, stance], spheres[j, landing], kin.r)
        edges.append(e)
        gaps.append(g)
    end = int(samples[ks[-1] + n_strikes]) + int(round(float(sc["margin_s"]) / dt)) + 1
    # members: per start a floor twin, step down, step up; then the push twin and per start +x, −x
    h = float(sc["floor_step_m"])
    floor = [(j, sign) for j in range(starts) for sign in (0.0, -1.0, 1.0)]
    push_twin = len(floor)
    pushes = [(j, sign) for j in range(starts) for sign in (1.0, -1.0)]
    n = len(floor) + 1 + len(pushes)
    batch = BatchRollout(policy, mode, config, n, "step", end, rowwise=True)  # clones equal until disturbed
    rec = Recorder(batch.walker)
    push_at = {int(samples[k]) + 1: [] for k in ks}
    for m, (j, sign) in enumerate(pushes):
        push_at[int(samples[ks[j]]) + 1].append((push_twin + 1 + m, sign))
    imp = float(sc["lateral_impulse_ns"])

    def before(k: int) -> None:
        if k == 0:
            ys = [edges[j] for j, _ in floor] + [far] * (1 + len(pushes))
            hs = [sign * h for _, sign in floor] + [0.0] * (1 + len(pushes))
            batch.walker.place_step(np.arange(n), np.array(ys), np.array(hs))
        for member, sign in push_at.get(k, []):
            batch.walker.push([member], np.array([[sign * imp, 0.0, 0.0]]))

    batch.run(end, before, None, rec)
    r = rec.arrays()
    strikes = {m: _strikes_of(r, m, debounce) for m in range(n)}
    ind = {m: _indicators(r, m, *strikes[m], kin, dt) for m in range(n)}
    if not np.array_equal(strikes[push_twin][0][: ks[-1] + 2], samples[: ks[-1] + 2]):
        log(f"sensitivity {mode} seed {seed}: warning: the push twin's strikes differ from the pilot's")
    norms = {k: [] for k in KINDS}
    parts = {k: [] for k in KINDS}
    halves = {k: [] for k in KINDS}
    hw = []
    capped = {k: 0 for k in KINDS}
    twin_ok = True

    def response(member: int, twin: int, k: int, kind: str) -> None:
        nonlocal twin_ok
        sm, fm = strikes[member]
        stw, ftw = strikes[twin]
        window = slice(k + 1, k + 1 + n_strikes)
        last_twin = stw[k + n_strikes] if len(stw) > k + n_strikes else None
        if last_twin is None or _fail_sample(r, twin) <= last_twin:
            twin_ok = False
            verdict = "twin"
        elif len(sm) <= k + n_strikes or _fail_sample(r, member) <= sm[k + n_strikes]:
            verdict = "fell or stopped"
        elif not np.array_equal(fm[window], ftw[window]):
            verdict = "foot order"
        else:
            verdict = ""
        if not verdict:
            twin_ind = ind[twin][window]
            scales = np.array([np.median(twin_ind[:, 0]), np.median(twin_ind[:, 1]), float(config["env"]["max_tilt_rad"])])
            verdict = "" if (scales > 0).all() else "twin"
            twin_ok &= bool(verdict == "")
        if verdict:
            norms[kind].append(caps[kind])
            capped[kind] += 1
            parts[kind].append(np.full(3, caps[kind] / math.sqrt(3)))
            halves[kind].append(n_strikes // 2 + 1)
            if kind == "floor_step":
                hw.append(cap_value(n_strikes, 2, e_hat[kind]))
            log(f"sensitivity {mode} seed {seed}: {kind} copy {member} (start {k}): capped ({verdict})")
            return
        delta = ind[member][window] - twin_ind
        total, part = copy_norms(delta, scales, e_hat[kind])
        norms[kind].append(total)
        parts[kind].append(part)
        halves[kind].append(half_peak_strides(delta[:, 2]))
        if kind == "floor_step":
            hw.append(copy_norms(delta[:, :2], scales[:2], e_hat[kind])[0])

    for m, (j, sign) in enumerate(floor):
        if sign:
            response(m, m - (1 if sign < 0 else 2), ks[j], "floor_step")
    for m, (j, _) in enumerate(pushes):
        response(push_twin + 1 + m, push_twin, ks[j], "lateral_push")
    if not twin_ok:
        log(f"sensitivity {mode} seed {seed}: a twin failed; every copy capped")
        return _capped_row(base, "fails_undisturbed", caps, n_strikes)
    tw = ind[push_twin][ks[0] + 1: ks[0] + 1 + n_strikes]
    row = {**base, "status": "ok", "gait_sensitivity": combine(norms), "gsn_hw": rms(hw),
           **{f"gsn_{k}": rms(norms[k]) for k in KINDS},
           **{f"{k}_{name}": rms(np.array(parts[k])[:, c]) for k in KINDS for c, name in enumerate(INDICATORS)},
           **{f"roll_half_peak_strides_{k}": float(np.median(halves[k])) for k in KINDS},
           **{f"n_capped_{k}": capped[k] for k in KINDS},
           "nominal_step_time_s": float(np.median(tw[:, 0])), "nominal_step_length_m": float(np.median(tw[:, 1])),
           "floor_edge_gap_min_m": float(min(gaps))}
    log(f"sensitivity {mode} seed {seed}: gait_sensitivity {row['gait_sensitivity']:.4g} (floor {row['gsn_floor_step']:.4g},"
        f" push {row['gsn_lateral_push']:.4g}, GSN proper {row['gsn_hw']:.4g}); roll half-peak strides floor "
        f"{row['roll_half_peak_strides_floor_step']:g}, push {row['roll_half_peak_strides_lateral_push']:g}")
    return pd.DataFrame([row])


def _capped_row(base: dict, status: str, caps: dict[str, float], n_strikes: int) -> pd.DataFrame:
    e_floor = caps["floor_step"] / math.sqrt(3 * n_strikes)  # 1 / ê of the floor step
    row = {**base, "status": status, "gait_sensitivity": combine({k: [caps[k]] for k in KINDS}),
           "gsn_hw": math.sqrt(2 * n_strikes) * e_floor,
           **{f"gsn_{k}": caps[k] for k in KINDS},
           **{f"{k}_{name}": caps[k] / math.sqrt(3) for k in KINDS for name in INDICATORS},
           **{f"roll_half_peak_strides_{k}": float(n_strikes // 2 + 1) for k in KINDS},
           **{f"n_capped_{k}": int(base["n_copies"]) for k in KINDS},
           "nominal_step_time_s": math.nan, "nominal_step_length_m": math.nan, "floor_edge_gap_min_m": math.nan}
    return pd.DataFrame([row])


#: rows of the Stability table (analysis.stats.STABILITY_MEASURES): name, file, column, direction filter, unit
STABILITY_ROWS: tuple[tuple[str, str, str, str | None, str], ...] = (
    ("gait_sensitivity", "sensitivity", "gait_sensitivity", None, "– (lower = better)"),
    ("gsn_floor_step", "sensitivity", "gsn_floor_step", None, "–"),
    ("gsn_lateral_push", "sensitivity", "gsn_lateral_push", None, "–"),
    ("gsn_hw", "sensitivity", "gsn_hw", None, "– (H&W: floor, step time + length)"),
    ("roll_half_peak_strides_floor", "sensitivity", "roll_half_peak_strides_floor_step", None, "strides"),
    ("roll_half_peak_strides_push", "sensitivity", "roll_half_peak_strides_lateral_push", None, "strides"),
)
