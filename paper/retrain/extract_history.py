"""Take the returned attempt's centre_history out of a finished run's checkpoint into DST (a torch file)."""
import json
import sys
from pathlib import Path

import torch

from armswing.agent.checkpoint import load_checkpoint, pack_arrays

run_root, prov_path, dst = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
prov = json.loads(prov_path.read_text())
k = (prov.get("returned_policy") or {}).get("attempt", 0)
ck = next((a["checkpoint_dir"] for a in prov.get("attempts", []) if a["attempt"] == k), None)
state = load_checkpoint(run_root / ck) if ck else None
hist = (state or {}).get("centre_history") or []
if hist:
    torch.save(pack_arrays({"centre_history": hist, "attempt": k, "checkpoint_dir": ck}), dst)
print(f"{dst}: {len(hist)} snapshots (attempt {k})")
