"""MJCF of the paper's humanoid (§2, Table 5), built from Python constants with a source for each figure.

The body is MATLAB's "Train Humanoid Walker" example (Simscape model ``sm_humanoid_walker``:
MathWorks' ``sm_humanoid.urdf`` scaled ×3.5); the figures below come from ``shared/REFERENCES.md``
("The paper's robot"). Values MuJoCo needs that the example lacks are marked "not in source" and
explained in ``paper/DEVIATIONS.md`` (the D-sim records).

Axes: forward +y, lateral x (the robot's right is +x), vertical +z. Joint sign conventions:

========== ====== ==================================== ===============
joint      axis   positive angle means                 range (deg)
========== ====== ==================================== ===============
hip        −x     extension (thigh swings backward)    −90 … +30
knee       −x     flexion (shank swings backward)      +5 … +90
ankle      −x     plantarflexion (toes down)           −20 … +20
shoulder   +x     flexion (arm swings forward)         −30 … +90
========== ====== ==================================== ===============

So hip flexion (leg forward) is negative and shoulder flexion (arm forward) is positive; in a
human counter-phase gait θ_Rs is in phase with −θ_Lh (see ``reward.arm_antiphase``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from importlib import resources

import mujoco
import numpy as np

from armswing.modes import JOINTS, LEG_JOINTS, MODE_NAMES, SHOULDER_JOINTS  # noqa: F401  (model.JOINTS etc.)
from armswing.modes import arm_mode as get_arm_mode
from armswing.sim import terrain as terrain_mod

ARM_MODES = MODE_NAMES
TERRAINS = ("flat", "rough", "step")
"""Flat terrain is a MuJoCo plane (D-walk-14). On rough terrain the feet touch the height map through one
mocap plane per foot sphere that the env keeps on the terrain's tangent plane below the sphere (exactly the
plane's contact where the map is flat; D-walk-15); the body's segments touch the height field itself.
``step`` (the stability evaluation's step-down/up, D-analysis-13; never trained on) is level ground at
z = 0 before a straight edge across the track and at z = h after it: two mocap boxes, placed per
simulation with ``WalkerCore.place_step`` (until then the edge is at ``STEP_DEFAULT_Y_M`` with h = 0)."""
STEP_BODIES = ("step_before", "step_after")
STEP_DEFAULT_Y_M = 5.0
STEP_BOX_HALF_SIZE_M = (5.0, 40.0, 0.5)
"""Half sizes (x, y, z) of each step box: 10 m across, 80 m along, 1 m thick; its top face is the ground."""
ACTION_MODES = ("torque", "setpoint")

# LEG_JOINTS, SHOULDER_JOINTS, JOINTS (every actuated joint in action order) come from armswing.modes

# --- Joint limits, degrees (paper §2 = REFERENCES.md "Joints") -------------------------------------
JOINT_RANGE_DEG = {
    "hip": (-90.0, 30.0),
    "knee": (5.0, 90.0),
    "ankle": (-20.0, 20.0),
    "shoulder": (-30.0, 90.0),
}

# --- Segment masses, kg (REFERENCES.md "Segment masses", total ≈ 42.5 kg) -------------------------
MASS_KG = {
    "trunk": 10.62,
    "head": 2.43,  # head + neck + cover + shoulder block
    "hip": 1.28,  # hip swivel link, rigid to the trunk (no hip yaw/roll joint in the paper)
    "thigh": 2.74,
    "shank": 2.44,
    "foot": 1.97,
    "shoulder": 0.76,  # shoulder swivel link, rigid to the upper arm (no frontal shoulder DoF)
    "upper_arm": 2.33,
    "lower_arm": 1.69,
    "hand": 1.51,
}

# --- Lengths, m (REFERENCES.md "Lengths") ---------------------------------------------------------
THIGH_M = 0.375
SHANK_M = 0.364
HIP_SWIVEL_M = 0.080
HIP_DROP_M = 0.647  # hip joint below the trunk frame
HIP_HALF_SPACING_M = 0.067
SHOULDER_HALF_WIDTH_M = 0.224
SHOULDER_DROP_M = 0.140
UPPER_ARM_M = 0.311
LOWER_ARM_M = 0.267

# --- Feet (REFERENCES.md "Feet"): 6 spheres per foot, foot frame at the ankle ----------------------
# Reference positions: x ±0.110, y +0.095 / −0.205 (z −0.082) / −0.268 (z −0.063). We mirror y so
# that the long part of the foot lies in front of the ankle (toes forward, walking along +y).
FOOT_SPHERES_M = tuple(
    (sx * 0.110, y, z)
    for sx in (1.0, -1.0)
    for (y, z) in ((-0.095, -0.082), (0.205, -0.082), (0.268, -0.063))
)
FOOT_SPHERE_RADIUS_M = 0.02  # not in source as such: reference r = 0.01 m, doubled for contact stability
FRICTION = 1.0  # REFERENCES.md: μs = 1.0 (μk 0.9 not modelled; MuJoCo has one coefficient)

# --- Joint dynamics ---------------------------------------------------------------------------------
LEG_DAMPING_NMS_PER_RAD = 2.5  # REFERENCES.md: leg joint damping
SHOULDER_DAMPING_NMS_PER_RAD = 6.0  # REFERENCES.md: shoulder damping in the example
ARMATURE_KG_M2 = 0.01  # not in source: rotor inertia for numerical stability

# --- Initial pose (REFERENCES.md "Initial pose") ----------------------------------------------------
TORSO_PITCH_DEG = 10.0  # forward lean (rotation about −x); the example's "pitched −10°"
INITIAL_JOINT_DEG = {"hip": -30.0, "knee": 30.0, "ankle": -10.0, "shoulder": 0.0}
# With these, the foot is level: torso lean 10 + hip −30 + knee 30 + ankle −10 = 0 (all about −x).

# --- Contact and solver (not in source; chosen for stable contact at dt = 5 ms, kept at 8.33 ms) ------
CONTACT_SOLREF = (0.02, 1.0)  # time constant 20 ms ≥ 2 × physics step, critically damped
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)  # MuJoCo defaults, written out
STANDING_CLEARANCE_M = 0.002  # the feet start this far above the ground


def joint_type(name: str) -> str:
    """'right_hip' → 'hip'."""
    return name.split("_", 1)[1]


def active_joints(arm_mode: str) -> tuple[str, ...]:
    """Actuated joints in action order for ``arm_mode``."""
    return get_arm_mode(arm_mode).joints


def check_choice(name: str, value: object, allowed: tuple[str, ...]) -> None:
    """Raise ValueError naming ``name`` and ``allowed`` unless ``value`` is one of them."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {list(allowed)}, got {value!r}")


def _f(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def _leg(side: str, sx: float) -> str:
    lo = {k: [math.radians(d) for d in v] for k, v in JOINT_RANGE_DEG.items()}
    joint = '<joint name="{name}" type="hinge" axis="-1 0 0" range="{r}" damping="{d}" armature="{a}"/>'
    spheres = "\n".join(
        f'            <geom name="{side}_foot_contact{i}" class="foot_contact" pos="{_f(*p)}"/>'
        for i, p in enumerate(FOOT_SPHERES_M)
    )
    y_min = min(p[1] for p in FOOT_SPHERES_M) - FOOT_SPHERE_RADIUS_M
    y_max = max(p[1] for p in FOOT_SPHERES_M) + FOOT_SPHERE_RADIUS_M
    x_half = max(abs(p[0]) for p in FOOT_SPHERES_M) + FOOT_SPHERE_RADIUS_M
    sole = min(p[2] for p in FOOT_SPHERES_M) - FOOT_SPHERE_RADIUS_M
    foot_box = (
        f'<geom name="{side}_foot" class="visual" type="box" pos="{_f(0, (y_min + y_max) / 2, sole + 0.03)}" '
        f'size="{_f(x_half, (y_max - y_min) / 2, 0.03)}" mass="{MASS_KG["foot"]}"/>'
    )
    touch_site = (
        f'<site name="{side}_foot_touch" type="box" pos="{_f(0, (y_min + y_max) / 2, sole)}" '
        f'size="{_f(x_half + 0.02, (y_max - y_min) / 2 + 0.02, 0.05)}" rgba="0 0 0 0"/>'
    )
    d = LEG_DAMPING_NMS_PER_RAD
    return f"""
      <geom name="{side}_hip_link" class="body" type="capsule" size="0.05"
            fromto="{_f(sx * HIP_HALF_SPACING_M, 0, -HIP_DROP_M + HIP_SWIVEL_M, sx * HIP_HALF_SPACING_M, 0, -HIP_DROP_M)}"
            mass="{MASS_KG["hip"]}"/>
      <body name="{side}_thigh" pos="{_f(sx * HIP_HALF_SPACING_M, 0, -HIP_DROP_M)}">
        {joint.format(name=f"{side}_hip", r=_f(*lo["hip"]), d=d, a=ARMATURE_KG_M2)}
        <geom name="{side}_thigh" class="body" type="capsule" size="0.055" fromto="0 0 0 0 0 {-THIGH_M}"
              mass="{MASS_KG["thigh"]}"/>
        <body name="{side}_shank" pos="0 0 {-THIGH_M}">
          {joint.format(name=f"{side}_knee", r=_f(*lo["knee"]), d=d, a=ARMATURE_KG_M2)}
          <geom name="{side}_shank" class="body" type="capsule" size="0.045" fromto="0 0 0 0 0 {-SHANK_M}"
                mass="{MASS_KG["shank"]}"/>
          <body name="{side}_foot" pos="0 0 {-SHANK_M}">
            {joint.format(name=f"{side}_ankle", r=_f(*lo["ankle"]), d=d, a=ARMATURE_KG_M2)}
            {foot_box}
            {touch_site}
{spheres}
          </body>
        </body>
      </body>"""


def _arm(side: str, sx: float, actuated: bool, damping: float = SHOULDER_DAMPING_NMS_PER_RAD) -> str:
    lo, hi = (math.radians(d) for d in JOINT_RANGE_DEG["shoulder"])
    joint = (
        f'<joint name="{side}_shoulder" type="hinge" axis="1 0 0" range="{_f(lo, hi)}" '
        f'damping="{float(damping)}" armature="{ARMATURE_KG_M2}"/>'
        if actuated
        else "<!-- fixed arms: no shoulder joint, the arm is welded to the trunk hanging down (0 deg) -->"
    )
    return f"""
      <body name="{side}_upper_arm" pos="{_f(sx * SHOULDER_HALF_WIDTH_M, 0, -SHOULDER_DROP_M)}">
        {joint}
        <geom name="{side}_shoulder_link" class="body" type="sphere" size="0.05" mass="{MASS_KG["shoulder"]}"/>
        <geom name="{side}_upper_arm" class="body" type="capsule" size="0.04" fromto="0 0 0 0 0 {-UPPER_ARM_M}"
              mass="{MASS_KG["upper_arm"]}"/>
        <body name="{side}_lower_arm" pos="0 0 {-UPPER_ARM_M}">
          <!-- elbow locked (no joint) -->
          <geom name="{side}_lower_arm" class="body" type="capsule" size="0.035" fromto="0 0 0 0 0 {-LOWER_ARM_M}"
                mass="{MASS_KG["lower_arm"]}"/>
          <body name="{side}_hand" pos="0 0 {-LOWER_ARM_M}">
            <!-- wrist locked (no joint) -->
            <geom name="{side}_hand" class="body" type="sphere" size="0.05" pos="0 0 -0.05" mass="{MASS_KG["hand"]}"/>
          </body>
        </body>
      </body>"""


def _actuators(
    arm_mode: str, action_mode: str, torque_limit_nm: float, stiffness: float, damping: float
) -> str:
    lines = []
    for name in active_joints(arm_mode):
        if action_mode == "torque":
            lines.append(
                f'    <motor name="{name}" joint="{name}" gear="1" ctrllimited="true" '
                f'ctrlrange="{_f(-torque_limit_nm, torque_limit_nm)}"/>'
            )
        else:
            lo, hi = (math.radians(d) for d in JOINT_RANGE_DEG[joint_type(name)])
            lines.append(
                f'    <position name="{name}" joint="{name}" kp="{stiffness:.6g}" kv="{damping:.6g}" '
                f'ctrllimited="true" ctrlrange="{_f(lo, hi)}" forcelimited="true" '
                f'forcerange="{_f(-torque_limit_nm, torque_limit_nm)}"/>'
            )
    return "\n".join(lines)


def foot_plane_name(side: str, i: int) -> str:
    """Name of the mocap body (and its plane geom) that carries foot sphere ``i``'s tangent plane."""
    return f"{side}_foot_plane{i}"


def _tangent_planes() -> tuple[str, str]:
    """(worldbody xml, contact xml): one invisible mocap plane per foot sphere, paired with it alone.

    The pair's friction, solref and solimp are those of a sphere–floor geom contact (the maximum of
    the two geoms' friction, both geoms' solref/solimp), so a plane at z = 0 gives the plane's contact.
    """
    bodies, pairs = [], []
    friction = _f(FRICTION, FRICTION, 0.005, 0.0001, 0.0001)
    for side in ("right", "left"):
        for i in range(len(FOOT_SPHERES_M)):
            name = foot_plane_name(side, i)
            bodies.append(
                f'    <body name="{name}" mocap="true"><geom name="{name}" type="plane" size="0.05 0.05 0.01" '
                f'contype="0" conaffinity="0" group="4" rgba="0 0 0 0"/></body>'
            )
            pairs.append(
                f'    <pair geom1="{name}" geom2="{side}_foot_contact{i}" condim="3" friction="{friction}" '
                f'solref="{_f(*CONTACT_SOLREF)}" solimp="{_f(*CONTACT_SOLIMP)}"/>'
            )
    return "\n".join(bodies), "\n  <contact>\n" + "\n".join(pairs) + "\n  </contact>"


def _ground(
    heights_m: np.ndarray | None,
    meta: terrain_mod.HeightmapMeta | None,
) -> tuple[str, str]:
    """(asset xml, worldbody xml) of the ground: a plane without a height map, else its height field.

    The height field and the plane beneath it touch the body's segments only (contype 2); the feet touch
    their tangent planes (``_tangent_planes``).
    """
    floor_attrs = 'class="ground" material="grid"'
    if heights_m is None:
        return "", f'    <geom name="floor" type="plane" size="0 0 0.05" {floor_attrs}/>'
    assert meta is not None
    floor_attrs += ' contype="2"'  # bit 1 (the feet) is left to the tangent planes
    z_min, z_max = float(heights_m.min()), float(heights_m.max())
    span = max(z_max - z_min, 1e-6)
    # MuJoCo's `elevation` lists rows from +y to −y and rescales them to [0, 1] × size[2].
    normalised = (heights_m[::-1] - z_min) / span
    elevation = " ".join(f"{v:.5f}" for v in normalised.ravel())
    n_rows, n_cols = heights_m.shape
    asset = (
        f'    <hfield name="terrain" nrow="{n_rows}" ncol="{n_cols}" '
        f'size="{_f(meta.width_m / 2, meta.length_m / 2, span, 0.1)}" elevation="{elevation}"/>'
    )
    y_centre = meta.y_min_m + meta.length_m / 2
    world = (
        f'    <geom name="floor" type="hfield" hfield="terrain" pos="{_f(0, y_centre, z_min)}" {floor_attrs}/>\n'
        f"    <!-- fallback plane beneath the track, outside the height map -->\n"
        f'    <geom name="floor_outside" type="plane" size="0 0 0.05" pos="{_f(0, 0, z_min - 0.05)}" {floor_attrs}/>'
    )
    return asset, world


def _step_ground() -> str:
    """Worldbody xml of the ``step`` ground: two mocap boxes whose top faces meet at the edge (class ground,
    so feet and body touch them as they touch the plane). ``step_box_positions`` places them."""
    size = _f(*STEP_BOX_HALF_SIZE_M)
    bodies = []
    for name, pos in zip(STEP_BODIES, step_box_positions(STEP_DEFAULT_Y_M, 0.0), strict=True):
        bodies.append(
            f'    <body name="{name}" mocap="true" pos="{_f(*pos)}">'
            f'<geom name="{name}" type="box" size="{size}" class="ground" material="grid"/></body>'
        )
    return "\n".join(bodies)


def step_box_positions(step_y_m: float, step_height_m: float) -> tuple[tuple[float, float, float], ...]:
    """Centres of the two step boxes: the first's top face at z = 0 ends at y = ``step_y_m``, the second's
    top face at z = ``step_height_m`` (> 0 a step up, < 0 a step down) starts there."""
    hx, hy, hz = STEP_BOX_HALF_SIZE_M
    return ((0.0, step_y_m - hy, -hz), (0.0, step_y_m + hy, step_height_m - hz))


GROUND_KEYWORDS = (
    "track_length_m", "terrain_resolution_m", "terrain_rms_height_m", "terrain_correlation_length_m",
    "terrain_feature_density_per_m2", "terrain_feature_height_m", "terrain_feature_radius_m",
)
"""The keyword arguments of ``ground_heights`` (all of them ``build_mjcf``'s and ``EnvParams``' too)."""


def ground_heights(
    terrain: str,
    terrain_seed: int = 0,
    *,
    track_length_m: float = 50.0,
    terrain_resolution_m: float = 0.05,
    terrain_rms_height_m: float = 0.02,
    terrain_correlation_length_m: float = 1.0,
    terrain_feature_density_per_m2: float = 0.2,
    terrain_feature_height_m: float = 0.03,
    terrain_feature_radius_m: float = 0.3,
) -> tuple[np.ndarray | None, terrain_mod.HeightmapMeta | None]:
    """The ground's height map (read-only) and its geometry, or (None, None) for a plane.

    ``build_mjcf`` and ``WalkerCore`` (its tangent planes) both need the map of one env; it is made
    once per set of arguments and shared (``_cached_ground``)."""
    if terrain != "rough":
        return None, None
    return _cached_ground(
        terrain, terrain_seed, track_length_m, terrain_resolution_m, terrain_rms_height_m,
        terrain_correlation_length_m, terrain_feature_density_per_m2, terrain_feature_height_m,
        terrain_feature_radius_m,
    )


@functools.lru_cache(maxsize=16)
def _cached_ground(terrain, terrain_seed, track_length_m, resolution_m, rms_height_m, correlation_length_m,
                   feature_density_per_m2, feature_height_m, feature_radius_m):
    heights, meta = terrain_mod.make_heightmap(
        terrain_seed,
        length_m=track_length_m,
        width_m=3.0,
        resolution_m=resolution_m,
        rms_height_m=rms_height_m,
        correlation_length_m=correlation_length_m,
        feature_density_per_m2=feature_density_per_m2,
        feature_height_m=feature_height_m,
        feature_radius_m=feature_radius_m,
    )
    heights.setflags(write=False)  # shared between callers
    return heights, meta


def build_mjcf(
    arm_mode: str = "normal",
    terrain: str = "flat",
    terrain_seed: int = 0,
    *,
    physics_dt_s: float = 0.005,
    action_mode: str = "setpoint",
    torque_limit_nm: float = 100.0,
    setpoint_stiffness_nm_per_rad: float = 150.0,
    setpoint_damping_nms_per_rad: float = 10.0,
    torso_world_damping: float = 0.0,
    shoulder_damping_nms_per_rad: float = SHOULDER_DAMPING_NMS_PER_RAD,
    terrain_rms_height_m: float = 0.02,
    terrain_correlation_length_m: float = 1.0,
    terrain_feature_density_per_m2: float = 0.2,
    terrain_feature_height_m: float = 0.03,
    terrain_feature_radius_m: float = 0.3,
    terrain_resolution_m: float = 0.05,
    track_length_m: float = 50.0,
) -> str:
    """Return the MJCF text of the walker for one arm mode, terrain and actuation.

    ``action_mode="torque"``: one ``motor`` per active joint, ctrl = torque in N·m (±torque_limit_nm).
    ``action_mode="setpoint"``: one ``position`` actuator per joint, ctrl = set-point θ0 in rad within
    the joint range, force = K(θ0 − θ) − Bθ̇ clipped at ±torque_limit_nm (MATLAB's stiffness
    controller, evaluated by MuJoCo at every physics step). ``torso_world_damping`` (N·s/m and
    N·m·s/rad) is stored as custom numeric data and applied by ``load_model`` to the torso's z and
    rotational DoFs. ``shoulder_damping_nms_per_rad`` is the shoulders' passive joint damping
    (MATLAB's example: 6; ignored for fixed arms). ``terrain_seed`` is ignored for flat terrain (a plane).
    On rough terrain the feet touch tangent planes that the caller must place (``terrain.TangentPlanes``),
    as ``WalkerCore`` does (D-walk-15).
    """
    check_choice("arm_mode", arm_mode, ARM_MODES)
    check_choice("terrain", terrain, TERRAINS)
    check_choice("action_mode", action_mode, ACTION_MODES)
    if not (physics_dt_s > 0):
        raise ValueError(f"physics_dt_s must be > 0, got {physics_dt_s!r}")
    if not (torque_limit_nm > 0):
        raise ValueError(f"torque_limit_nm must be > 0, got {torque_limit_nm!r}")
    if torso_world_damping < 0:
        raise ValueError(f"torso_world_damping must be >= 0, got {torso_world_damping!r}")
    if shoulder_damping_nms_per_rad < 0:
        raise ValueError(f"shoulder_damping_nms_per_rad must be >= 0, got {shoulder_damping_nms_per_rad!r}")
    heights, meta = ground_heights(
        terrain,
        terrain_seed,
        track_length_m=track_length_m,
        terrain_resolution_m=terrain_resolution_m,
        terrain_rms_height_m=terrain_rms_height_m,
        terrain_correlation_length_m=terrain_correlation_length_m,
        terrain_feature_density_per_m2=terrain_feature_density_per_m2,
        terrain_feature_height_m=terrain_feature_height_m,
        terrain_feature_radius_m=terrain_feature_radius_m,
    )
    hfield_asset, ground = _ground(heights, meta)
    if terrain == "step":
        ground = _step_ground()
    contact_pairs = ""
    if heights is not None:
        planes, contact_pairs = _tangent_planes()
        ground += "\n" + planes
    actuated_arms = get_arm_mode(arm_mode).shoulders_actuated
    pitch = math.radians(TORSO_PITCH_DEG)
    quat = (math.cos(pitch / 2), -math.sin(pitch / 2), 0.0, 0.0)  # forward lean = rotation about −x
    seed_note = f" terrain_seed={terrain_seed}" if terrain == "rough" else ""
    # Side camera (Figure 2: seen from the robot's left, i.e. from −x, looking along +x), written in
    # the initially leaning torso frame so that its world orientation is level: v_body = Rx(+pitch) v_world.
    c, s = math.cos(pitch), math.sin(pitch)
    cam_pos = (-3.2, 0.35 * s, -0.35 * c)  # world offset (−3.2, 0, −0.35) rotated into the torso frame
    cam_axes = (0.0, -c, -s, 0.0, -s, c)  # world x-axis (0, −1, 0), y-axis (0, 0, 1)
    return f"""<!-- armswing walker: arm_mode={arm_mode} terrain={terrain}{seed_note} action_mode={action_mode}.
     Generated by armswing.sim.model.build_mjcf; every figure's source is in that module. -->
<mujoco model="armswing_walker">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{physics_dt_s:.6g}" integrator="implicitfast" cone="pyramidal"/>
  <size memory="8M"/>
  <custom>
    <numeric name="torso_world_damping" data="{torso_world_damping:.6g}"/>
  </custom>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>
  <default>
    <geom friction="{FRICTION} 0.005 0.0001" solref="{_f(*CONTACT_SOLREF)}" solimp="{_f(*CONTACT_SOLIMP)}"/>
    <default class="ground">
      <!-- contype 3: collides with the feet (bit 1) and with the body (bit 2) -->
      <geom contype="3" conaffinity="0" condim="3"/>
    </default>
    <default class="foot_contact">
      <geom type="sphere" size="{FOOT_SPHERE_RADIUS_M}" mass="0" contype="0" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="body">
      <!-- touches the ground only (a fallen robot), never itself or the feet -->
      <geom contype="0" conaffinity="2" condim="3" rgba="0.75 0.75 0.8 1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
    </default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.6 0.55" rgb2="0.45 0.5 0.45" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.7 0.8 0.95" rgb2="0.95 0.95 1" width="64" height="64"/>
{hfield_asset}
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0.3 0.2 -1" castshadow="true"/>
{ground}
    <body name="torso" pos="0 0 1.5" quat="{_f(*quat)}">
      <freejoint name="root"/>
      <camera name="side" mode="track" pos="{_f(*cam_pos)}" xyaxes="{_f(*cam_axes)}"/>
      <geom name="trunk" class="body" type="box" pos="0 0 -0.32" size="0.16 0.10 0.30" mass="{MASS_KG["trunk"]}"/>
      <geom name="head" class="body" type="sphere" pos="0 0 0.12" size="0.11" mass="{MASS_KG["head"]}"/>
{_leg("right", 1.0)}
{_leg("left", -1.0)}
{_arm("right", 1.0, actuated_arms, shoulder_damping_nms_per_rad)}
{_arm("left", -1.0, actuated_arms, shoulder_damping_nms_per_rad)}
    </body>
  </worldbody>
  <actuator>
{_actuators(arm_mode, action_mode, torque_limit_nm, setpoint_stiffness_nm_per_rad, setpoint_damping_nms_per_rad)}
  </actuator>{contact_pairs}
  <sensor>
    <touch name="right_foot_touch" site="right_foot_touch"/>
    <touch name="left_foot_touch" site="left_foot_touch"/>
  </sensor>
</mujoco>
"""


def load_model(
    arm_mode: str = "normal", terrain: str = "flat", terrain_seed: int = 0, **kwargs
) -> mujoco.MjModel:
    """Compile ``build_mjcf(...)`` and apply the torso-to-world damping (z and rotations)."""
    model = mujoco.MjModel.from_xml_string(build_mjcf(arm_mode, terrain, terrain_seed, **kwargs))
    set_torso_world_damping(model, float(model.numeric("torso_world_damping").data[0]))
    return model


def set_torso_world_damping(model: mujoco.MjModel, damping: float, z_damping: float | None = None) -> None:
    """Damp the torso to the world in z and the three rotations (N·s/m, N·m·s/rad); 0 = off.

    MATLAB's humanoid example damps the torso this way as a balance assist (``env.torso_world_damping``).
    ``z_damping`` (default: ``damping``) sets the vertical DoF separately.
    """
    z = damping if z_damping is None else z_damping
    for name, value in (("torso_world_damping", damping), ("z_damping", z)):
        if not value >= 0:
            raise ValueError(f"{name} must be >= 0, got {value!r}")
    model.dof_damping[2] = z  # free joint DoFs: x, y, z (world), then 3 rotations
    model.dof_damping[3:6] = damping


def asset_path() -> str:
    """Absolute path of the shipped ``walker.xml`` (normal arms, flat, default actuation)."""
    return str(resources.files("armswing.sim") / "assets" / "walker.xml")


@dataclass(frozen=True)
class ModelIndex:
    """Addresses into MjModel/MjData arrays for the active joints, actuators, feet and sensors."""

    joint_names: tuple[str, ...]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    joint_range_rad: np.ndarray  # (n_active, 2)
    foot_body_ids: tuple[int, int]  # right, left
    foot_geom_ids: tuple[np.ndarray, np.ndarray]
    touch_adr: np.ndarray  # sensordata addresses: right, left
    torso_body_id: int
    initial_qpos: np.ndarray  # noiseless standing pose, feet just above the ground
    initial_torso_height_m: float


def index_model(model: mujoco.MjModel, arm_mode: str) -> ModelIndex:
    """Look up every address the env needs and compute the standing pose."""
    names = active_joints(arm_mode)
    jids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
    for name, jid, k in zip(names, jids, range(len(names)), strict=True):
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if jid < 0 or aid != k:
            raise ValueError(f"model lacks joint/actuator {name!r} in action order")
    foot_bodies = tuple(
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{s}_foot") for s in ("right", "left")
    )
    foot_geoms = tuple(
        np.array(
            [
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{s}_foot_contact{i}")
                for i in range(len(FOOT_SPHERES_M))
            ]
        )
        for s in ("right", "left")
    )
    touch = np.array(
        [
            model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"{s}_foot_touch")]
            for s in ("right", "left")
        ]
    )
    qpos_adr = model.jnt_qposadr[jids]
    qpos0 = model.qpos0.copy()
    for name, adr in zip(names, qpos_adr, strict=True):
        qpos0[adr] = math.radians(INITIAL_JOINT_DEG[joint_type(name)])
    # Torso height such that the lowest foot sphere clears z = 0 by STANDING_CLEARANCE_M.
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.qpos[2] = 0.0
    mujoco.mj_kinematics(model, data)
    lowest = min(float(data.geom_xpos[g, 2]) for ids in foot_geoms for g in ids) - FOOT_SPHERE_RADIUS_M
    qpos0[2] = -lowest + STANDING_CLEARANCE_M
    return ModelIndex(
        joint_names=names,
        qpos_adr=np.asarray(qpos_adr),
        dof_adr=np.asarray(model.jnt_dofadr[jids]),
        joint_range_rad=np.asarray(model.jnt_range[jids]).copy(),
        foot_body_ids=foot_bodies,  # type: ignore[arg-type]
        foot_geom_ids=foot_geoms,  # type: ignore[arg-type]
        touch_adr=touch,
        torso_body_id=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso"),
        initial_qpos=qpos0,
        initial_torso_height_m=float(qpos0[2]),
    )
