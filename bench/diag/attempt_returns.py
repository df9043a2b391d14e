"""Does an attempt's early best return tell whether it will walk? A diagnostic for `train.return_abort`
(DEVIATIONS D-walk-31): for every attempt checkpoint under --checkpoints (`{mode}/seed{s}/{key}/` and its
`attempt{k}/`), the generation of its first walk probe pass and its best population return
(`pop_return_max`) averaged over the 10 generations before each of --at (the rule's own measure,
`armswing.agent.run.early_return`). Reads checkpoints (each 0.2-0.4 GB), writes nothing but --out.

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/attempt_returns.py --checkpoints results/checkpoints \
        --at 100 200 300 --out /tmp/attempt_returns.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from armswing.agent.checkpoint import CHECKPOINT_NAME, load_checkpoint
from armswing.agent.run import early_return


def attempt_row(path: Path, root: Path, at: list[int]) -> dict:
    state = load_checkpoint(path.parent)
    curve = state["curve"]
    row = {"attempt": str(path.parent.relative_to(root)), "generations": len(curve),
           "first_walk_probe_pass": (state.get("time_to_walk") or {}).get("generation")}
    row.update({f"best_return_before_{g}": early_return(curve, g) for g in at})
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoints", type=Path, required=True, help="a results/checkpoints folder")
    parser.add_argument("--at", type=int, nargs="+", default=[100, 200, 300], help="generations G of the measure")
    parser.add_argument("--out", type=Path, default=None, help="CSV, one row per attempt")
    args = parser.parse_args(argv)
    paths = [*args.checkpoints.glob(f"*/seed*/*/{CHECKPOINT_NAME}"),
             *args.checkpoints.glob(f"*/seed*/*/attempt*/{CHECKPOINT_NAME}")]
    if not paths:
        parser.error(f"--checkpoints {args.checkpoints}: no {{mode}}/seed{{s}}/{{key}}/{CHECKPOINT_NAME} under it")
    df = pd.DataFrame([attempt_row(p, args.checkpoints, args.at) for p in sorted(paths)])
    print(df.to_string(index=False, float_format=lambda v: f"{v:.1f}"))
    walked = df["first_walk_probe_pass"].notna()
    for g in args.at:
        col = df[f"best_return_before_{g}"]
        print(f"before generation {g}: attempts that walked {col[walked].min():.1f}-{col[walked].max():.1f}, "
              f"the others {col[~walked].min():.1f}-{col[~walked].max():.1f} ({walked.sum()} and {(~walked).sum()})")
    if args.out is not None:
        df.to_csv(args.out, index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
