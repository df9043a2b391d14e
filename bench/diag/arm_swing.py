"""Why the optimiser gives up the anti-normal arm term (issue 25): what an arm swing earns and costs
under the paper's reward, measured on trained policies, and a controlled experiment without training.

Part 1, per policy (one deterministic flat rollout of ``--horizon-s`` from reset seed = the policy's
seed, as walk-check does; means over the steady-state window, ``metrics.steady_state_skip_s``):
- the per-step weighted terms w·r (Eq 3.6), forward against w_a1·r_a1 and w_a2·r_a2;
- the shoulders' share of the signed power P = Σ τθ̇ and of Σ|τθ̇|;
- the shoulders' damping: the set-point part −B·θ̇² of the actuator power (inside P: with signed power
  and w_p < 0 it is *rewarded*) and the passive joint damping B_p·θ̇² (outside P: the actuator pays it);
- the stride frequency (right heel strikes), the shoulder range of motion and the arm–leg phase
  correlations (``armswing.modes.arm_leg_phase_correlation``, the mode's definition);
- the vertical free moment |T_free| (RMS) and its fraction of what the feet's friction can hold,
  μ·F_z·r̄ with r̄ = 0.187 m the mean distance of a foot's 6 spheres from their centroid.

Part 2: analytic damping cost of θ = A sin ωt at the measured stride frequency: mean B·A²ω²/2 per
shoulder, for B_p = ``model.SHOULDER_DAMPING_NMS_PER_RAD`` and the set-point B, and its weighted size.

Part 3 (``--override``): the policy drives the legs; each shoulder's set-point is replaced by a swing
of ±A rad about 0 (hanging) locked to one hip's forward swing: θ0 = A·clip((−θh − m_h)/â_h, −1, 1) of
the last step, m_h and â_h = √2·std the hip's mean and amplitude over the policy's own rollout's
window; the same-side hip (ipsilateral, in phase) or the opposite hip (contralateral, counter-phase);
``held``: θ0 = 0. The same swings are also added to the policy's own shoulder set-point (its arm
posture; ``none`` = the policy alone); set-points reach the shoulder's whole range (−30…90°). Each condition reports the same quantities, both modes' r_a1, and whether the
robot still walks (no fall in ``--horizon-s``).

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/arm_swing.py --config config.yaml \
        --train-dir paper/results/train --modes normal,anti_normal,fixed --seeds 4,1 [--override]
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from _policies import policy_parser, trained_policies

import armswing  # noqa: F401  (registers the env)
from armswing.gait import debounce_samples, heel_strikes
from armswing.modes import arm_leg_phase_correlation, arm_mode
from armswing.sim import model as model_mod
from armswing.sim.reward import TERM_NAMES, arm_antiphase

#: mean distance (m) of a foot's contact spheres from their centroid in the ground plane
FOOT_LEVER_M = float(np.mean(np.hypot(*(np.array([p[:2] for p in model_mod.FOOT_SPHERES_M])
                                          - np.mean([p[:2] for p in model_mod.FOOT_SPHERES_M], axis=0)).T)))


def rollout(policy, mode: str, seed: int, config: dict, horizon_s: float, override: str | None = None,
            amplitude_rad: float = 0.5, hip_stats: dict | None = None, base: str = "zero") -> dict:
    """One flat rollout; returns per-step arrays (steady-state window only) and the episode facts."""
    env_cfg = config["env"]
    dt = float(env_cfg["control_dt_s"])
    steps = int(round(horizon_s / dt))
    env = gym.make("armswing/Walker-v0", arm_mode=mode, terrain="flat", terrain_seed=0, max_episode_steps=steps,
                   **env_cfg)
    core = env.unwrapped.core
    if override is not None:  # the override's set-points reach the shoulder's whole range (MuJoCo clamps to it)
        core._ctrl_scale = core._ctrl_scale.copy()
        core._ctrl_scale[6:8] *= 2.0
    joints = list(env.unwrapped.joint_names)
    obs, _ = env.reset(seed=seed)
    policy.reset()
    rec: dict[str, list] = {k: [] for k in (*TERM_NAMES, "q", "qd", "p", "tfree", "fz", "contact", "y")}
    fell, n = False, 0
    for _ in range(steps):
        a = np.asarray(policy.act(obs), dtype=np.float64).copy()
        if override is not None:  # the policy's own shoulder set-points, through the doubled scale
            own = core._ctrl_offset[6:8] + core._ctrl_scale[6:8] / 2.0 * np.clip(a[6:8], -1.0, 1.0)
            a[6:8] = (own - core._ctrl_offset[6:8]) / core._ctrl_scale[6:8]
        if override is not None and override != "none" and n > 0:
            q = rec["q"][-1]
            partner = {"held": None, "ipsilateral": (0, 3), "contralateral": (3, 0)}[override]
            for i, h in zip((6, 7), partner or (None, None), strict=True):
                swing = 0.0 if h is None else amplitude_rad * float(
                    np.clip((-q[h] - hip_stats[h][0]) / hip_stats[h][1], -1.0, 1.0))
                centre = 0.0 if base == "zero" else own[i - 6]
                a[i] = (centre + swing - core._ctrl_offset[i]) / core._ctrl_scale[i]
        obs, _, terminated, truncated, info = env.step(a)
        n += 1
        for k in TERM_NAMES:
            rec[k].append(float(info[k]))
        rec["q"].append(np.asarray(info["joint_angle_rad"], float))
        rec["qd"].append(np.asarray(info["joint_velocity_radps"], float))
        rec["p"].append(np.asarray(info["joint_power_w"], float))
        rec["tfree"].append(float(info["free_moment_nm"]))
        rec["fz"].append(float(np.sum(info["foot_force_n"])))
        rec["contact"].append(np.asarray(info["foot_contact"], bool))
        rec["y"].append(float(info["torso_pos_m"][1]))
        if terminated or truncated:
            fell = bool(info.get("fell", False)) or (terminated and info.get("termination_reason") != "track_end")
            break
    env.close()
    arr = {k: np.array(v) for k, v in rec.items()}
    skip = int(round(float(config["metrics"]["steady_state_skip_s"]) / dt))
    w = slice(skip, None) if n > skip + 40 else slice(0, None)
    k = debounce_samples(config["metrics"]["contact_debounce_s"], dt)
    strikes = heel_strikes(arr["contact"][:, 0], k)
    strikes = strikes[strikes >= (w.start or 0)]
    window_s = (n - (w.start or 0)) * dt
    return {"joints": joints, "n": n, "duration_s": n * dt, "fell": fell, "dt": dt, "w": w,
            "distance_m": float(arr["y"][-1] - arr["y"][0]), "stride_hz": len(strikes) / window_s, **arr}


def summarise(r: dict, mode: str, env_cfg: dict) -> dict:
    """Per-step means over the window of everything the record reports."""
    w, col = r["w"], {j: i for i, j in enumerate(r["joints"])}
    out = {k.removeprefix("reward_"): float(np.mean(r[k][w])) for k in TERM_NAMES}
    p = r["p"][w]
    sh = [col[j] for j in ("right_shoulder", "left_shoulder") if j in col]
    out["P_W"] = float(p.sum(1).mean())
    out["P_shoulders_W"] = float(p[:, sh].sum(1).mean()) if sh else 0.0
    out["absP_W"] = float(np.abs(p).sum(1).mean())
    out["absP_shoulders_W"] = float(np.abs(p[:, sh]).sum(1).mean()) if sh else 0.0
    qd = r["qd"][w]
    b_set = float(env_cfg["setpoint_damping_nms_per_rad"])
    out["setpoint_damping_W"] = float(-(b_set * qd[:, sh] ** 2).sum(1).mean()) if sh else 0.0
    b_p = float(env_cfg["shoulder_damping_nms_per_rad"])
    out["passive_damping_W"] = float((b_p * qd[:, sh] ** 2).sum(1).mean()) if sh else 0.0
    out["tfree_rms_Nm"] = float(np.sqrt(np.mean(r["tfree"][w] ** 2)))
    limit = model_mod.FRICTION * np.maximum(r["fz"][w], 1.0) * FOOT_LEVER_M
    out["tfree_friction_p95"] = float(np.percentile(np.abs(r["tfree"][w]) / limit, 95))
    q = r["q"][w]
    if sh:
        out["rom_R_rad"], out["rom_L_rad"] = (float(np.ptp(q[:, i])) for i in sh)
        out["rom_hipR_rad"] = float(np.ptp(q[:, col["right_hip"]]))
        phases = {ph: arm_leg_phase_correlation(q, r["joints"], ph) for ph in ("contralateral", "ipsilateral")}
        out["corr_contra_R"], out["corr_contra_L"] = phases["contralateral"]
        out["corr_ipsi_R"], out["corr_ipsi_L"] = phases["ipsilateral"]
        for name in ("normal", "anti_normal"):  # both modes' w_a1·r_a1 on the same motion
            s = arm_mode(name).hip_sign
            out[f"a1_as_{name}"] = float(env_cfg["arm_antiphase_weight"] * np.mean(
                arm_antiphase(q[:, 6], q[:, 7], q[:, 0], q[:, 3], s)))
        # the held-posture part of this mode's mean w_a1·r_a1: the product of the means (the rest is the swing's covariance)
        m = q.mean(0)
        s = arm_mode(mode).hip_sign
        out["a1_posture"] = float(env_cfg["arm_antiphase_weight"] * arm_antiphase(m[6], m[7], m[0], m[3], s))
        out["a2_posture"] = float(env_cfg["arm_symmetry_weight"] * (m[6] + m[7]) ** 2)
        # what a ±0.5 rad shoulder swing exactly in the mode's phase with these hips would add to w_a1·r_a1:
        # mean of A sin · â sin = A·â/2 per arm, â = √2·std of the paired hip
        amp = np.sqrt(2) * q[:, [0, 3]].std(0)
        out["a1_ideal_swing"] = float(env_cfg["arm_antiphase_weight"] * 0.5 * amp.sum() / 2)
        out["hip_amp_R"], out["hip_amp_L"] = (float(x) for x in amp)
    return out


def _line(label: str, r: dict, s: dict) -> str:
    terms = " ".join(f"{k} {s[k]:+.4f}" for k in ("duration", "forward", "lateral", "vertical", "power",
                                                  "arm_antiphase", "arm_symmetry"))
    lines = [f"{label}: {r['n']} steps, {'fell' if r['fell'] else 'no fall'}, {r['distance_m']:.1f} m, "
             f"stride {r['stride_hz']:.2f} Hz | per-step w·r: {terms}"]
    lines.append(f"    P {s['P_W']:+.1f} W (shoulders {s['P_shoulders_W']:+.1f}); |P| {s['absP_W']:.1f} W "
                 f"(shoulders {s['absP_shoulders_W']:.1f}, {100 * s['absP_shoulders_W'] / s['absP_W']:.1f} %); "
                 f"shoulder set-point damping −Bθ̇² {s['setpoint_damping_W']:+.2f} W (w_p· = "
                 f"{-0.0005 * s['setpoint_damping_W']:+.5f}/step), passive B_pθ̇² {s['passive_damping_W']:.2f} W")
    lines.append(f"    free moment RMS {s['tfree_rms_Nm']:.2f} N·m, p95 |T|/(μF_z r̄) {s['tfree_friction_p95']:.3f}")
    if "rom_R_rad" in s:
        lines.append(f"    shoulder ROM R {s['rom_R_rad']:.3f} L {s['rom_L_rad']:.3f} rad (right hip {s['rom_hipR_rad']:.3f}); "
                     f"corr contra R {s['corr_contra_R']:+.2f} L {s['corr_contra_L']:+.2f}, "
                     f"ipsi R {s['corr_ipsi_R']:+.2f} L {s['corr_ipsi_L']:+.2f}; w_a1·r_a1 as normal "
                     f"{s['a1_as_normal']:+.4f}, as anti_normal {s['a1_as_anti_normal']:+.4f}; of this mode's w_a1·r_a1 "
                     f"the mean posture gives {s['a1_posture']:+.4f}, of w_a2·r_a2 {s['a2_posture']:+.4f}; hip amplitudes "
                     f"R {s['hip_amp_R']:.3f} L {s['hip_amp_L']:.3f} rad: an ideal ±0.5 rad swing in phase adds "
                     f"{s['a1_ideal_swing']:+.4f}/step")
    return "\n".join(lines)


def analytic(stride_hz: float, env_cfg: dict, amplitude_rad: float = 0.5) -> str:
    """Mean damping power B·A²ω²/2 of θ = A sin ωt per shoulder, and its weighted size per step: the
    passive damping is outside P (the actuator must supply it, a cost); the set-point damping is inside P
    as −Bθ̇² (negative power × negative w_p = a reward), which the set-point spring's power repays."""
    omega = 2 * math.pi * stride_hz
    w_p = float(env_cfg["power_penalty_weight"])
    b_p = float(env_cfg["shoulder_damping_nms_per_rad"])
    passive = b_p * omega ** 2 * amplitude_rad ** 2 / 2
    low = 1.0 * omega ** 2 * amplitude_rad ** 2 / 2  # the lever's low end (env.shoulder_damping_nms_per_rad 1)
    b_set = float(env_cfg["setpoint_damping_nms_per_rad"])
    setpoint = b_set * omega ** 2 * amplitude_rad ** 2 / 2
    return (f"analytic, A = {amplitude_rad} rad at {stride_hz:.2f} Hz (ω {omega:.2f} rad/s): passive B_p = "
            f"{b_p:g}: {passive:.2f} W per shoulder, both {2 * passive:.2f} W, "
            f"w_p·P = {w_p * 2 * passive:+.4f}/step if the actuator pays it (B_p = 1: {w_p * 2 * low:+.4f}); set-point B = {b_set:g}: {setpoint:.2f} W "
            f"per shoulder, both {2 * setpoint:.2f} W, inside signed P as −Bθ̇²: w_p·P = {-w_p * 2 * setpoint:+.4f}/step "
            f"(rewarded), repaid by the spring's power")


def main(argv: list[str] | None = None) -> int:
    parser = policy_parser(__doc__)
    parser.add_argument("--horizon-s", type=float, default=20.0)
    parser.add_argument("--override", action="store_true", help="part 3: the hip-locked shoulder swings")
    parser.add_argument("--amplitude-rad", type=float, default=0.5)
    parser.add_argument("--stride-hz", type=float, default=1.33,
                        help="the analytic costs' stride frequency where the rollout has no window strides")
    args = parser.parse_args(argv)
    config, policies = trained_policies(args)
    print(f"feet: μ {model_mod.FRICTION}, r̄ {FOOT_LEVER_M:.3f} m")
    for mode, seed, policy in policies:
        r = rollout(policy, mode, seed, config, args.horizon_s)
        s = summarise(r, mode, config["env"])
        print(_line(f"{mode} seed {seed} policy", r, s))
        if not arm_mode(mode).shoulders_actuated:
            continue
        stride_hz = r["stride_hz"] if r["stride_hz"] > 0 else args.stride_hz
        print("    " + analytic(stride_hz, config["env"], args.amplitude_rad))
        if args.override:
            qw = r["q"][r["w"]]
            hip_stats = {h: (float(np.mean(-qw[:, h])), float(np.sqrt(2) * np.std(qw[:, h]))) for h in (0, 3)}
            for base, cond in (("zero", "held"), ("zero", "ipsilateral"), ("zero", "contralateral"),
                               ("policy", "none"), ("policy", "ipsilateral"), ("policy", "contralateral")):
                ro = rollout(policy, mode, seed, config, args.horizon_s, cond, args.amplitude_rad, hip_stats, base)
                label = {"zero": "about 0", "policy": "about the policy's set-point"}[base]
                print(_line(f"  {mode} seed {seed} legs, shoulder set-points {cond} {label}", ro,
                            summarise(ro, mode, config["env"])))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
