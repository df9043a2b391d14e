"""The arm modes, defined once (armswing.modes), and the one walk criterion below agent/ (armswing.gait)."""

import pandas as pd
import pytest

from armswing.modes import JOINTS, LEG_JOINTS, MODE_NAMES, arm_mode


def test_each_mode_by_hand():
    normal, anti, fixed = (arm_mode(m) for m in ("normal", "anti_normal", "fixed"))
    assert MODE_NAMES == ("normal", "anti_normal", "fixed")
    assert (normal.hip_sign, anti.hip_sign) == (-1.0, 1.0)  # Eq 3.7's s
    assert (normal.arm_phase, anti.arm_phase, fixed.arm_phase) == ("contralateral", "ipsilateral", "none")
    assert normal.joints == anti.joints == JOINTS and fixed.joints == LEG_JOINTS == JOINTS[:6]
    assert not fixed.shoulders_actuated and normal.shoulders_actuated


def test_an_unknown_mode_names_the_allowed_values():
    with pytest.raises(ValueError, match=r"arm_mode must be one of \['normal', 'anti_normal', 'fixed'\], got 'both'"):
        arm_mode("both")


def test_every_layer_agrees_with_the_modes():
    from armswing.analysis.schema import active_joints
    from armswing.sim import model, reward

    for name in MODE_NAMES:
        assert model.active_joints(name) == active_joints(name) == arm_mode(name).joints
    assert (reward.HIP_SIGN_NORMAL, reward.HIP_SIGN_ANTI_NORMAL) == (-1.0, 1.0)


def test_the_trainer_imports_no_analysis_module():
    import ast
    from pathlib import Path

    import armswing.agent

    for path in Path(armswing.agent.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith("armswing.analysis"), (path.name, node.module)


def test_walk_status_uses_the_flat_criterion_speed_bound_of_each_mode():
    from armswing.analysis.stats import walk_status

    crit = {"min_speed_mps": {"normal": 1.0, "anti_normal": 1.0, "fixed": 0.8}}
    gm = pd.DataFrame({"mode": ["normal", "normal", "fixed", "fixed"], "fell": [False] * 4,
                       "V_y": [1.2, 1.4, 0.85, 0.9]})
    status = walk_status(gm, crit)
    assert status["walked"] and status["min_speed_mps"] == {"fixed": 0.8, "normal": 1.0}
    slow = gm.assign(V_y=[1.2, 1.4, 0.5, 0.6])  # fixed below its 0.8 m/s
    status = walk_status(slow, crit)
    assert not status["walked"] and status["reason"].startswith("fixed: median steady-state forward speed 0.55")


def test_arm_leg_phase_correlation_by_hand():
    import numpy as np

    from armswing.modes import arm_leg_phase_correlation, mode_phase_correlation

    t = np.linspace(0.0, 2.0 * np.pi, 41)[:-1]
    # right leg forward (θRh < 0, hip flexion negative) while the right arm is forward (θRs > 0): ipsilateral
    rh, lh = -0.4 * np.sin(t), 0.4 * np.sin(t)
    rs, ls = 0.5 * np.sin(t), -0.5 * np.sin(t)
    q = np.zeros((t.size, 8))
    q[:, 0], q[:, 3], q[:, 6], q[:, 7] = rh, lh, rs, ls
    assert np.allclose(arm_leg_phase_correlation(q, JOINTS, "ipsilateral"), (1.0, 1.0))
    assert np.allclose(arm_leg_phase_correlation(q, JOINTS, "contralateral"), (-1.0, -1.0))
    assert mode_phase_correlation(q, JOINTS, "anti_normal") == pytest.approx(1.0)
    assert mode_phase_correlation(q, JOINTS, "normal") == pytest.approx(-1.0)
    # a quarter-period lag of the left arm: corr cos(90°) = 0 on that side; the weaker side decides
    q[:, 7] = -0.5 * np.cos(t)
    right, left = arm_leg_phase_correlation(q, JOINTS, "ipsilateral")
    assert right == pytest.approx(1.0) and left == pytest.approx(0.0, abs=1e-12)
    assert mode_phase_correlation(q, JOINTS, "anti_normal") == pytest.approx(0.0, abs=1e-12)
    # a held arm (constant angle) has no phase; fixed arms have no shoulder columns
    q[:, 6] = 0.9
    assert np.isnan(arm_leg_phase_correlation(q, JOINTS, "ipsilateral")[0])
    assert np.isnan(mode_phase_correlation(q[:, :6], LEG_JOINTS, "fixed"))
    with pytest.raises(ValueError, match="phase must be one of"):
        arm_leg_phase_correlation(q, JOINTS, "both")
