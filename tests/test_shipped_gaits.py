"""CI's guard of the science (D-pipeline-6): the shipped gaits still walk with the current code.

For each mode, the released set (``paper/results/``) names its walking seeds and from how many other
start states each walks (``walk_check/summary.json``). The guard is the seed that walks from the most
of them (ties: the lower seed), so a CPU whose last bits differ is least likely to tip it over. Its
shipped ``policy.pt`` is rolled out on flat ground for walk-check's 20 s with today's ``config.yaml`` and
code, and must meet walk-check's criterion. Where the set ships the seed's flat evaluation Parquet, the
rollout must also be bit-identical to it: on the CPU type the set was evaluated on, or on another that
gives the same bits (the 2026-12-18 machines and the 2026-12-25 one, flags 78b0b3f376ee, do); where
another CPU type's bits differ it skips, saying so. A mode none
of whose shipped seeds walked is guarded by that evaluation alone (its walk test skips, saying so).
A change that breaks a gait fails here, naming the mode and the seed.

On every CPU type, bits equal or not, the rollout's first :data:`EARLY_WINDOW_S` s must also stay within
:data:`EARLY_TOLERANCE` of that evaluation (torso position, m; joint angles, rad; the largest difference
over the window). The tolerance comes from a stand-in for a last-bit CPU difference: the same rollout from
a start state moved by a few ulps spreads by at most 5e-13 over the window, while a 40 % change of the
leg damping moves it by at least 0.05 (paper/notebook/pipeline.md#d-pipeline-7, D-pipeline-7). So a subtle change of the
dynamics fails here even where the bit-identity check has to skip.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from armswing.agent.policy import load_policy
from armswing.analysis.evaluate import evaluate, make_env, rollout
from armswing.config import load_config
from armswing.gait import flat_passes, min_speed_mps, rollout_policy
from armswing.provenance import machine
from armswing.resultset import guard_seed, read_manifest, sha256
from armswing.sim import model as model_mod

REPO = Path(__file__).resolve().parents[1]
RELEASE = REPO / "paper" / "results"
MODES = ("normal", "anti_normal", "fixed")
#: the tolerance check's window: the rollout's first seconds, against the shipped flat evaluation's
EARLY_WINDOW_S = 2.0
#: the largest difference allowed over that window, per group of columns. A start state moved by 1-4 ulps
#: (the stand-in for a last-bit CPU difference) spread the three guard seeds by at most 5.0e-13 m and
#: 4.8e-13 rad over 2 s; a 40 % change of the leg damping moved them by at least 0.052 m and 0.41 rad,
#: a 4 % change by 0.029 m and 0.27 rad (paper/notebook/pipeline.md#d-pipeline-7). 1e-6 is 2000 times the first
#: and over 10^4 times below the others.
EARLY_TOLERANCE = {"torso_m": 1e-6, "joint_rad": 1e-6}

pytestmark = pytest.mark.shipped


def shipped_guard_seed(summary: dict, mode: str, release: Path = RELEASE) -> tuple[int | None, bool]:
    """The shipped seed of ``mode`` that guards it, and whether it walked when shipped: ``resultset.guard_seed``
    (the one home of the choice, which the report's clips use too) over the seeds the set ships."""
    shipped = [int(p.parent.name.removeprefix("seed")) for p in (release / "train" / mode).glob("seed*/policy.pt")]
    return guard_seed(summary, mode, shipped)


@pytest.fixture(scope="module")
def shipped():
    if not (RELEASE / "MANIFEST").is_file():
        pytest.skip(f"no released result set at {RELEASE} (MANIFEST missing): nothing to guard until "
                    "`snakemake --cores 2 release` ships one")
    header, files = read_manifest(RELEASE / "MANIFEST")
    summary = json.loads((RELEASE / "walk_check" / "summary.json").read_text())
    return {"header": header, "files": files, "summary": summary, "config": load_config(REPO / "config.yaml")}


def test_manifest_lists_every_file_of_the_set_with_its_sha256(shipped):
    on_disk = {p.relative_to(RELEASE).as_posix() for p in RELEASE.rglob("*") if p.is_file() and p.name != "MANIFEST"}
    assert on_disk == set(shipped["files"]), "MANIFEST and paper/results/ disagree on the files"
    wrong = [rel for rel, digest in shipped["files"].items() if sha256(RELEASE / rel) != digest]
    assert wrong == [], f"files changed since the release (sha256 differs): {wrong}"
    assert shipped["header"]["size_mb"] <= shipped["config"]["release_max_mb"]


@pytest.mark.parametrize("mode", MODES)
def test_shipped_gait_still_walks_20_s_on_flat_ground(shipped, mode):
    seed, walked = shipped_guard_seed(shipped["summary"], mode)
    if seed is None:
        pytest.skip(f"{mode}: the set ships no policy of this mode")
    if not walked:
        pytest.skip(f"{mode}: no shipped seed passed walk-check when released (seed {seed} is guarded by its "
                    "bit-identical evaluation only)")
    config = shipped["config"]
    crit = config["walk_check"]
    policy = load_policy(RELEASE / "train" / mode / f"seed{seed}" / "policy.pt")
    r, _ = rollout_policy(policy, mode, seed, "flat", 0, dict(config["env"]), crit["flat_horizon_s"],
                          contact_debounce_s=config["metrics"]["contact_debounce_s"])
    assert flat_passes(r, crit), (
        f"shipped policy {mode} seed {seed} no longer walks with this code: fell={r.fell} "
        f"({r.termination_reason or 'no termination'}) after {r.duration_s:.2f} of {crit['flat_horizon_s']} s, "
        f"V_y {r.mean_vy_mps:.3f} m/s (bound {min_speed_mps(crit, mode)}), |X| {r.mean_abs_x_m:.3f} m "
        f"(bound {crit['max_mean_abs_x_m']}), alternation {r.alternation:.2f}, "
        f"arm-leg phase corr R {r.arm_phase_corr_right:.2f}, L {r.arm_phase_corr_left:.2f}")


@pytest.mark.parametrize("mode", MODES)
def test_shipped_flat_evaluation_is_bit_identical(shipped, mode, tmp_path):
    seed, theirs = _guard_eval(shipped, mode)
    here, there = machine(), shipped["header"]["release_machine"]
    same_cpu = (here["cpu"], here["cpu_flags_sha256"]) == (there["cpu"], there["cpu_flags_sha256"])
    config = shipped["config"]
    policy = load_policy(RELEASE / "train" / mode / f"seed{seed}" / "policy.pt")
    out = evaluate(config, policy, mode, "flat", tmp_path / "flat.parquet", seed)
    ours = pd.read_parquet(out)
    equal = len(ours) == len(theirs) and ours.equals(theirs)
    if not equal and not same_cpu:  # another CPU type may differ in the last bits (D-agent-18)
        pytest.skip(f"evaluated on {there['cpu']} (flags {there['cpu_flags_sha256']}), this is {here['cpu']} "
                    f"(flags {here['cpu_flags_sha256']}) and the bits differ: a CPU difference or a change of the "
                    "dynamics (bench/perf/reference_hash.py tells which; the tolerance check of the first "
                    f"{EARLY_WINDOW_S} s still runs)")
    assert len(ours) == len(theirs), f"shipped policy {mode} seed {seed}: {len(ours)} steps, shipped {len(theirs)}"
    pd.testing.assert_frame_equal(ours, theirs, check_exact=True,
                                  obj=f"flat evaluation of shipped policy {mode} seed {seed}")


def early_columns(frame: pd.DataFrame) -> dict[str, list[str]]:
    """The columns the tolerance check compares: torso position (m) and the active joints' angles (rad)."""
    return {"torso_m": ["x_m", "y_m", "z_m"],
            "joint_rad": [c for c in frame.columns if c.startswith("q_") and c.endswith("_rad")]}


def early_rollout(config: dict, policy, mode: str, window_s: float = EARLY_WINDOW_S, wrap=None) -> pd.DataFrame:
    """The flat evaluation's first ``window_s`` seconds (the rows ``evaluate`` writes), with today's code;
    ``wrap`` (a Gymnasium wrapper class, or None) wraps the environment (the notebook's ulp stand-in)."""
    env = make_env(config, mode, "flat", -1)
    env = wrap(env) if wrap is not None else env
    try:
        steps = int(round(window_s / float(env.unwrapped.dt)))
        return rollout(env, policy, mode, steps)[0]
    finally:
        env.close()


def early_deviation(ours: pd.DataFrame, theirs: pd.DataFrame) -> dict[str, float]:
    """The largest absolute difference per column group over ``ours``' rows (inf where a column of
    ``theirs`` is missing, or ``theirs`` is shorter: a rollout that now ends at another step)."""
    n = len(ours)
    out = {}
    for group, cols in early_columns(theirs).items():
        if len(theirs) < n or not set(cols) <= set(ours.columns):
            out[group] = float("inf")
            continue
        diff = ours[cols].to_numpy(float) - theirs[cols].iloc[:n].to_numpy(float)
        out[group] = float(abs(diff).max()) if diff.size else 0.0
    return out


def early_mismatch(config: dict, mode: str, seed: int, shipped_eval: pd.DataFrame) -> str | None:
    """None when the shipped policy's first :data:`EARLY_WINDOW_S` s stay within :data:`EARLY_TOLERANCE`
    of its shipped flat evaluation, else a message naming the mode, seed and the largest differences."""
    policy = load_policy(RELEASE / "train" / mode / f"seed{seed}" / "policy.pt")
    ours = early_rollout(config, policy, mode)
    expected = int(round(EARLY_WINDOW_S / float(config["env"]["control_dt_s"])))
    dev = early_deviation(ours, shipped_eval)
    over = {g: d for g, d in dev.items() if not d <= EARLY_TOLERANCE[g]}
    if len(ours) == min(expected, len(shipped_eval)) and not over:
        return None
    return (f"shipped policy {mode} seed {seed}: the first {EARLY_WINDOW_S} s ({len(ours)} steps, shipped "
            f"{min(expected, len(shipped_eval))}) differ from the shipped flat evaluation by "
            + ", ".join(f"{g} {d:.3g} (tolerance {EARLY_TOLERANCE[g]:g})" for g, d in dev.items())
            + ": a change of the dynamics, larger than a last-bit CPU difference")


def _guard_eval(shipped, mode: str) -> tuple[int, pd.DataFrame]:
    seed, _ = shipped_guard_seed(shipped["summary"], mode)
    if seed is None:
        pytest.skip(f"{mode}: the set ships no policy of this mode")
    rel = f"eval/{mode}/seed{seed}/flat.parquet"
    if rel not in shipped["files"]:
        pytest.skip(f"the set does not ship {rel} (over release_max_mb)")
    return seed, pd.read_parquet(RELEASE / rel)


@pytest.mark.parametrize("mode", MODES)
def test_shipped_flat_evaluation_starts_within_tolerance(shipped, mode):
    seed, theirs = _guard_eval(shipped, mode)
    message = early_mismatch(shipped["config"], mode, seed, theirs)
    assert message is None, message


@pytest.mark.parametrize("mode", MODES)
def test_tolerance_check_fails_a_40_percent_change_of_the_leg_damping(shipped, mode, monkeypatch):
    """LEG_DAMPING_NMS_PER_RAD 2.5 → 3.5, which the walk test lets through on every mode (issue 40): the
    tolerance check alone, with no bit comparison, names it."""
    seed, theirs = _guard_eval(shipped, mode)
    assert model_mod.LEG_DAMPING_NMS_PER_RAD == 2.5
    monkeypatch.setattr(model_mod, "LEG_DAMPING_NMS_PER_RAD", 3.5)
    message = early_mismatch(shipped["config"], mode, seed, theirs)
    assert message is not None and f"{mode} seed {seed}" in message
