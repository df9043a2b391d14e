"""Per attempt of a run: generations, walk probes, the first probe that covered >= 19 m in 20 s, and the
first that counted (pilot P10, notebook arms.md, session 12). Reads the attempts' checkpoints.

    .venv/bin/python paper/notebook/pilots/attempt_probes.py [ROOT]   (default /work/p10/results/checkpoints/normal)
"""

import glob
import sys

import pandas as pd
import torch

ROOT = sys.argv[1] if len(sys.argv) > 1 else "/work/p10/results/checkpoints/normal"
FAR_M = 19.0


def attempt_number(path: str) -> int:
    part = [p for p in path.split("/") if p.startswith("attempt")]
    return int(part[0].removeprefix("attempt")) if part else 0


for run in sorted(glob.glob(f"{ROOT}/seed*/*/checkpoint.pt")):
    key_dir = run.rsplit("/", 1)[0]
    paths = [run] + glob.glob(f"{key_dir}/attempt*/checkpoint.pt")
    for path in sorted(paths, key=attempt_number):
        curve = pd.DataFrame(torch.load(path, map_location="cpu", weights_only=False)["curve"])
        probes = curve.dropna(subset=["probe_distance_m"])
        far = probes[probes.probe_distance_m >= FAR_M]
        counted = probes[probes.probe_walks > 0]
        print(f"{key_dir.split('/')[-2]} attempt {attempt_number(path)}: generations {int(curve.generation.max()) + 1}, "
              f"probes {len(probes)}, first >= {FAR_M:g} m {int(far.generation.min()) if len(far) else None} "
              f"({len(far)} of them), first counted {int(counted.generation.min()) if len(counted) else None} "
              f"({len(counted)})")
