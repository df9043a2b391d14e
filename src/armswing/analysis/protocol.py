"""``armswing protocol``: the training protocol's effect on the swinging modes (issue 38, D-walk-33).

The set's own runs (``train.init`` as configured, shared legs in the default once adopted) beside the
from-scratch runs kept in ``protocol.scratch_dir`` (the ten swinging policies of the last from-scratch set,
shipped so that the comparison regenerates from a clean clone without training). Both are measured by the
project's one evaluation: the flat evaluation rollout (``armswing evaluate``: Table 7's metrics by
``metrics.rollout_metrics``, each shoulder's phase and range by ``metrics.arm_swing_metrics``) and the relief
ladder (``armswing stability --measure relief_ladder``: pairs covering ``walk_check.rough_distance_m``).

One row per (protocol, mode, seed), written to ``comparison.csv``; ``summary.csv`` has the seed medians
per protocol and mode with each ladder level's pooled coverage.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pandas as pd

from armswing.analysis.metrics import arm_swing_metrics, rollout_metrics
from armswing.analysis.schema import read_metadata, read_parquet
from armswing.analysis.stability import SCHEMAS as STABILITY_SCHEMAS
from armswing.config import load_config
from armswing.io import atomic_write

#: Table 7's metrics (§4) the comparison reports, beside the arms' phase and range
TABLE7_METRICS = ("V_y", "abs_V_x", "abs_X", "dz", "abs_P", "abs_tau", "abs_P_per_V_y", "abs_tau_per_V_y", "CoT")
#: the protocol label of the from-scratch policies kept in ``protocol.scratch_dir``
SCRATCH_LABEL = "from scratch (protocol.scratch_dir)"
_RUN = re.compile(r"(?P<mode>normal|anti_normal|fixed)[/\\]seed(?P<seed>\d+)[/\\]")


def run_row(protocol: str, flat_eval: Path, relief: Path, skip_s: float) -> dict:
    """One run's comparison row: its flat evaluation's Table 7 metrics, phase and range, and its relief
    ladder's coverage per level (``covers_<mm>mm``: the fraction of the ladder's tracks covered)."""
    df = pd.read_parquet(flat_eval)
    meta = read_metadata(flat_eval)
    gm, arms = rollout_metrics(df, meta, skip_s), arm_swing_metrics(df, meta, skip_s)
    row = {"protocol": protocol, "mode": str(meta["mode"]), "seed": int(meta["seed"]), "fell_flat": gm["fell"],
           **{m: gm[m] for m in TABLE7_METRICS},
           "arm_phase_corr_right": arms["arm_phase_corr_right"], "arm_phase_corr_left": arms["arm_phase_corr_left"],
           "shoulder_rom_rad": (arms["shoulder_rom_right_rad"] + arms["shoulder_rom_left_rad"]) / 2.0}
    ladder, _ = read_parquet(relief, STABILITY_SCHEMAS["relief_ladder"])
    for rms, part in ladder.groupby("rms_m"):
        row[f"covers_{rms * 1000:g}mm"] = float(part["covers"].mean())
    return row


def _pairs(paths: list[Path]) -> dict[tuple[str, int], Path]:
    out = {}
    for p in paths:
        m = _RUN.search(str(p))
        if m is None:
            raise ValueError(f"{p}: not under …/{{mode}}/seed{{seed}}/ (allowed modes: normal, anti_normal, fixed)")
        out[(m["mode"], int(m["seed"]))] = Path(p)
    return out


def compare(config: dict, runs: dict[str, tuple[list[Path], list[Path]]]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``runs``: protocol → (flat evaluation files, relief-ladder files) of its swinging runs; returns
    (one row per protocol × run, seed medians per protocol × mode with pooled coverage)."""
    skip = float(config["metrics"]["steady_state_skip_s"])
    rows = []
    for protocol, (evals, ladders) in runs.items():
        flat, relief = _pairs(evals), _pairs(ladders)
        if set(flat) != set(relief):
            raise ValueError(f"protocol {protocol}: flat evaluations {sorted(flat)} and relief ladders {sorted(relief)} "
                             "name different runs")
        rows += [run_row(protocol, flat[k], relief[k], skip) for k in sorted(flat)]
    table = pd.DataFrame(rows)
    numeric = [c for c in table.columns if c not in ("protocol", "mode", "seed", "fell_flat")]
    summary = table.groupby(["protocol", "mode"])[numeric].median().reset_index()
    summary.insert(2, "seeds", table.groupby(["protocol", "mode"]).size().to_numpy())
    return table, summary


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing protocol", description=__doc__.split("\n")[0])
    parser.add_argument("--config", required=True, type=Path)
    parser.add_argument("--this-eval", nargs="+", required=True, type=Path, help="the set's flat evaluations (swinging runs)")
    parser.add_argument("--this-relief", nargs="+", required=True, type=Path, help="the set's relief ladders")
    parser.add_argument("--scratch-eval", nargs="+", required=True, type=Path)
    parser.add_argument("--scratch-relief", nargs="+", required=True, type=Path)
    parser.add_argument("--out-dir", required=True, type=Path)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    this = f"this set (train.init {config['train']['init']})"
    table, summary = compare(config, {this: (args.this_eval, args.this_relief),
                                      SCRATCH_LABEL: (args.scratch_eval, args.scratch_relief)})
    atomic_write(args.out_dir / "comparison.csv", lambda p: table.to_csv(p, index=False))
    atomic_write(args.out_dir / "summary.csv", lambda p: summary.to_csv(p, index=False))
    print(summary.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
