"""Shared by the bench scripts that read trained policies (reward_breakdown.py, reset_robustness.py):
the --config / --train-dir / --modes / --seeds options and the loop over the policies they name."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from pathlib import Path

from armswing.agent.policy import load_policy
from armswing.config import load_config


def policy_parser(doc: str) -> argparse.ArgumentParser:
    """An argument parser with the options every policy-reading bench script takes."""
    parser = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--train-dir", required=True, type=Path)
    parser.add_argument("--modes", help="comma-separated (default: the config's modes)")
    parser.add_argument("--seeds", help="comma-separated (default: the config's seeds)")
    return parser


def trained_policies(args: argparse.Namespace) -> tuple[dict, Iterator[tuple[str, int, object]]]:
    """(config, iterator of (mode, seed, policy)) over ``args``' modes × seeds; a missing policy.pt
    is reported on stdout and skipped."""
    config = load_config(args.config)
    modes = args.modes.split(",") if args.modes else config["modes"]
    seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else config["seeds"]

    def policies():
        for mode in modes:
            for seed in seeds:
                path = args.train_dir / mode / f"seed{seed}" / "policy.pt"
                if not path.is_file():
                    print(f"{mode:<12} seed {seed}: no policy at {path}")
                    continue
                yield mode, seed, load_policy(path)

    return config, policies()
