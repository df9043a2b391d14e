"""The feet's tangent-plane contact with rough ground (DEVIATIONS D-walk-15)."""

import mujoco
import numpy as np

from armswing.sim import model as M
from armswing.sim.core import WalkerCore
from armswing.sim.params import EnvParams
from armswing.sim.terrain import HeightmapMeta, TangentPlanes


def _meta(rows, cols, res=0.1):
    return HeightmapMeta(resolution_m=res, y_min_m=-1.0, x_min_m=-0.5, length_m=(rows - 1) * res,
                         width_m=(cols - 1) * res, flat_until_y_m=0.0, rough_from_y_m=0.0, n_features=0)


class _Data:  # the two MjData arrays TangentPlanes writes, and the one it reads
    def __init__(self, spheres):
        self.geom_xpos = np.asarray(spheres, dtype=float)
        self.mocap_pos = np.zeros((len(spheres), 3))
        self.mocap_quat = np.tile([1.0, 0.0, 0.0, 0.0], (len(spheres), 1))


def test_a_sloped_map_gives_its_plane_worked_by_hand():
    # h = 0.1 x + 0.2 y on a 0.1 m grid: the height, the slope and the normal are exact anywhere
    meta = _meta(21, 11)
    y = meta.y_min_m + 0.1 * np.arange(21)[:, None]
    x = meta.x_min_m + 0.1 * np.arange(11)[None, :]
    planes = TangentPlanes(0.1 * x + 0.2 * y, meta, [0, 1], [1, 0])
    data = _Data([[0.13, 0.27, 0.5], [-0.21, 0.04, 0.3]])
    planes.place(data)
    # sphere 0 → mocap 1: h = 0.1·0.13 + 0.2·0.27 = 0.067; sphere 1 → mocap 0: h = −0.021 + 0.008 = −0.013
    np.testing.assert_allclose(data.mocap_pos[1], [0.13, 0.27, 0.067], atol=1e-12)
    np.testing.assert_allclose(data.mocap_pos[0], [-0.21, 0.04, -0.013], atol=1e-12)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, data.mocap_quat[0])
    # the plane's z axis is the surface normal (−0.1, −0.2, 1)/√1.05
    np.testing.assert_allclose(rot.reshape(3, 3)[:, 2], np.array([-0.1, -0.2, 1.0]) / np.sqrt(1.05), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(data.mocap_quat, axis=1), 1.0)


def test_outside_the_map_the_edge_holds():
    meta = _meta(3, 3)
    planes = TangentPlanes(np.arange(9.0).reshape(3, 3), meta, [0], [0])
    h, _, _ = planes.surface(np.array([5.0, -5.0]), np.array([5.0, -5.0]))
    np.testing.assert_allclose(h, [8.0, 0.0])  # the corners (last row, last column) and (0, 0)


def test_the_planes_follow_the_height_field_mujoco_draws():
    core = WalkerCore(1, "normal", "rough", 2, EnvParams())
    m, d = core.model, core.data(0)
    mujoco.mj_forward(m, d)
    rng = np.random.default_rng(0)
    geom = np.zeros(1, dtype=np.int32)
    for _ in range(50):
        x, y = rng.uniform(-1.4, 1.4), rng.uniform(2.0, 40.0)
        dist = mujoco.mj_ray(m, d, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geom)
        h, _, _ = core.tangent_planes.surface(np.array([x]), np.array([y]))
        # MuJoCo triangulates each cell, the planes interpolate it bilinearly: < 1 mm apart at 2 cm RMS
        assert abs((1.0 - dist) - h[0]) < 1e-3


def test_feet_touch_only_their_planes_and_the_body_the_height_field():
    core = WalkerCore(1, "normal", "rough", 0, EnvParams())
    m = core.model
    core.reset_member(0, np.random.default_rng(0))
    spheres = {int(g) for ids in core.index.foot_geom_ids for g in ids}
    planes = {m.geom(M.foot_plane_name(s, i)).id for s in ("right", "left") for i in range(6)}
    seen = 0
    for _ in range(80):  # zero action: the robot settles, steps back and falls onto the ground
        core.physics_step(np.array([0]), np.zeros((1, core.act_dim)) + core._ctrl_offset)
        d = core.data(0)  # the contacts of the last substep (a persistent core)
        for c in d.contact[: d.ncon]:
            pair = {int(c.geom1), int(c.geom2)}
            if pair & spheres:
                assert pair & planes, "a foot sphere touched something other than its tangent plane"
                seen += 1
    assert seen > 0
    assert m.geom("floor").contype == 2  # the height field: body segments only


def _bilinear(a, meta, x, y):
    """The textbook bilinear interpolation of one map, clamped at its edges, one point at a time."""
    rows, cols = a.shape
    u = min(max((x - meta.x_min_m) / meta.resolution_m, 0.0), cols - 1)
    v = min(max((y - meta.y_min_m) / meta.resolution_m, 0.0), rows - 1)
    j, i = min(int(u), cols - 2), min(int(v), rows - 2)
    fu, fv = u - j, v - i
    return ((1 - fv) * (1 - fu) * a[i, j] + (1 - fv) * fu * a[i, j + 1] + fv * (1 - fu) * a[i + 1, j]
            + fv * fu * a[i + 1, j + 1])


def test_the_planes_are_the_textbook_interpolation_bit_for_bit():
    # one gather of (h, ∂h/∂x, ∂h/∂y) per sphere gives the same bits as three separate interpolations
    # (the same operations in the same order), inside the map, at its edges and outside it
    heights, meta = M.ground_heights("rough", 1)
    rng = np.random.default_rng(5)
    planes = TangentPlanes(heights, meta, np.arange(12), np.arange(12)[::-1])
    x_max = meta.x_min_m + (heights.shape[1] - 1) * meta.resolution_m
    y_max = meta.y_min_m + (heights.shape[0] - 1) * meta.resolution_m
    for _ in range(200):
        spheres = np.column_stack([rng.uniform(meta.x_min_m - 0.5, x_max + 0.5, 12),
                                   rng.uniform(meta.y_min_m - 0.5, y_max + 0.5, 12), rng.uniform(0, 1, 12)])
        spheres[0, :2] = meta.x_min_m, meta.y_min_m  # a grid node exactly, and the far corner
        spheres[1, :2] = x_max, y_max
        data = _Data(spheres)
        planes.place(data)
        for k, (x, y, _) in enumerate(spheres):
            h, hx, hy = (_bilinear(a, meta, x, y) for a in (planes.h, planes.dh_dx, planes.dh_dy))
            m = planes.mocap[k]
            assert data.mocap_pos[m].tolist() == [x, y, h]
            norm = np.sqrt(1.0 + hx * hx + hy * hy)
            q = np.array([1.0 + 1.0 / norm, hy / norm, -hx / norm, 0.0])
            np.testing.assert_allclose(data.mocap_quat[m], q / np.linalg.norm(q), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(data.geom_xpos, spheres)  # the sphere positions are only read


def test_a_flat_map_is_exactly_the_plane(monkeypatch):
    # the same random actions on the plane and on a zero-height map touched through tangent planes:
    # bit-identical while only the feet touch the ground (the robot falls at step ~75; its body then
    # meets the height field itself, which is not a plane)
    plane = WalkerCore(1, "normal", "flat", 0, EnvParams())
    heights, meta = M.ground_heights("rough", 0)
    zero = np.zeros_like(heights)
    zero.setflags(write=False)
    monkeypatch.setattr(M, "ground_heights", lambda terrain, seed, **kw: (zero, meta))  # rough 0 levelled
    flat_map = WalkerCore(1, "normal", "rough", 0, EnvParams())
    assert flat_map.tangent_planes is not None and plane.tangent_planes is None
    rng = np.random.default_rng(3)
    for core in (plane, flat_map):
        core.reset_member(0, np.random.default_rng(1))
    for _ in range(60):
        a = rng.uniform(-0.3, 0.3, (1, plane.act_dim))
        for core in (plane, flat_map):
            core.physics_step(np.array([0]), core.action_to_ctrl(a))
        np.testing.assert_array_equal(flat_map.qpos[0], plane.qpos[0])
    assert plane.qpos[0, 2] > 1.0  # still standing: the comparison covered foot contacts only


def test_one_height_map_per_env(monkeypatch):
    import inspect

    from armswing.sim import terrain as T

    params = inspect.signature(M.ground_heights).parameters
    assert set(M.GROUND_KEYWORDS) == {k for k, v in params.items() if v.kind is v.KEYWORD_ONLY}
    calls = []
    make = T.make_heightmap
    monkeypatch.setattr(T, "make_heightmap", lambda *a, **k: calls.append(a) or make(*a, **k))
    M._cached_ground.cache_clear()
    core = WalkerCore(1, "normal", "rough", 987, EnvParams())
    assert calls == [(987,)]  # build_mjcf and the tangent planes share one map
    assert not core.tangent_planes.h.flags.writeable
    M._cached_ground.cache_clear()
