"""Pilot P13's adoption rule (paper/notebook/arms.md), from evalp.py's rows and each run's provenance:
    .venv/bin/python paper/notebook/pilots/p13_verdict.py PILOT.csv PARENTS.csv TRAIN_DIR
PILOT.csv: evalp.py rows labelled P13 (normal and anti_normal); PARENTS.csv: the fixed parents' rows;
TRAIN_DIR/{mode}/seed{s}/provenance.json: each continuation's returned generation and its distance from the law."""
import json
import sys
from pathlib import Path

import pandas as pd

BAR, MIN_RANGE, MIN_GEN, MAX_DROP = 0.5, 0.6, 20, 0.10


def main() -> None:
    pilot, parents, train = pd.read_csv(sys.argv[1]), pd.read_csv(sys.argv[2]), Path(sys.argv[3])
    at_1cm = lambda df: df[(df.rms_m - 0.01).abs() < 1e-9]  # noqa: E731
    base = at_1cm(parents).covers.mean()
    print(f"parents: 1 cm development covers {int(at_1cm(parents).covers.sum())} of {len(at_1cm(parents))} ({base:.0%})")
    verdict = {}
    for mode in ("anti_normal", "normal"):
        rows = pilot[pilot["mode"] == mode] if "mode" in pilot else pilot[pilot.label.str.contains(mode)]
        passing, gens = 0, []
        for seed, df in rows.groupby("seed"):
            r = df.iloc[0]
            prov = json.loads((train / mode / f"seed{seed}" / "provenance.json").read_text())
            info = prov["returned_policy"]
            rng = r.get("shoulder_range", float("nan"))
            ok = bool(r.flat_pass) and min(r.arm_R, r.arm_L) >= BAR and (mode != "anti_normal" or rng >= MIN_RANGE)
            passing += ok
            gens.append(info["generation"])
            print(f"{mode} {seed}: walk-check {'pass' if r.flat_pass else 'fail'}, R/L {r.arm_R:.2f}/{r.arm_L:.2f}, "
                  f"range {rng:.2f} rad, counts {ok}; 5/10/20 mm covers "
                  f"{df.groupby('rms_m').covers.sum().astype(int).tolist()} of 10; returned generation "
                  f"{info['generation']} ({info['chosen']}), distance from the law {info.get('distance_from_start_l2', float('nan')):.3f} "
                  f"(start norm {info.get('start_norm_l2', float('nan')):.3f})")
        cov = at_1cm(rows).covers.mean()
        need = 4 if mode == "anti_normal" else 5
        verdict[mode] = (passing >= need, cov >= base - MAX_DROP, min(gens) >= MIN_GEN)
        print(f"{mode}: {passing} of 5 count (need {need}); 1 cm covers {int(at_1cm(rows).covers.sum())} of "
              f"{len(at_1cm(rows))} ({cov:.0%}, parents {base:.0%}); earliest returned generation {min(gens)}")
    met = all(all(v) for v in verdict.values())
    print("clauses (walk+phase, relief, generation):", verdict, "->", "ADOPT" if met else "NOT ADOPTED")


if __name__ == "__main__":
    main()
