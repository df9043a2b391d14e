"""The report's gait clips: one short animated WebP per mode on flat ground, and one on a relief level.

``armswing clips --config FILE --policies-dir DIR --walk-check-summary FILE --relief-ladder FILE --out-dir DIR``
(the ``clips`` rule; outputs beside the report, ``results/report/``, released with it):

- the seed of each mode is the one CI's guard picks (:func:`armswing.resultset.guard_seed` on walk-check's
  ``summary.json``): of the seeds that pass walk-check, the one that walks from the most start states;
- ``clip_{mode}_flat.webp``: walk-check's flat rollout of that seed (reset seed = policy seed), the
  ``clips.duration_s`` from ``clips.start_s`` on (the steady state);
- ``clip_{mode}_relief.webp``: the relief-ladder rollout of that seed (``evaluate.relief_ladder_m``, the
  stability measure's rollout) at the lowest level where it covers ``walk_check.rough_distance_m`` on some
  terrain seed, on the first such terrain seed; when it covers none, the lowest level's first terrain seed,
  labelled as a fall;
- ``clips.json``: what each clip shows (mode, seed, terrain, level, distance, window, size), for the report.

Every rollout is :func:`armswing.gait.rollout_policy`'s, with its states recorded; frames are rendered in a
child process (:mod:`armswing.report.clip_render`), never beside torch.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from armswing.config import load_config, runs
from armswing.gait import rollout_policy
from armswing.io import atomic_write
from armswing.resultset import guard_seed


def relief_choice(ladder_rows: list[dict[str, Any]], mode: str, seed: int) -> dict[str, Any] | None:
    """The relief rollout a clip shows for (``mode``, ``seed``), from the relief ladder's rows (``covers``,
    ``rms_m``, ``terrain_index``, ``terrain_seed``): the lowest level at which it covers 20 m on some terrain
    seed, and there the lowest terrain index; when it covers none, the lowest level's lowest terrain index.
    None when the ladder holds no row of it."""
    mine = [r for r in ladder_rows if r["mode"] == mode and int(r["seed"]) == seed]
    if not mine:
        return None
    covered = [r for r in mine if r["covers"]]
    pick = min(covered or mine, key=lambda r: (float(r["rms_m"]), int(r["terrain_index"])))
    return {"rms_m": float(pick["rms_m"]), "terrain_index": int(pick["terrain_index"]),
            "terrain_seed": int(pick["terrain_seed"]), "covers": bool(covered)}


def clip_window(n_states: int, dt: float, start_s: float, duration_s: float, fps: float) -> list[int]:
    """Indices of the states a clip shows: every ``round(1 / (fps·dt))``-th from ``start_s``, for ``duration_s``;
    a rollout shorter than that shows its last ``duration_s`` (all of it, when it fell sooner)."""
    stride = max(1, int(round(1.0 / (fps * dt))))
    length = int(round(duration_s / dt))
    start = max(0, min(int(round(start_s / dt)), n_states - length))
    idx = list(range(start, min(n_states, start + length), stride))
    return idx if len(idx) >= 2 else list(range(n_states))[-2:] or [0]


def render_clip(states: np.ndarray, mode: str, terrain: str, terrain_seed: int, env_kwargs: dict, clips: dict,
                out: Path) -> None:
    """Render ``states`` (frames, nq) to ``out`` (animated WebP) in a child process."""
    with tempfile.TemporaryDirectory() as tmp:
        npz = Path(tmp) / "states.npz"
        np.savez(npz, qpos=states)
        cmd = [sys.executable, "-m", "armswing.report.clip_render", "--states", str(npz), "--mode", mode,
               "--terrain", terrain, "--terrain-seed", str(terrain_seed), "--env-kwargs", json.dumps(env_kwargs),
               "--width", str(clips["width"]), "--height", str(clips["height"]), "--fps", str(clips["fps"]),
               "--quality", str(clips["quality"]), "--out", str(out)]
        subprocess.run(cmd, check=True, env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})


def _clip(policy, mode: str, seed: int, terrain: str, terrain_seed: int, env_kwargs: dict, config: dict,
          horizon_s: float, stop_at_y_m: float | None, out: Path) -> dict[str, Any]:
    clips = config["clips"]
    r, states = rollout_policy(policy, mode, seed, terrain, terrain_seed, env_kwargs, horizon_s, stop_at_y_m=stop_at_y_m,
                               record_states=True, contact_debounce_s=config["metrics"]["contact_debounce_s"])
    dt = float(env_kwargs.get("control_dt_s", 0.025))
    idx = clip_window(len(states), dt, clips["start_s"], clips["duration_s"], clips["fps"])
    render_clip(states[idx], mode, terrain, terrain_seed, env_kwargs, clips, out)
    step = idx[1] - idx[0] if len(idx) > 1 else 1  # the window ends one frame step after its last frame
    return {"file": out.name, "frames": len(idx), "from_s": round(idx[0] * dt, 3), "to_s": round((idx[-1] + step) * dt, 3),
            "fell": r.fell, "termination_reason": r.termination_reason, "rollout_s": round(r.duration_s, 3),
            "distance_m": round(r.distance_m, 2), "mean_vy_mps": round(r.mean_vy_mps, 3), "bytes": out.stat().st_size}


def make_clips(config: dict, policies_dir: Path, summary: dict, ladder_rows: list[dict[str, Any]], out_dir: Path,
               log=print) -> dict[str, Any]:
    """Render every mode's clips into ``out_dir``; return ``clips.json``'s content."""
    from armswing.agent.policy import load_policy

    crit = config["walk_check"]
    out: dict[str, Any] = {"settings": dict(config["clips"]), "camera": "side (tracks the torso from the robot's left)",
                           "modes": {}}
    pairs = runs(config)
    for mode in config["modes"]:
        available = [s for m, s in pairs if m == mode and (policies_dir / m / f"seed{s}" / "policy.pt").is_file()]
        seed, walked = guard_seed(summary, mode, available)
        if seed is None:
            continue
        policy = load_policy(policies_dir / mode / f"seed{seed}" / "policy.pt")
        env = dict(config["env"])
        rec: dict[str, Any] = {"seed": seed, "passes_walk_check": walked,
                               "walks_from": summary.get("robustness", {}).get("flat_walks_from", {}).get(mode, {}).get(str(seed)),
                               "start_states": len(summary.get("robustness", {}).get("reset_seeds", []))}
        horizon = config["clips"]["start_s"] + config["clips"]["duration_s"]
        rec["flat"] = _clip(policy, mode, seed, "flat", 0, env, config, horizon, None, out_dir / f"clip_{mode}_flat.webp")
        relief = relief_choice(ladder_rows, mode, seed)
        if relief is not None:
            rough_env = {**env, "terrain_rms_height_m": relief["rms_m"]}
            rec["relief"] = {**relief, **_clip(policy, mode, seed, "rough", relief["terrain_seed"], rough_env, config,
                                               crit["rough_max_s"], crit["rough_distance_m"],
                                               out_dir / f"clip_{mode}_relief.webp")}
        log(f"clips {mode} seed {seed}: flat {rec['flat']['bytes'] / 1e3:.0f} kB"
            + (f", relief {1000 * relief['rms_m']:g} mm terrain {relief['terrain_seed']} "
               f"{rec['relief']['bytes'] / 1e3:.0f} kB (covers: {relief['covers']})" if relief else ", no relief ladder row"))
        out["modes"][mode] = rec
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing clips", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--policies-dir", required=True, type=Path, help="{mode}/seed{s}/policy.pt")
    parser.add_argument("--walk-check-summary", required=True, type=Path, help="walk-check's summary.json")
    parser.add_argument("--relief-ladder", required=True, type=Path, help="the gathered relief_ladder.parquet")
    parser.add_argument("--out-dir", required=True, type=Path)
    args = parser.parse_args(argv)
    import pandas as pd

    config = load_config(args.config)
    summary = json.loads(args.walk_check_summary.read_text())
    ladder = pd.read_parquet(args.relief_ladder).to_dict("records")
    doc = make_clips(config, args.policies_dir, summary, ladder, args.out_dir)
    atomic_write(args.out_dir / "clips.json", lambda tmp: tmp.write_text(json.dumps(doc, indent=2) + "\n"))
    print(f"armswing clips: wrote {len(doc['modes'])} modes' clips to {args.out_dir}", file=sys.stderr)
    return 0
