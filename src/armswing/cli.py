"""The ``armswing`` command: one subcommand per pipeline stage.

Each stage lives in its own module with a ``main(argv: list[str]) -> int``; this dispatcher
imports it lazily so ``armswing report`` does not pay for importing torch or MuJoCo.
"""

from __future__ import annotations

import importlib
import sys

#: subcommand -> (module[:function, default main], one-line help)
STAGES: dict[str, tuple[str, str]] = {
    "train": ("armswing.agent.run", "train one ES-SAC run (mode x seed) -> policy.pt, learning_curve.parquet"),
    "evaluate": ("armswing.analysis.evaluate", "roll out a returned policy on flat or rough terrain -> Parquet"),
    "metrics": ("armswing.analysis.metrics", "steady-state gait metrics, gait-cycle series, learning curves"),
    "stats": ("armswing.analysis.stats", "Tables 6-8, Kruskal-Wallis, eta^2_H, Mann-Whitney, bootstrap -> numbers.json"),
    "figures": ("armswing.figures.paper_figures", "Figures 3 and 4 and the beyond-paper figures (PNG and PDF)"),
    "report": ("armswing.report.build", "the HTML report beside the paper's numbers"),
    "clips": ("armswing.report.clips", "the report's gait clips: each mode's guard seed on flat ground and on relief (WebP)"),
    "walk-check": ("armswing.analysis.walk_check", "does each returned policy walk? (measured rollouts)"),
    "ablation": ("armswing.analysis.ablation", "ES-SAC vs plain SAC and plain ES at one env-step budget (figure, table)"),
    "tune": ("armswing.agent.tune", "Bayesian optimisation of batch size and learning rates (Eq 3.9)"),
    "stability": ("armswing.analysis.stability", "one policy's stability: relief ladder, 60 s flat, step or push tolerance -> Parquet"),
    "stability-gather": ("armswing.analysis.stability:gather_main", "concatenate the per-policy stability files, one per measure"),
    "arm-ablation": ("armswing.analysis.arm_ablation", "the fixed legs with scripted arm laws: flat, push, relief, CoT, reward terms -> Parquet"),
    "arm-ablation-gather": ("armswing.analysis.arm_ablation:gather_main", "concatenate the parents' arm-ablation files; summary.csv"),
    "protocol": ("armswing.analysis.protocol", "the training protocol's effect: this set's swinging runs beside the from-scratch ones"),
    "release": ("armswing.release", "copy a finished results/ into the released result set paper/results/ + MANIFEST"),
    "validate-config": ("armswing.config", "validate a config file against the schema"),
}


def _usage() -> str:
    lines = ["usage: armswing <stage> [options]   (armswing <stage> --help for a stage's options)", "", "stages:"]
    lines += [f"  {name:<16} {help_}" for name, (_, help_) in STAGES.items()]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        return 0
    stage, rest = argv[0], argv[1:]
    if stage not in STAGES:
        print(f"armswing: unknown stage {stage!r}; allowed: {', '.join(STAGES)}", file=sys.stderr)
        return 2
    module_name, _, function = STAGES[stage][0].partition(":")
    module = importlib.import_module(module_name)
    return int(getattr(module, function or "main")(rest) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
