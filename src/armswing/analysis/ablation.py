"""ES–SAC against its halves (issue 4, "Also report"): plain SAC and plain ES at the same env-step budget.

``armswing ablation --config FILE --runs-dir results/ablation --out-dir results/ablation`` reads every
``{runs_dir}/{algorithm}/seed{seed}/`` run that ``ablation.algorithms`` × ``ablation.seeds`` name
(trained by ``armswing train --mode {ablation.mode} --algorithm A --max-env-steps {ablation.env_steps}``),
rolls each returned policy out with walk-check's deterministic flat rollout, and writes

- ``ablation_curves.png``: best and mean population return per generation against env steps, median
  over seeds with the inter-quartile band, one colour per algorithm;
- ``ablation.csv``: one row per run — env steps and wall time spent, the last 10 % of generations'
  mean best return, and the returned policy's flat rollout (fell, distance, V_y, walks by walk-check's
  criterion);
- ``summary.json``: the per-algorithm medians of those columns.
"""

from __future__ import annotations

import argparse
import json
import warnings
from dataclasses import asdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from armswing.config import load_config  # noqa: E402
from armswing.io import atomic_write  # noqa: E402

ALGORITHM_COLOR = {"es_sac": "#1f77b4", "sac": "#ff7f0e", "es": "#2ca02c"}
ALGORITHM_LABEL = {"es_sac": "ES–SAC", "sac": "SAC", "es": "ES"}
CURVE_GRID_POINTS = 60


def run_dir(runs_dir: Path, algorithm: str, seed: int) -> Path:
    return Path(runs_dir) / algorithm / f"seed{seed}"


def load_curves(runs_dir: Path, algorithms: list[str], seeds: list[int],
                skip_missing: bool = False) -> tuple[pd.DataFrame, list[dict]]:
    """Every run's learning curve with ``algorithm`` and ``seed`` columns, and the runs not found.

    A missing run is an error, unless ``skip_missing`` (then it is listed and left out; at least one
    run must exist)."""
    frames, missing = [], []
    for alg in algorithms:
        for seed in seeds:
            path = run_dir(runs_dir, alg, seed) / "learning_curve.parquet"
            if not path.is_file():
                if not skip_missing:
                    raise FileNotFoundError(
                        f"--runs-dir: no learning curve at {path} (train {alg} seed {seed} first, "
                        f"or pass --skip-missing)")
                missing.append({"algorithm": alg, "seed": int(seed)})
                continue
            df = pd.read_parquet(path)
            frames.append(df.assign(algorithm=alg, seed=seed))
    if not frames:
        raise FileNotFoundError(f"--runs-dir: no ablation run under {runs_dir}")
    return pd.concat(frames, ignore_index=True), missing


def on_grid(curves: pd.DataFrame, column: str, grid: np.ndarray) -> dict[str, np.ndarray]:
    """Per algorithm, a (seeds, grid) array: each run's ``column`` as a step function of env steps
    (the latest generation at or before each grid point; NaN before a run's first generation)."""
    out = {}
    for alg, g in curves.groupby("algorithm", sort=False):
        rows = []
        for _, run in g.groupby("seed"):
            x = run["env_steps"].to_numpy()
            y = run[column].to_numpy(float)
            idx = np.searchsorted(x, grid, side="right") - 1
            rows.append(np.where(idx >= 0, y[np.clip(idx, 0, None)], np.nan))
        out[alg] = np.array(rows)
    return out


def final_return(run: pd.DataFrame, column: str = "pop_return_max", fraction: float = 0.1) -> float:
    """Mean of ``column`` over the last ``fraction`` of a run's generations (at least one)."""
    k = max(1, int(round(fraction * len(run))))
    return float(run[column].iloc[-k:].mean())


def plot_curves(curves: pd.DataFrame, out_png: Path, budget: int) -> None:
    grid = np.linspace(0, max(budget, int(curves["env_steps"].max())), CURVE_GRID_POINTS)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharex=True)
    for ax, column, title in ((axes[0], "pop_return_max", "best return in the generation"),
                              (axes[1], "pop_return_mean", "mean return of the population")):
        for alg, arr in on_grid(curves, column, grid).items():
            with warnings.catch_warnings():  # grid points before every run's first generation are all-NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                med = np.nanmedian(arr, 0)
                lo, hi = np.nanpercentile(arr, 25, 0), np.nanpercentile(arr, 75, 0)
            color = ALGORITHM_COLOR.get(alg, "k")
            ax.plot(grid, med, color=color, label=f"{ALGORITHM_LABEL.get(alg, alg)} (n={arr.shape[0]})")
            ax.fill_between(grid, lo, hi, color=color, alpha=0.2, linewidth=0)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("environment steps")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("episode return")
    axes[0].legend(fontsize=8)
    fig.suptitle("ES–SAC vs its halves at the same env-step budget (median, IQR band over seeds)", fontsize=10)
    fig.tight_layout()
    atomic_write(out_png, lambda p: fig.savefig(p, dpi=120, format="png"))
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing ablation", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--runs-dir", required=True, type=Path)
    parser.add_argument("--out-dir", required=True, type=Path)
    parser.add_argument("--skip-missing", action="store_true",
                        help="leave out runs not trained yet (listed in summary.json) instead of failing")
    args = parser.parse_args(argv)
    from armswing.agent.policy import load_policy
    from armswing.analysis.walk_check import flat_passes, rollout_policy

    config = load_config(args.config)
    abl, crit = config["ablation"], config["walk_check"]
    curves, missing = load_curves(args.runs_dir, abl["algorithms"], abl["seeds"], args.skip_missing)
    for m in missing:
        print(f"{m['algorithm']:<7} seed {m['seed']}: not trained (left out)", flush=True)
    rows = []
    for (alg, seed), run in curves.groupby(["algorithm", "seed"], sort=False):
        policy = load_policy(run_dir(args.runs_dir, alg, seed) / "policy.pt")
        r, _ = rollout_policy(policy, abl["mode"], int(seed), "flat", 0, config["env"], crit["flat_horizon_s"],
                              contact_debounce_s=config["metrics"]["contact_debounce_s"])
        rows.append({
            "algorithm": alg, "seed": int(seed), "generations": len(run),
            "env_steps": int(run["env_steps"].iloc[-1]), "wall_s": float(run["wall_s"].iloc[-1]),
            "final_best_return": final_return(run), "final_mean_return": final_return(run, "pop_return_mean"),
            **{f"flat_{k}": v for k, v in asdict(r).items()
               if k in ("fell", "steps", "distance_m", "mean_vy_mps", "alternation")},
            "flat_walks": bool(flat_passes(r, crit)),
        })
        print(f"{alg:<7} seed {seed}: {rows[-1]['env_steps']} env steps in {rows[-1]['wall_s'] / 60:.1f} min, "
              f"final best return {rows[-1]['final_best_return']:.1f}; returned policy on flat: "
              f"fell={r.fell} {r.distance_m:.2f} m in {r.duration_s:.2f} s (V_y {r.mean_vy_mps:.2f} m/s), "
              f"walks={rows[-1]['flat_walks']}", flush=True)
    table = pd.DataFrame(rows)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    plot_curves(curves, args.out_dir / "ablation_curves.png", abl["env_steps"])
    atomic_write(args.out_dir / "ablation.csv", lambda p: table.to_csv(p, index=False))
    numeric = ["env_steps", "wall_s", "final_best_return", "final_mean_return", "flat_distance_m", "flat_mean_vy_mps"]
    summary = {
        "mode": abl["mode"], "env_step_budget": abl["env_steps"], "missing_runs": missing,
        "algorithms": {alg: {**{f"median_{c}": float(g[c].median()) for c in numeric},
                             "walking_seeds": [int(s) for s in g.loc[g.flat_walks, "seed"]]}
                       for alg, g in table.groupby("algorithm", sort=False)},
    }
    atomic_write(args.out_dir / "summary.json", lambda p: p.write_text(json.dumps(summary, indent=2)))
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
