"""Write config.yaml + workflow/analysis.yaml + OVERRIDE.yaml, merged as Snakemake merges them (nested
mappings key by key), validated and default-filled, to OUT.yaml:
    .venv/bin/python paper/notebook/pilots/merge_config.py OVERRIDE.yaml OUT.yaml"""
import sys

import yaml

from armswing.config import validate_config


def merge(a, b):
    out = dict(a)
    for k, v in b.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


cfg = {}
for path in ("config.yaml", "workflow/analysis.yaml", *sys.argv[1:-1]):
    cfg = merge(cfg, yaml.safe_load(open(path)) or {})
with open(sys.argv[-1], "w") as fh:
    yaml.safe_dump(validate_config(cfg), fh, sort_keys=True)
