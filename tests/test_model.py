"""The compiled MJCF: masses, joints, limits, sign conventions, actuators, the shipped asset."""

import math

import mujoco
import numpy as np
import pytest

from armswing.sim import model as M


@pytest.fixture(scope="module")
def normal():
    m = M.load_model("normal", "flat")
    return m, M.index_model(m, "normal")


def test_total_mass_matches_reference(normal):
    m, _ = normal
    # REFERENCES.md: segment masses sum to 10.62 + 2.43 + 2·(1.28+2.74+2.44+1.97) + 2·(0.76+2.33+1.69+1.51) = 42.49 kg
    assert float(m.body_mass.sum()) == pytest.approx(42.49, abs=1e-6)
    assert 40.0 <= m.body_mass.sum() <= 45.0


@pytest.mark.parametrize("arm_mode, n_act", [("normal", 8), ("anti_normal", 8), ("fixed", 6)])
def test_actuated_joints_and_limits(arm_mode, n_act):
    m = M.load_model(arm_mode, "flat")
    idx = M.index_model(m, arm_mode)
    assert m.nu == n_act
    assert idx.joint_names == M.JOINTS[:n_act]
    hinge_names = [m.joint(j).name for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    assert hinge_names and set(hinge_names) == set(M.JOINTS[:n_act])  # fixed: no shoulder joint at all
    expected = {"hip": (-90, 30), "knee": (5, 90), "ankle": (-20, 20), "shoulder": (-30, 90)}
    for name, (lo, hi) in zip(idx.joint_names, idx.joint_range_rad, strict=True):
        elo, ehi = expected[M.joint_type(name)]
        assert (math.degrees(lo), math.degrees(hi)) == pytest.approx((elo, ehi))
        assert m.jnt_limited[m.joint(name).id]
    for k, name in enumerate(idx.joint_names):
        assert m.actuator(k).name == name
        assert m.actuator_trnid[k, 0] == m.joint(name).id


def test_fixed_mode_keeps_the_arm_mass():
    m = M.load_model("fixed", "flat")
    assert float(m.body_mass.sum()) == pytest.approx(42.49, abs=1e-6)


def _pos_after(m, idx, joint, angle_rad, body):
    d = mujoco.MjData(m)
    d.qpos[:] = idx.initial_qpos
    d.qpos[3:7] = [1, 0, 0, 0]  # upright torso
    d.qpos[idx.qpos_adr] = 0.0
    d.qpos[m.jnt_qposadr[m.joint(joint).id]] = angle_rad
    mujoco.mj_kinematics(m, d)
    return d.xpos[m.body(body).id].copy(), d


def test_sign_conventions(normal):
    m, idx = normal
    # Hip flexion (negative) swings the foot forward (+y); extension (positive) backward.
    assert _pos_after(m, idx, "right_hip", -0.5, "right_foot")[0][1] > 0.1
    assert _pos_after(m, idx, "right_hip", 0.5, "right_foot")[0][1] < -0.1
    # Knee flexion (positive) swings the shank/foot backward.
    assert _pos_after(m, idx, "right_knee", 0.5, "right_foot")[0][1] < -0.1
    # Shoulder flexion (positive) swings the hand forward.
    assert _pos_after(m, idx, "left_shoulder", 0.5, "left_hand")[0][1] > 0.1
    # Ankle plantarflexion (positive) lowers the toes: the front contact sphere moves down.
    _, d0 = _pos_after(m, idx, "right_ankle", 0.0, "right_foot")
    _, d1 = _pos_after(m, idx, "right_ankle", 0.3, "right_foot")
    toe = m.geom("right_foot_contact2").id  # y = +0.268 m, the toe tip
    assert d1.geom_xpos[toe, 2] < d0.geom_xpos[toe, 2] - 0.05
    # Right side is +x.
    assert _pos_after(m, idx, "right_hip", 0.0, "right_foot")[0][0] > 0


def test_initial_pose_feet_flat_on_the_ground(normal):
    m, idx = normal
    d = mujoco.MjData(m)
    d.qpos[:] = idx.initial_qpos
    mujoco.mj_kinematics(m, d)
    soles = [d.geom_xpos[g, 2] - M.FOOT_SPHERE_RADIUS_M for ids in idx.foot_geom_ids for g in ids]
    # Heel and ball spheres (z −0.082 in the foot frame) touch 2 mm above z = 0; the level foot
    # means the torso lean (10°) cancels hip −30 + knee 30 + ankle −10.
    assert min(soles) == pytest.approx(M.STANDING_CLEARANCE_M, abs=1e-9)
    heel_ball = [d.geom_xpos[ids[k], 2] for ids in idx.foot_geom_ids for k in (0, 1, 3, 4)]
    assert np.ptp(heel_ball) < 1e-6  # the quaternion is written with 6 digits


def test_setpoint_actuator_is_the_stiffness_controller():
    m = M.load_model(
        "normal",
        "flat",
        action_mode="setpoint",
        setpoint_stiffness_nm_per_rad=80.0,
        setpoint_damping_nms_per_rad=1.0,
        torque_limit_nm=100.0,
    )
    for k in range(m.nu):
        assert m.actuator_gainprm[k, 0] == 80.0
        assert tuple(m.actuator_biasprm[k, :3]) == (0.0, -80.0, -1.0)  # τ = 80 θ0 − 80 θ − 1 θ̇
        assert tuple(m.actuator_forcerange[k]) == (-100.0, 100.0)
        assert tuple(m.actuator_ctrlrange[k]) == tuple(m.jnt_range[m.actuator_trnid[k, 0]])


def test_torso_world_damping_applies_to_z_and_rotations():
    m = M.load_model("normal", "flat", torso_world_damping=7.0)
    assert list(m.dof_damping[:6]) == [0.0, 0.0, 7.0, 7.0, 7.0, 7.0]


def test_shipped_asset_equals_builder_output():
    with open(M.asset_path()) as fh:
        assert fh.read() == M.build_mjcf("normal", "flat")
    mujoco.MjModel.from_xml_path(M.asset_path())


def test_rough_model_has_heightfield():
    m = M.load_model("normal", "rough", 2)
    assert m.nhfield == 1
    assert m.geom("floor").type == mujoco.mjtGeom.mjGEOM_HFIELD


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"arm_mode": "both"}, "arm_mode"),
        ({"terrain": "hilly"}, "terrain"),
        ({"action_mode": "pd"}, "action_mode"),
    ],
)
def test_builder_rejects_bad_choices(kwargs, name):
    with pytest.raises(ValueError, match=name):
        M.build_mjcf(**kwargs)




def test_shoulder_damping_key_leaves_the_default_model_byte_identical_and_sets_both_shoulders():
    assert M.build_mjcf("normal", "flat", shoulder_damping_nms_per_rad=6.0) == M.build_mjcf("normal", "flat")
    assert M.build_mjcf("normal", "flat", shoulder_damping_nms_per_rad=6) == M.build_mjcf("normal", "flat")
    m = M.load_model("anti_normal", "flat", shoulder_damping_nms_per_rad=1.5)
    for side in ("right", "left"):
        dof = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{side}_shoulder")]
        assert m.dof_damping[dof] == 1.5
    hip = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "right_hip")]
    assert m.dof_damping[hip] == M.LEG_DAMPING_NMS_PER_RAD  # the legs keep theirs
    assert M.build_mjcf("fixed", "flat", shoulder_damping_nms_per_rad=1.5) == M.build_mjcf("fixed", "flat")
    with pytest.raises(ValueError, match="shoulder_damping_nms_per_rad must be >= 0"):
        M.build_mjcf("normal", "flat", shoulder_damping_nms_per_rad=-1.0)
