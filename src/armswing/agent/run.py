"""``armswing train``: one training run (mode × seed) with its restarts (``train.walk_restarts``,
D-walk-23), its outputs (policy.pt, learning_curve.parquet, provenance.json) and the CLI.
"""

from __future__ import annotations

import argparse
import json
import logging
import platform
import sys
import time
from collections.abc import Callable
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from armswing.agent.checkpoint import load_checkpoint, note_segment, save_checkpoint
from armswing.agent.networks import get_flat_params
from armswing.agent.policy import save_policy
from armswing.agent.population import EnvFactory, make_batch_walker
from armswing.agent.schedules import episode_cap_at
from armswing.agent.trainer import ALGORITHMS, CURVE_COLUMNS, MODES, Trainer
from armswing.io import atomic_write
from armswing.provenance import git_state, machine

log = logging.getLogger("armswing.train")


def provenance(config: dict, command: list[str], git: dict) -> dict:
    """git SHA, dirty flag (``git``: the state the process started from, read then, because a later
    checkout does not change the code it runs), package versions, the resolved config, the command
    and the machine (its CPU decides the last bits, D-agent-18)."""
    versions = {}
    for pkg in ("armswing", "torch", "numpy", "mujoco", "gymnasium", "pandas", "pyarrow"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "git_sha": git["sha"], "git_dirty": git["dirty"],
        "python": platform.python_version(), "packages": versions, "config": config, "command": command,
        "machine": machine(),
    }


def curve_frame(rows: list[dict]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=list(CURVE_COLUMNS))
    df = df.astype({c: "float64" for c in CURVE_COLUMNS if c not in ("generation", "env_steps")})
    return df.astype({"generation": "int64", "env_steps": "int64"})


#: the run's own log, in its checkpoint folder: every line of every process that trained the run
RUN_LOG_NAME = "train.log"


class _RunLogHandler(logging.FileHandler):
    """A FileHandler that makes its folder when it first writes."""

    def _open(self):
        Path(self.baseFilename).parent.mkdir(parents=True, exist_ok=True)
        return super()._open()


def _setup_logging(log_path: Path | None, progress: bool, run_log: Path) -> list[logging.Handler]:
    """Log to stderr (``progress``), to ``log_path`` and to ``run_log``, the run's log in its checkpoint
    folder. A resumed run first writes ``run_log``'s earlier lines to stderr, so that a log that the
    caller starts afresh (the train rule's ``> {log}``) still holds the whole run."""
    handlers: list[logging.Handler] = []
    if progress:
        if run_log.is_file() and run_log.stat().st_size:
            sys.stderr.write(f"--- the earlier lines of this run, from {run_log} ---\n{run_log.read_text()}"
                             "--- this process ---\n")
        handlers.append(logging.StreamHandler(sys.stderr))
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path))
    handlers.append(_RunLogHandler(run_log, delay=True))  # no folder, no file until the run logs a line
    for h in handlers:
        h.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
        log.addHandler(h)
    log.setLevel(logging.INFO)
    log.propagate = False
    return handlers


#: generations whose wall times set the progress line's pace
ETA_WINDOW = 20


def eta_s(next_generation: int, total: int, recent_s: list[float], train: dict) -> float:
    """Seconds left at the recent pace: the mean of the last :data:`ETA_WINDOW` generations' wall times
    for each generation to come, scaled by the episode cap it trains with (``train.late_episode_steps``
    from ``train.late_episode_from_generation`` on, D-walk-21), since a generation's time follows its
    episodes' length. A guess: a run whose gait is not yet found has short episodes, so this is low."""
    if not recent_s:
        return 0.0
    pace = sum(recent_s[-ETA_WINDOW:]) / len(recent_s[-ETA_WINDOW:])
    caps = (train["max_episode_steps"], train.get("late_episode_steps") or 0,
            train.get("late_episode_from_generation") or 0)
    now = episode_cap_at(next_generation - 1, *caps)  # the cap the recent generations trained with
    return sum(pace * episode_cap_at(g, *caps) / now for g in range(next_generation, total))


def _progress_line(row: dict, generations: int, eta: float) -> str:
    return (f"gen {row['generation'] + 1}/{generations} | pop mean {row['pop_return_mean']:.3f} "
            f"max {row['pop_return_max']:.3f} | fitness {row['pop_fitness_mean']:.3f} | sac {row['sac_return']:.3f} | sigma {row['sigma']:.4f} | "
            f"steps {row['env_steps']} | ETA {time.strftime('%H:%M:%S', time.gmtime(eta))}")


#: attempt k of a run with ``train.walk_restarts`` trains with seed ``seed + ATTEMPT_SEED_STRIDE * k`` (D-walk-23)
ATTEMPT_SEED_STRIDE = 1000


def attempt_seed(seed: int, attempt: int) -> int:
    """The training seed of attempt ``attempt`` (0 = the run itself) of policy seed ``seed``."""
    return int(seed) + ATTEMPT_SEED_STRIDE * int(attempt)


def attempt_dir(folder: Path, attempt: int) -> Path:
    """Attempt ``attempt``'s checkpoint folder inside the run's: the run's own for attempt 0."""
    return Path(folder) if attempt == 0 else Path(folder) / f"attempt{attempt}"


def walk_restarts(config: dict) -> int:
    """How many fresh attempts a run may add after the first (``train.walk_restarts``, D-walk-23); 0
    under an env-step budget (``train.max_env_steps``: the ablation), which binds a run, not an attempt."""
    t = config["train"]
    restarts = int(t.get("walk_restarts", 0))
    if t["max_env_steps"]:
        return 0
    if restarts and not t["walk_probe_every"]:
        raise ValueError(f"train.walk_restarts ({restarts}) needs the walk probe: set train.walk_probe_every > 0 "
                         "(or train.walk_restarts: 0)")
    if restarts and any(int(s) >= ATTEMPT_SEED_STRIDE for s in config.get("seeds", [])):
        raise ValueError(f"train.walk_restarts > 0 trains attempt k with seed + {ATTEMPT_SEED_STRIDE}·k: seeds must be "
                         f"below {ATTEMPT_SEED_STRIDE}, got seeds {config['seeds']}")
    return restarts


def walk_abort_generation(config: dict, attempt: int, restarts: int) -> int | None:
    """The generation at which attempt ``attempt`` ends early when no walk probe of it has passed
    (``train.walk_abort_generation``, D-walk-30): only an attempt that a restart follows; None = it
    trains the whole schedule (the key at 0, or the last attempt)."""
    g = int(config["train"].get("walk_abort_generation", 0) or 0)
    return g if g and attempt < restarts else None


#: generations before ``train.return_abort``'s generation whose best returns it averages (D-walk-31)
RETURN_ABORT_WINDOW = 10


def return_abort(config: dict, attempt: int, restarts: int) -> tuple[int, float] | None:
    """(generation, min_return) of ``train.return_abort`` (D-walk-31) for attempt ``attempt``: only an
    attempt that a restart follows; None = off (generation 0, or the last attempt)."""
    rule = config["train"].get("return_abort") or {}
    g = int(rule.get("generation", 0) or 0)
    if 0 < g < RETURN_ABORT_WINDOW:
        raise ValueError(f"train.return_abort.generation ({g}) averages the {RETURN_ABORT_WINDOW} generations before "
                         f"it: allowed 0 (off) or at least {RETURN_ABORT_WINDOW}")
    return (g, float(rule.get("min_return", 0.0))) if g and attempt < restarts else None


def early_return(curve: list[dict], generation: int) -> float | None:
    """The mean of ``pop_return_max`` over the :data:`RETURN_ABORT_WINDOW` generations before
    ``generation``; None until the curve holds all of them."""
    rows = [r["pop_return_max"] for r in curve if generation - RETURN_ABORT_WINDOW <= r["generation"] < generation]
    return float(np.mean(rows)) if len(rows) == RETURN_ABORT_WINDOW else None


def attempt_rank(attempt: dict) -> tuple:
    """Best first among attempts none of whose walk probes passed: the returned policy's walk-select
    score (episodes that walk, then walk by walk-check's criterion alone, then survive, then mean distance)."""
    info = attempt["returned_policy"]
    walked = info.get("reevaluation_walk_fraction", 0.0)
    return (-walked, -info.get("reevaluation_walk_check_fraction", walked),
            -info.get("reevaluation_survived_fraction", 0.0), -info.get("reevaluation_distance_mean_m", 0.0),
            attempt["attempt"])


def snapshot_centre(trainer: Trainer) -> None:
    """Add θ_c after the last finished generation, with its observation statistics, env steps and
    trainer seconds, to ``trainer.centre_history`` (kept in the checkpoint; read, never used by the run).
    Copies only: no number of the run changes."""
    g = trainer.next_generation - 1
    if trainer.centre_history and trainer.centre_history[-1]["generation"] == g:
        return
    mean, var = trainer.obs_stats()
    trainer.centre_history.append({
        "generation": g, "env_steps": int(trainer.env_steps), "wall_s": float(trainer.wall_s),
        "params": np.array(trainer.es_centre(), copy=True),
        "obs_mean": None if mean is None else np.array(mean, copy=True),
        "obs_var": None if var is None else np.array(var, copy=True)})


def _train_attempt(config: dict, mode: str, seed: int, checkpoint_dir: Path,
                   env_factory: EnvFactory | None, on_generation: Callable[[dict], None] | None,
                   abort_at: int | None, code: dict, low_return: tuple[int, float] | None,
                   parent: dict | None = None) -> Trainer:
    """Run (or resume) one training to ``train.generations``, or to ``abort_at`` if no walk probe
    has passed by then, or to ``low_return``'s generation G if no probe has passed and the best return
    before G is below its min_return (:func:`early_return`); return the trainer."""
    trainer = Trainer(config, mode, seed, env_factory or make_batch_walker(config, mode), parent)
    state = load_checkpoint(checkpoint_dir)
    if state is not None:
        trainer.load_state_dict(state)
        log.info(f"resumed from {checkpoint_dir} at generation {trainer.next_generation}")
    trainer.segments = note_segment(trainer.segments, trainer.next_generation, machine(), code)
    if not trainer.warm_started:
        trainer.warm_start()
    every, total = config["train"]["checkpoint_every"], trainer.generations
    recent: list[float] = []

    def ends_early() -> str | None:
        """Why the attempt ends here, before ``total``, when no walk probe has passed; None: it trains on."""
        if trainer.time_to_walk is not None:
            return None
        g = trainer.next_generation
        if low_return is not None and g >= low_return[0]:
            best = early_return(trainer.curve, low_return[0])
            if best is not None and best < low_return[1]:
                return (f"no walk probe passed and the best return before generation {low_return[0]} averaged "
                        f"{best:.1f}, below train.return_abort.min_return ({low_return[1]:g})")
        if abort_at is not None and g >= abort_at:
            return f"no walk probe passed by train.walk_abort_generation ({abort_at})"
        return None

    while trainer.next_generation < total and not trainer.budget_spent() and not ends_early():
        started = time.perf_counter()
        row = trainer.run_generation()
        if (trainer.next_generation % every == 0 or trainer.next_generation == total
                or trainer.budget_spent() or ends_early()):
            snapshot_centre(trainer)
            save_checkpoint(checkpoint_dir, trainer.state_dict())
        recent = [*recent[-(ETA_WINDOW - 1):], time.perf_counter() - started]
        log.info(_progress_line(row, total, eta_s(trainer.next_generation, total, recent, config["train"])))
        if on_generation is not None:
            on_generation(row)
    reason = ends_early()
    if reason and trainer.next_generation < total:
        log.info(f"ended at generation {trainer.next_generation}: {reason}")
    if trainer.budget_spent() and trainer.next_generation < total:
        log.info(f"stopped at generation {trainer.next_generation}: train.max_env_steps "
                 f"({config['train']['max_env_steps']}) reached")
    return trainer


def run_training(
    config: dict,
    mode: str,
    seed: int,
    out_dir: Path,
    checkpoint_dir: Path | None = None,
    log_path: Path | None = None,
    progress: bool = True,
    *,
    env_factory: EnvFactory | None = None,
    on_generation: Callable[[dict], None] | None = None,
    command: list[str] | None = None,
    parent: Path | None = None,
) -> pd.DataFrame:
    """Train one run; write policy.pt, learning_curve.parquet, provenance.json into ``out_dir``.

    Resumes from ``checkpoint_dir`` (default ``results/checkpoints/{mode}/seed{seed}``) when it
    holds a checkpoint of the same config/mode/seed. ``env_factory(n, seed)`` replaces BatchWalker
    (tests); ``on_generation(row)`` is called after each generation (and its checkpoint).

    With ``train.walk_restarts`` = R > 0 (D-walk-23): a run none of whose walk probes passed is
    followed by a fresh attempt with seed ``seed + 1000·k`` (checkpoints in ``checkpoint_dir/attempt{k}``),
    up to R of them; the first attempt whose probe passed is returned, else the attempt whose returned
    policy ranks best (:func:`attempt_rank`). Its learning curve is written, every
    attempt is listed in provenance.json, and the time-to-walk counts the earlier attempts' time.
    With ``parent`` (a fixed-mode policy.pt, D-walk-33) the run is a shared-legs continuation: it trains
    with :func:`armswing.config.continuation_config` from the parent's legs (``armswing.agent.shared_legs``),
    in ``checkpoint_dir/parent-<digest of the parent's weights and statistics>``, so that a retrained
    parent never resumes an old continuation. Without it the run is from scratch (``train.init`` does not
    key it: a fixed parent is the from-scratch fixed run).
    Returns the learning curve (one row per generation).
    """
    from armswing.agent.policy import load_policy_file
    from armswing.agent.shared_legs import parent_digest
    from armswing.config import continuation_config, scratch_config, validate_config

    config = validate_config(config)
    out_dir = Path(out_dir)
    checkpoint_dir = Path(checkpoint_dir or Path("results/checkpoints") / mode / f"seed{seed}")
    parent_info, parent_data = {"from": "scratch"}, None
    if parent is not None:
        parent_data = load_policy_file(parent)
        digest = parent_digest(parent_data)
        config = validate_config(continuation_config(config))
        checkpoint_dir = checkpoint_dir / f"parent-{digest}"
        parent_info = {"from": "shared_legs", "parent": str(parent), "parent_digest": digest,
                       "parent_seed": parent_data.get("seed")}
    else:
        config = scratch_config(config)
    torch.set_num_threads(config["train"]["torch_threads"])
    code = git_state()  # the code this process runs: a checkout during the run does not change it
    handlers = _setup_logging(log_path, progress, checkpoint_dir / RUN_LOG_NAME)
    try:
        restarts = walk_restarts(config)
        results, spent_s = [], 0.0
        for k in range(restarts + 1):
            if k:
                log.info(f"attempt {k} of {restarts} more: no walk probe of attempt {k - 1} met the flat criterion; "
                         f"training afresh with seed {attempt_seed(seed, k)} in {attempt_dir(checkpoint_dir, k)}")
            trainer = _train_attempt(config, mode, attempt_seed(seed, k), attempt_dir(checkpoint_dir, k),
                                     env_factory, on_generation, walk_abort_generation(config, k, restarts), code,
                                     return_abort(config, k, restarts), parent_data)
            actor, info = trainer.select_returned_policy()
            start = trainer.initial_centre
            moved = get_flat_params(actor).numpy() - start
            info["distance_from_start_l2"] = float(np.linalg.norm(moved))  # from the written law, under shared legs
            info["start_norm_l2"] = float(np.linalg.norm(start))
            score = (f"walked {info['reevaluation_walk_fraction']:.0%} of {info['reevaluation_episodes']} flat "
                     f"rollouts ({info['reevaluation_walk_check_fraction']:.0%} by walk-check's criterion alone), "
                     f"survived {info['reevaluation_survived_fraction']:.0%}" if info["method"] == "walk"
                     else f"re-evaluated mean return {info['reevaluation_return_mean']:.3f}")
            log.info(f"returned policy{f' of attempt {k}' if restarts else ''}: {info['chosen']} "
                     f"(generation {info['generation']}), {score}")
            ttw = trainer.time_to_walk
            if restarts and ttw is not None:  # the time-to-walk counts the earlier attempts' time
                ttw = {**ttw, "attempt": k, "attempt_wall_s": ttw["wall_s"], "wall_s": spent_s + ttw["wall_s"]}
            record = {"attempt": k, "seed": attempt_seed(seed, k), "checkpoint_dir": str(attempt_dir(checkpoint_dir, k)),
                      "generations": trainer.next_generation, "wall_s": trainer.wall_s, "env_steps": trainer.env_steps,
                      "probe_passes": int(sum(r.get("probe_walks") == 1.0 for r in trainer.curve)),
                      "segments": trainer.segments,
                      "time_to_walk": ttw, "returned_policy": {key: v for key, v in info.items() if key != "candidates"}}
            results.append({"record": record, "actor": actor, "info": info, "curve": curve_frame(trainer.curve),
                            "obs_stats": trainer.returned_obs_stats})
            spent_s += trainer.wall_s
            del trainer
            if ttw is not None:
                break
        # the loop stops at the first attempt that walked, so only the last can have
        chosen = (results[-1] if results[-1]["record"]["time_to_walk"] is not None
                  else min(results, key=lambda r: attempt_rank(r["record"])))
        k = chosen["record"]["attempt"]
        if restarts:
            log.info(f"returned attempt {k} (seed {attempt_seed(seed, k)}) of the {len(results)} trained: "
                     + ("its walk probe passed" if chosen["record"]["time_to_walk"] else
                        "no attempt's walk probe passed; the best walk-select score"))
        actor, info, curve = chosen["actor"], dict(chosen["info"]), chosen["curve"]
        if restarts:
            info["attempt"], info["training_seed"] = k, attempt_seed(seed, k)
        obs_mean, obs_var = chosen["obs_stats"]
        save_policy(out_dir / "policy.pt", actor, obs_mean, obs_var, mode, seed, config["env"], info)
        atomic_write(out_dir / "learning_curve.parquet", lambda p: curve.to_parquet(p, index=False))
        prov = provenance(config, command or ["run_training", mode, str(seed)], code)
        prov["returned_policy"] = info
        prov["init"] = parent_info
        prov["time_to_walk"] = chosen["record"]["time_to_walk"]
        prov["segments"] = chosen["record"]["segments"]  # who trained the returned attempt, from which generation
        prov["wall_s_all_attempts"] = spent_s  # every attempt's trainer seconds (one attempt: its own)
        if restarts:
            prov["attempts"] = [r["record"] for r in results]
        atomic_write(out_dir / "provenance.json", lambda p: p.write_text(json.dumps(prov, indent=2, default=str)))
        return curve
    finally:
        for h in handlers:
            log.removeHandler(h)
            h.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing train", description=__doc__.split("\n")[0])
    parser.add_argument("--config", required=True, type=Path)
    parser.add_argument("--mode", required=True, choices=MODES)
    parser.add_argument("--seed", required=True, type=int)
    parser.add_argument("--out", required=True, type=Path, help="folder for policy.pt, learning_curve.parquet, provenance.json")
    parser.add_argument("--checkpoint-dir", type=Path, default=None)
    parser.add_argument("--log", type=Path, default=None)
    parser.add_argument("--parent", type=Path, default=None,
                        help="a fixed-mode policy.pt: continue from its legs (train.init shared_legs, D-walk-33)")
    parser.add_argument("--algorithm", choices=ALGORITHMS, default=None,
                        help="override agent.algorithm (the ablation runs; default: the config's)")
    parser.add_argument("--max-env-steps", type=int, default=None,
                        help="override train.max_env_steps (the ablation's equal env-step budget)")
    parser.add_argument("--generations", type=int, default=None,
                        help="override train.generations (the ablation's cap, so that the env-step budget binds)")
    parser.add_argument("--no-late-episodes", action="store_true",
                        help="switch train.late_episode_steps off (the ablation: every algorithm at the base cap)")
    args = parser.parse_args(argv)
    from armswing.config import load_config, validate_config, with_run_overrides

    config = load_config(args.config)
    if (args.algorithm is not None or args.max_env_steps is not None or args.generations is not None
            or args.no_late_episodes):
        config = validate_config(with_run_overrides(config, algorithm=args.algorithm,
                                                    max_env_steps=args.max_env_steps,
                                                    generations=args.generations,
                                                    late_episodes=not args.no_late_episodes))
    command = ["armswing", "train", *(sys.argv[2:] if argv is None else argv)]
    run_training(config, args.mode, args.seed, args.out, args.checkpoint_dir, args.log, progress=True,
                 command=command, parent=args.parent)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
