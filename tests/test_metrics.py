"""Gait metrics on synthetic trajectories with answers worked out by hand."""

import numpy as np
import pandas as pd
import pytest

from armswing.analysis import metrics
from armswing.analysis.schema import JOINTS, eval_schema, read_parquet, validate_frame, write_parquet
from armswing.analysis.synthetic import make_rollout

DT = 0.025
MASS = 42.5
Z0 = 1.5


def constant_frame(horizon_s=10.0, v=1.6, tau=10.0, qd=2.0):
    """Constant speed 1.6 m/s; every joint |τ| = 10 N·m, |θ̇| = 2 rad/s (signs alternate so only the
    absolute value gives the answer); right foot lands every 1.0 s, left every 1.0 s half a period later."""
    n = int(round(horizon_s / DT))
    k = np.arange(n) + 1
    t = k * DT
    sign = np.where(k % 2 == 0, 1.0, -1.0)
    cols = {"t_s": t, "x_m": 0.1 * sign, "y_m": v * t, "z_m": np.full(n, Z0 - 0.05),
            "vx_mps": 0.2 * sign, "vy_mps": np.full(n, v), "vz_mps": np.zeros(n),
            "roll_rad": np.zeros(n), "pitch_rad": np.zeros(n), "yaw_rad": np.zeros(n)}
    for i, j in enumerate(JOINTS):
        s = sign if i % 2 else -sign
        cols[f"q_{j}_rad"] = np.zeros(n)
        cols[f"qd_{j}_radps"] = qd * s
        cols[f"tau_{j}_nm"] = np.full(n, tau) * (1 if i < 4 else -1)
        cols[f"power_{j}_w"] = cols[f"tau_{j}_nm"] * cols[f"qd_{j}_radps"]
    right = (k % 40) < 20
    cols.update(contact_right=right, contact_left=~right, force_right_n=np.zeros(n), force_left_n=np.zeros(n),
                free_moment_nm=3.0 * sign, angmom_z=np.linspace(0.0, 1.0, n))
    for r in ("reward_duration", "reward_forward", "reward_lateral", "reward_vertical", "reward_power",
              "reward_arm_antiphase", "reward_arm_symmetry"):
        cols[r] = np.zeros(n)
    cols["reward"] = np.ones(n)
    cols["fell"] = np.zeros(n, dtype=bool)
    meta = {"mode": "normal", "seed": 0, "terrain": "flat", "terrain_seed": -1, "horizon_steps": n,
            "control_dt_s": DT, "total_mass_kg": MASS, "initial_z_m": Z0, "joints": list(JOINTS)}
    return pd.DataFrame(cols), meta


def test_heel_strikes_are_rising_edges():
    contact = np.array([1, 1, 0, 0, 1, 1, 1, 0, 1, 0], dtype=bool)
    assert metrics.heel_strikes(contact).tolist() == [4, 8]
    assert metrics.heel_strikes(np.ones(5, bool)).tolist() == []
    assert metrics.heel_strikes(np.array([0, 1], bool)).tolist() == [1]


def test_debounce_fills_short_gaps_then_drops_short_contacts():
    # stance with a 1-sample dropout, swing with a 1-sample toe scuff, then a 3-sample gap (a real swing)
    contact = np.array([1, 1, 1, 0, 1, 1, 0, 0, 1, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1], dtype=bool)
    clean = metrics.debounce_contact(contact, 2)
    # the 1-gap at 3 and the 2-gap at 6..7 are filled (contact on both sides); the 2-gap at 9..10 too;
    # so 0..13 is one stance; the 3-gap at 14..16 stays
    assert clean.astype(int).tolist() == [1] * 14 + [0, 0, 0] + [1, 1, 1]
    assert metrics.heel_strikes(contact).tolist() == [4, 8, 11, 17]
    assert metrics.heel_strikes(contact, 2).tolist() == [17]
    scuff = np.array([0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1], dtype=bool)  # a 1-sample blip in swing
    assert metrics.debounce_contact(scuff, 2).astype(int).tolist() == [0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1]
    assert metrics.heel_strikes(scuff, 2).tolist() == [7]
    assert metrics.debounce_contact(contact, 0).tolist() == contact.tolist()
    edge = np.array([0, 1, 1, 1], dtype=bool)  # a gap at the start has no contact before it: kept
    assert metrics.debounce_contact(edge, 2).tolist() == edge.tolist()


def test_constant_speed_known_torques_give_exact_metrics():
    df, meta = constant_frame()
    m = metrics.rollout_metrics(df, meta, skip_s=2.0)
    # window t = 2.0 … 10.0 s
    assert m["window_s"] == pytest.approx(8.0)
    assert m["V_y"] == pytest.approx(1.6)
    assert m["abs_V_x"] == pytest.approx(0.2)
    assert m["abs_X"] == pytest.approx(0.1)
    assert m["dz"] == pytest.approx(-0.05)
    assert m["abs_P"] == pytest.approx(8 * 10 * 2)          # Σ_j |τ_j ω_j| = 160 W
    assert m["abs_tau"] == pytest.approx(80.0)
    assert m["abs_P_per_V_y"] == pytest.approx(100.0)
    assert m["abs_tau_per_V_y"] == pytest.approx(50.0)
    # E = 160 W · 8 s = 1280 J over Δy = 12.8 m
    assert m["W_dist"] == pytest.approx(100.0)
    assert m["CoT"] == pytest.approx(1280.0 / (MASS * 9.81 * 12.8))
    # right strikes at 2, 3, … 10 s, left at 2.5 … 9.5 s: 17 strikes, 16 steps of 0.5 s
    assert m["step_count"] == 17
    assert m["W_step"] == pytest.approx(160.0 * 0.5)
    assert m["cadence"] == pytest.approx(120.0)
    assert m["stride_length"] == pytest.approx(1.6)
    assert m["free_moment_peak"] == pytest.approx(3.0)
    assert m["free_moment_rms"] == pytest.approx(3.0)
    t = df["t_s"].to_numpy()
    ramp = np.linspace(0, 1, len(t))[t >= 2.0 - 1e-9]
    assert m["angmom_z_range"] == pytest.approx(ramp[-1] - ramp[0])
    assert m["episode_return"] == pytest.approx(400.0)
    assert m["fell"] is False


def test_gait_cycle_of_constant_gait():
    df, meta = constant_frame()
    cyc = metrics.gait_cycle_series(df, meta, skip_s=2.0, n_points=101)
    assert len(cyc) == 101
    assert cyc["cycle_pct"].iloc[[0, 50, 100]].tolist() == [0.0, 50.0, 100.0]
    assert (cyc["n_strides"] == 8).all()                  # right strikes 2, 3, …, 10 s
    np.testing.assert_allclose(cyc["V_y"], 1.6)
    np.testing.assert_allclose(cyc["abs_P"], 160.0)
    np.testing.assert_allclose(cyc["dz"], -0.05)


def test_phase_portrait_samples_cover_strides():
    df, meta = constant_frame()
    pp = metrics.phase_portrait_samples(df, meta, skip_s=2.0)
    assert set(pp["joint"]) == set(JOINTS)
    assert len(pp) == 8 * 40 * len(JOINTS)               # 8 strides of 40 steps, 8 joints
    thinned = metrics.thin_samples(pp, 100, ["joint"])
    assert thinned.groupby("joint").size().max() == 100


def test_fall_before_window_gives_nan_not_crash():
    df, meta = make_rollout("fixed", 0, fall_at_s=1.0, jitter=0.0)
    m = metrics.rollout_metrics(df, meta, skip_s=2.0)
    assert m["fell"] is True and np.isnan(m["V_y"]) and m["window_s"] == 0.0
    assert metrics.gait_cycle_series(df, meta, 2.0, 11).empty


def test_synthetic_rollout_known_speed_and_schema(tmp_path):
    df, meta = make_rollout("anti_normal", 3, speed_mps=1.25, jitter=0.0)
    p = write_parquet(df, tmp_path / "r.parquet", eval_schema("anti_normal"), meta)
    back, meta2 = read_parquet(p)
    assert meta2["mode"] == "anti_normal" and meta2["joints"][-1] == "left_shoulder"
    m = metrics.rollout_metrics(back, meta2, 2.0)
    assert m["V_y"] == pytest.approx(1.25)
    assert m["stride_length"] == pytest.approx(1.25)     # stride period 1 s


def test_schema_rejects_missing_and_mistyped_columns():
    df, _ = make_rollout("fixed", 0, jitter=0.0)
    assert "q_right_shoulder_rad" not in df              # fixed mode has no shoulder columns
    with pytest.raises(ValueError, match="missing columns.*y_m"):
        validate_frame(df.drop(columns=["y_m"]), eval_schema("fixed"))
    with pytest.raises(ValueError, match="wrong dtypes.*contact_right"):
        validate_frame(df.assign(contact_right="yes"), eval_schema("fixed"))
    with pytest.raises(ValueError, match="arm_mode"):
        eval_schema("sideways")


def test_cost_of_transport_formula():
    assert metrics.cost_of_transport(981.0, 10.0, 10.0, g=9.81) == pytest.approx(1.0)
    assert np.isnan(metrics.cost_of_transport(1.0, 10.0, 0.0))


def _swing_frame(mode="anti_normal"):
    """4 s of a gait: hips ±0.4 rad, right shoulder 0.2 + 0.5 sin (in phase with the right hip's forward
    swing, −θRh), left shoulder −0.5 sin a quarter period late; reward terms chosen by hand."""
    df, meta = constant_frame(horizon_s=4.0)
    t = df["t_s"].to_numpy()
    ph = 2.0 * np.pi * t  # 1 Hz
    df["q_right_hip_rad"], df["q_left_hip_rad"] = -0.4 * np.sin(ph), 0.4 * np.sin(ph)
    df["q_right_shoulder_rad"] = 0.2 + 0.5 * np.sin(ph)
    df["q_left_shoulder_rad"] = -0.5 * np.sin(ph - np.pi / 2)
    n = len(df)
    df["reward_forward"] = np.linspace(0.0, 4.0, n)         # w_f = 2: r_f = v_y from 0 to 2 m/s
    df["reward_power"] = -0.0005 * np.linspace(-100.0, 300.0, n)  # w_p = −0.0005: P from −100 to 300 W
    df["reward_duration"] = np.full(n, 0.025)
    meta = {**meta, "mode": mode}
    return df, meta


def test_arm_swing_metrics_by_hand():
    df, meta = _swing_frame()
    out = metrics.arm_swing_metrics(df, meta, skip_s=2.0)  # window 2.0–4.0 s: two whole periods
    assert out["arm_phase"] == "ipsilateral"
    assert out["shoulder_rom_right_rad"] == pytest.approx(1.0, abs=1e-3)  # 0.2 ± 0.5: max − min = 1.0
    assert out["shoulder_rom_left_rad"] == pytest.approx(1.0, abs=1e-3)
    assert out["arm_phase_corr_right"] == pytest.approx(1.0)  # an offset changes no correlation
    assert out["arm_phase_corr_left"] == pytest.approx(0.0, abs=0.03)  # a quarter period: cos 90° = 0
    normal = metrics.arm_swing_metrics(df, {**meta, "mode": "normal"}, 2.0)
    assert normal["arm_phase_corr_right"] == pytest.approx(-1.0)  # the same motion is counter to normal's phase
    fixed_df = df.drop(columns=[c for c in df if "shoulder" in c])
    fixed = metrics.arm_swing_metrics(fixed_df, {**meta, "mode": "fixed", "joints": list(JOINTS[:6])}, 2.0)
    assert fixed["arm_phase"] == "none" and np.isnan(fixed["shoulder_rom_right_rad"])


def test_reward_ranges_are_unweighted_pooled_percentiles():
    from armswing.config import load_config

    env = load_config("config.yaml")["env"]
    a, _ = _swing_frame()
    r = metrics.unweighted_terms(a, env)
    assert r["reward_forward"].iloc[-1] == pytest.approx(2.0) and r["reward_power"].iloc[0] == pytest.approx(-100.0)
    assert (r["reward_duration"] == 0.025).all()
    # two rollouts pooled: forward 0…2 and 10 m/s constant (101 + 101 steps)
    one = pd.DataFrame({t: np.linspace(0.0, 2.0, 101) * float(env[k]) if t == "reward_forward" else np.zeros(101)
                        for t, k in metrics.REWARD_WEIGHT_KEYS.items()})
    two = one.assign(reward_forward=np.full(101, 10.0 * float(env["forward_reward_weight"])))
    ranges = metrics.reward_ranges({"normal": [metrics.unweighted_terms(one, env), metrics.unweighted_terms(two, env)],
                                    "fixed": [metrics.unweighted_terms(one, env)]}, env)
    fwd = ranges[(ranges["mode"] == "normal") & (ranges["term"] == "reward_forward")].iloc[0]
    # 202 pooled values: 0, 0.02, …, 2 and 101 × 10; numpy's linear quantile at 0.01 → index 2.01: 0.0402
    assert fwd["p01"] == pytest.approx(0.0402) and fwd["p99"] == 10.0 and fwd["max"] == 10.0
    assert fwd["n_steps"] == 202 and fwd["n_rollouts"] == 2 and fwd["weight"] == 2.0
    assert set(ranges[ranges["mode"] == "fixed"]["term"]) == set(metrics.REWARD_TERMS) - {
        "reward_arm_antiphase", "reward_arm_symmetry"}  # fixed arms have no arm terms
