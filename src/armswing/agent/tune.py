"""Bayesian optimisation of the SAC hyperparameters (§3.5, Eq 3.9): ``armswing tune``.

The paper tunes three hyperparameters λ = (mini-batch size, actor learning rate, critic learning
rate): "a few random evaluations", then a Gaussian-process surrogate of the objective F(λ) whose
expected improvement over the best value so far, Eq (3.9),

    EI(λ) = E_G[max(0, F(λ) − m*)],   m* = max_{j ≤ t} F(λ_j),

is maximised to choose the next λ; the best *observed* λ is the result.

Here the GP and the acquisition are Optuna's ``GPSampler``: a Matérn-5/2 ARD kernel fitted by
maximum marginal likelihood, and for one objective with no running trial the acquisition
``LogEI`` = log EI(λ) with threshold m* = the best observed (standardised) value — the same
argmax as Eq (3.9), computed in log space for numerical stability (Ament et al. 2023). The first
``tune.n_startup_trials`` complete trials are uniform random draws in the (log-)search space.

Objective F(λ) ("average episodic reward", §3.5): a short ES–SAC training of ``tune.mode`` with
``train.generations`` replaced by ``tune.generations``; F is the mean of the learning curve's
``pop_return_mean`` (the mean episodic return of the ES population, one value per generation)
over the last ⌈G/2⌉ of the G generations (:func:`objective_from_curve`).

Resumable: the study lives in ``out_dir/study.db`` (SQLite). Every trial gets a fresh sampler
seeded from ``(tune.sampler_seed, trial number)``, so an interrupted study that is rerun proposes
exactly what the uninterrupted one would have. A study made with another config (a change in
``env``, ``agent``, ``es``, ``train`` or ``tune`` other than ``tune.n_trials``) is moved aside to
``out_dir/stale-<hash>/`` and a new one starts. A trial left RUNNING by an interruption, or one
whose training raised, is marked FAIL and its parameters are evaluated again (once per rerun); a
trial whose reward is not finite is a finished evaluation ("diverged"), counted in the budget but
ignored by the GP.

Outputs in ``out_dir``: ``trials.parquet`` (one row per trial), ``best.yaml`` (an ``agent:``
mapping ready to merge into a config), ``convergence.png`` (best objective so far per trial), and
``trials/trial_<k>/`` (each trial's training outputs).
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import json
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import yaml

from armswing.io import atomic_write

#: Table 4's values; the search space must contain them (issue 7).
TABLE4_VALUES: dict[str, float] = {"batch_size": 256, "actor_lr": 1.0e-4, "critic_lr": 5.0e-4}

#: The tuned keys of ``config["agent"]``, in the order they are proposed.
TUNED_KEYS: tuple[str, ...] = ("batch_size", "actor_lr", "critic_lr")

STUDY_NAME = "armswing-tune"

#: An objective maps one trial's hyperparameters and its working directory to F(λ).
Objective = Callable[[dict[str, Any], Path], float]

#: Columns of trials.parquet (units in the names or below).
TRIALS_SCHEMA = pa.schema(
    [
        pa.field("trial", pa.int64()),  # Optuna trial number
        pa.field("state", pa.string()),  # COMPLETE | DIVERGED | FAIL | RUNNING | WAITING
        pa.field("proposal", pa.string()),  # random | gp | retry
        pa.field("retry_of", pa.int64()),  # trial whose parameters this one re-evaluates (null if none)
        pa.field("batch_size", pa.int64()),
        pa.field("actor_lr", pa.float64()),
        pa.field("critic_lr", pa.float64()),
        pa.field("objective", pa.float64()),  # F(λ), reward units; null unless COMPLETE
        pa.field("best_so_far", pa.float64()),  # max F over COMPLETE trials up to this one
        pa.field("wall_s", pa.float64()),  # seconds the trial's objective ran
    ]
)


# ----------------------------------------------------------------------------- search space


def search_space(tune: dict[str, Any]) -> dict[str, Any]:
    """Optuna distributions for ``tune.batch_size`` (int, log) and the two learning rates (log).

    Raises ValueError naming the key when a range is not ``[low, high]`` with 0 < low < high or
    does not contain Table 4's value (batch 256, actor 1e-4, critic 5e-4).
    """
    import optuna

    space: dict[str, Any] = {}
    for key in TUNED_KEYS:
        bounds = tune.get(key)
        if not isinstance(bounds, (list, tuple)) or len(bounds) != 2:
            raise ValueError(f"config key tune.{key} must be a [low, high] pair, got {bounds!r}")
        low, high = bounds
        if (
            isinstance(low, bool)
            or isinstance(high, bool)
            or not all(isinstance(v, (int, float)) for v in (low, high))
        ):
            raise ValueError(f"config key tune.{key} must hold two numbers, got {bounds!r}")
        if not 0 < low < high:
            raise ValueError(f"config key tune.{key} must satisfy 0 < low < high, got {bounds!r}")
        if not low <= TABLE4_VALUES[key] <= high:
            raise ValueError(
                f"config key tune.{key} = {list(bounds)} must contain Table 4's value {TABLE4_VALUES[key]:g}"
            )
        if key == "batch_size":
            if int(low) != low or int(high) != high:
                raise ValueError(f"config key tune.batch_size must hold integers, got {bounds!r}")
            space[key] = optuna.distributions.IntDistribution(int(low), int(high), log=True)
        else:
            space[key] = optuna.distributions.FloatDistribution(float(low), float(high), log=True)
    return space


def make_sampler(sampler_seed: int, trial_number: int, n_startup_trials: int):
    """A GPSampler (LogEI, Eq 3.9) whose seed depends only on ``(sampler_seed, trial_number)``.

    Its random start-up sampler (the first ``n_startup_trials`` complete trials) has the same seed.
    """
    import optuna

    seed = int(np.random.SeedSequence([int(sampler_seed), int(trial_number)]).generate_state(1)[0])
    return optuna.samplers.GPSampler(
        seed=seed,
        independent_sampler=optuna.samplers.RandomSampler(seed=seed),
        n_startup_trials=int(n_startup_trials),
        deterministic_objective=False,  # the reward of a short training is noisy
    )


# ----------------------------------------------------------------------------- objective


def objective_from_curve(curve: pd.DataFrame) -> float:
    """F(λ): mean ``pop_return_mean`` over the last ⌈G/2⌉ of G generations (reward units).

    ``curve`` is a learning curve with one row per generation (``run_training``'s return value).
    """
    if "pop_return_mean" not in curve.columns:
        raise ValueError(f"curve must have a pop_return_mean column; columns: {list(curve.columns)}")
    if len(curve) == 0:
        raise ValueError("curve must have at least one generation")
    if "generation" in curve.columns:
        curve = curve.sort_values("generation")
    tail = curve["pop_return_mean"].to_numpy(dtype=float)[len(curve) // 2 :]  # last ceil(G/2)
    return float(np.mean(tail))


def trial_config(config: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
    """A copy of ``config`` with the trial's agent hyperparameters and ``tune.generations``."""
    out = copy.deepcopy(config)
    out["agent"]["batch_size"] = int(params["batch_size"])
    out["agent"]["actor_lr"] = float(params["actor_lr"])
    out["agent"]["critic_lr"] = float(params["critic_lr"])
    out["train"]["generations"] = int(config["tune"]["generations"])
    out["train"]["walk_restarts"] = 0  # a trial is one short training: F(λ) reads its curve (D-walk-23)
    return out


def training_seed(config: dict[str, Any]) -> int:
    """The seed of every trial's training (common random numbers): ``tune.train_seed`` if set,
    else the first of ``seeds``."""
    tune = config["tune"]
    return int(tune["train_seed"]) if "train_seed" in tune else int(config["seeds"][0])


def make_training_objective(config: dict[str, Any]) -> Objective:
    """The real objective: a short ES–SAC training of ``tune.mode`` in the trial's directory."""

    def objective(params: dict[str, Any], trial_dir: Path) -> float:
        from armswing.agent.run import run_training

        curve = run_training(
            trial_config(config, params),
            mode=config["tune"]["mode"],
            seed=training_seed(config),
            out_dir=trial_dir,
            checkpoint_dir=trial_dir / "checkpoints",
            log_path=trial_dir / "train.log",
            progress=False,
        )
        return objective_from_curve(curve)

    return objective


# ----------------------------------------------------------------------------- study


#: The config sections that change what a trial computes (Snakemake's tune rule lists the same).
OBJECTIVE_SECTIONS: tuple[str, ...] = ("env", "agent", "es", "train", "tune")


def config_fingerprint(config: dict[str, Any]) -> str:
    """SHA-256 of what determines the trials: :data:`OBJECTIVE_SECTIONS` minus ``tune.n_trials``
    (the budget may grow on resume), plus the training seed."""
    relevant = {key: copy.deepcopy(config.get(key)) for key in OBJECTIVE_SECTIONS}
    relevant["tune"].pop("n_trials", None)
    relevant["training_seed"] = training_seed(config)
    return hashlib.sha256(json.dumps(relevant, sort_keys=True, default=str).encode()).hexdigest()


def _stored_fingerprint(db_path: Path) -> str | None:
    import optuna

    storage = optuna.storages.RDBStorage(f"sqlite:///{db_path.resolve()}")
    try:
        study = optuna.load_study(study_name=STUDY_NAME, storage=storage)
        return study.user_attrs.get("config_sha256")
    except KeyError:  # a database without our study
        return None
    finally:
        storage.engine.dispose()


def _open_study(config: dict[str, Any], out_dir: Path, log: Callable[[str], None]):
    """Create or load ``out_dir/study.db``. A study made with another config (any key of
    :data:`OBJECTIVE_SECTIONS` other than ``tune.n_trials``) is moved aside to
    ``out_dir/stale-<hash>/`` with its trial directories, and a new study starts."""
    import optuna

    out_dir.mkdir(parents=True, exist_ok=True)
    db_path = out_dir / "study.db"
    fingerprint = config_fingerprint(config)
    if db_path.exists():
        stored = _stored_fingerprint(db_path)
        if stored is not None and stored != fingerprint:
            stale = out_dir / f"stale-{stored[:12]}"
            stale.mkdir(exist_ok=True)
            os.replace(db_path, stale / "study.db")
            if (out_dir / "trials").exists():
                os.replace(out_dir / "trials", stale / "trials")
            log(f"tune: {db_path} was made with another config; moved it to {stale} and started afresh")
    storage = optuna.storages.RDBStorage(f"sqlite:///{db_path.resolve()}")
    study = optuna.create_study(
        storage=storage, study_name=STUDY_NAME, direction="maximize", load_if_exists=True
    )
    if study.user_attrs.get("config_sha256") is None:
        study.set_user_attr("config_sha256", fingerprint)
    return study


def _origin(trial) -> int:
    return int(trial.user_attrs.get("retry_of", trial.number))


def _recover(study) -> list[int]:
    """Mark stale RUNNING trials FAIL; enqueue one retry of each failed, not-yet-retried trial.

    Returns the numbers of the trials whose parameters were enqueued again.
    """
    from optuna.trial import TrialState

    for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study.tell(trial.number, state=TrialState.FAIL)  # single-process study: RUNNING = interrupted
    trials = study.get_trials(deepcopy=False)
    retried = []
    for trial in trials:
        if trial.state != TrialState.FAIL or trial.user_attrs.get("diverged"):
            continue
        origin = _origin(trial)
        if any(t.number > trial.number and _origin(t) == origin for t in trials):
            continue  # already retried (possibly still WAITING)
        study.enqueue_trial(dict(trial.params), user_attrs={"retry_of": origin})
        retried.append(trial.number)
    return retried


def _n_counted(study) -> int:
    """Finished evaluations that count against ``tune.n_trials``: COMPLETE and diverged trials."""
    from optuna.trial import TrialState

    return sum(
        1
        for t in study.get_trials(deepcopy=False)
        if t.state == TrialState.COMPLETE or (t.state == TrialState.FAIL and t.user_attrs.get("diverged"))
    )


def trials_table(study) -> pd.DataFrame:
    """One row per trial (columns :data:`TRIALS_SCHEMA`), in trial-number order."""
    from optuna.trial import TrialState

    rows, best = [], -math.inf
    for t in sorted(study.get_trials(deepcopy=False), key=lambda t: t.number):
        state = "DIVERGED" if (t.state == TrialState.FAIL and t.user_attrs.get("diverged")) else t.state.name
        value = float(t.value) if t.state == TrialState.COMPLETE else None
        if value is not None:
            best = max(best, value)
        rows.append(
            {
                "trial": t.number,
                "state": state,
                "proposal": t.user_attrs.get("proposal", "retry" if "retry_of" in t.user_attrs else None),
                "retry_of": t.user_attrs.get("retry_of"),
                "batch_size": t.params.get("batch_size"),
                "actor_lr": t.params.get("actor_lr"),
                "critic_lr": t.params.get("critic_lr"),
                "objective": value,
                "best_so_far": best if best > -math.inf else None,
                "wall_s": t.user_attrs.get("wall_s"),
            }
        )
    table = pa.Table.from_pylist(rows, schema=TRIALS_SCHEMA)
    return table.to_pandas(types_mapper={pa.int64(): pd.Int64Dtype()}.get)


_atomic = atomic_write


def write_trials(table: pd.DataFrame, path: Path) -> None:
    arrow = pa.Table.from_pandas(table, schema=TRIALS_SCHEMA, preserve_index=False)
    _atomic(path, lambda tmp: pq.write_table(arrow, tmp))


def best_yaml_text(table: pd.DataFrame, config: dict[str, Any]) -> str:
    """``best.yaml``: the best observed λ as an ``agent:`` mapping, with the objective in a comment."""
    complete = table[table["state"] == "COMPLETE"]
    if complete.empty:
        raise ValueError("no COMPLETE trial: best.yaml needs at least one finished, finite evaluation")
    best = complete.loc[complete["objective"].idxmax()]
    gens = int(config["tune"]["generations"])
    agent = {
        "batch_size": int(best["batch_size"]),
        "actor_lr": float(best["actor_lr"]),
        "critic_lr": float(best["critic_lr"]),
    }
    header = (
        f"# armswing tune (§3.5, Eq 3.9): best of {len(complete)} complete trials "
        f"({len(table)} in the study) = trial {int(best['trial'])}\n"
        f"# objective = mean pop_return_mean over the last {gens - gens // 2} of {gens} generations "
        f"of {config['tune']['mode']} = {float(best['objective']):.6g}\n"
        "# merge into a config: its agent: keys replace Table 4's batch_size, actor_lr, critic_lr\n"
    )
    return header + yaml.safe_dump({"agent": agent}, sort_keys=False)


def write_best(table: pd.DataFrame, config: dict[str, Any], path: Path) -> None:
    text = best_yaml_text(table, config)
    _atomic(path, lambda tmp: tmp.write_text(text))


def plot_convergence(table: pd.DataFrame, path: Path) -> None:
    """Best objective so far per trial (step line) over each trial's objective (dots)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    done = table[table["state"].isin(["COMPLETE", "DIVERGED"])]
    fig, ax = plt.subplots(figsize=(5.0, 3.4), dpi=150)
    complete = done[done["state"] == "COMPLETE"]
    colors = {"random": "tab:gray", "gp": "tab:blue", "retry": "tab:purple"}
    for proposal, group in complete.groupby(complete["proposal"].fillna("retry")):
        ax.scatter(
            group["trial"],
            group["objective"],
            s=18,
            color=colors.get(proposal, "k"),
            label=f"trial ({proposal})",
            zorder=3,
        )
    ax.step(done["trial"], done["best_so_far"], where="post", color="tab:red", label="best so far")
    diverged = done[done["state"] == "DIVERGED"]
    if not diverged.empty:
        ymin = complete["objective"].min() if not complete.empty else 0.0
        ax.scatter(diverged["trial"], [ymin] * len(diverged), marker="x", color="k", label="diverged")
    ax.set_xlabel("trial")
    ax.set_ylabel("objective F(λ) (mean episodic reward)")
    ax.set_title("Bayesian optimisation (GP + log EI, Eq 3.9)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    _atomic(path, lambda tmp: fig.savefig(tmp, format="png"))
    plt.close(fig)


def write_outputs(study, config: dict[str, Any], out_dir: Path) -> pd.DataFrame:
    """Write trials.parquet, convergence.png and (if any trial completed) best.yaml."""
    table = trials_table(study)
    write_trials(table, out_dir / "trials.parquet")
    plot_convergence(table, out_dir / "convergence.png")
    if (table["state"] == "COMPLETE").any():
        write_best(table, config, out_dir / "best.yaml")
    return table


def _fmt_params(params: dict[str, Any]) -> str:
    return (
        f"batch_size={int(params['batch_size'])} actor_lr={params['actor_lr']:.3g} "
        f"critic_lr={params['critic_lr']:.3g}"
    )


def run_study(
    config: dict[str, Any],
    out_dir: str | Path,
    objective: Objective | None = None,
    n_trials: int | None = None,
    log: Callable[[str], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) the study until ``n_trials`` (default ``tune.n_trials``) evaluations finished.

    ``objective(params, trial_dir) -> float`` defaults to :func:`make_training_objective`.
    Returns the trials table (also written to ``out_dir/trials.parquet``). An exception from the
    objective marks the trial FAIL, writes the outputs so far and propagates; a rerun retries it.
    """
    import optuna
    from optuna.trial import TrialState

    out_dir = Path(out_dir)
    tune = config["tune"]
    space = search_space(tune)  # validates the bounds before anything is written
    budget = int(tune["n_trials"] if n_trials is None else n_trials)
    if budget < 1:
        raise ValueError(f"n_trials must be a positive integer, got {budget}")
    n_startup = int(tune["n_startup_trials"])
    objective = objective or make_training_objective(config)
    log = log or (lambda line: print(line, file=sys.stderr, flush=True))

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = _open_study(config, out_dir, log)
    for number in _recover(study):
        log(f"tune: trial {number} was interrupted or failed; its parameters are evaluated again")

    started = time.perf_counter()
    n_run = 0
    while (done := _n_counted(study)) < budget:
        n_complete = len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))
        study.sampler = make_sampler(tune["sampler_seed"], len(study.trials), n_startup)
        trial = study.ask(space)
        if "retry_of" in trial.user_attrs:
            proposal = "retry"
        else:
            proposal = "random" if n_complete < n_startup else "gp"
            trial.set_user_attr("proposal", proposal)
        params = {key: trial.params[key] for key in TUNED_KEYS}
        trial_dir = out_dir / "trials" / f"trial_{_origin(trial)}"
        trial_dir.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        try:
            value = float(objective(params, trial_dir))
        except BaseException:
            trial.set_user_attr("wall_s", time.perf_counter() - t0)
            study.tell(trial, state=TrialState.FAIL)
            write_outputs(study, config, out_dir)
            log(f"tune: trial {trial.number} [{proposal}] {_fmt_params(params)} raised; study stopped")
            raise
        wall_s = time.perf_counter() - t0
        trial.set_user_attr("wall_s", wall_s)
        if math.isfinite(value):
            study.tell(trial, value)
        else:
            trial.set_user_attr("diverged", True)
            study.tell(trial, state=TrialState.FAIL)
        table = write_outputs(study, config, out_dir)
        n_run += 1
        eta_s = (time.perf_counter() - started) / n_run * (budget - done - 1)
        best = table["best_so_far"].dropna()
        log(
            f"tune: trial {done + 1}/{budget} (#{trial.number}, {proposal}) {_fmt_params(params)} "
            f"-> objective {value:.4g}, best {best.iloc[-1] if len(best) else float('nan'):.4g}; "
            f"{wall_s:.1f} s, ETA {eta_s / 60:.1f} min"
        )
    return write_outputs(study, config, out_dir)


# ----------------------------------------------------------------------------- CLI


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="armswing tune",
        description="Bayesian optimisation of batch size and learning rates (§3.5, Eq 3.9)",
    )
    parser.add_argument("--config", required=True, help="config YAML (its tune: section)")
    parser.add_argument("--out-dir", required=True, help="study directory (study.db, trials.parquet, ...)")
    parser.add_argument("--n-trials", type=int, default=None, help="override tune.n_trials")
    parser.add_argument("--log", default=None, help="also append the progress lines to this file")
    args = parser.parse_args(argv)

    from armswing.config import load_config

    config = load_config(args.config)
    log_fh = None
    if args.log:
        Path(args.log).parent.mkdir(parents=True, exist_ok=True)
        log_fh = open(args.log, "a")  # noqa: SIM115 - closed below

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)
        if log_fh is not None:
            log_fh.write(line + "\n")
            log_fh.flush()

    try:
        table = run_study(config, args.out_dir, n_trials=args.n_trials, log=log)
    finally:
        if log_fh is not None:
            log_fh.close()
    complete = table[table["state"] == "COMPLETE"]
    if complete.empty:
        print("armswing tune: no trial completed with a finite reward; no best.yaml", file=sys.stderr)
        return 1
    print(Path(args.out_dir) / "best.yaml")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
