"""Resumable training checkpoints (one file, ``checkpoint.pt``, rewritten atomically): the file format and its
reading and writing; what goes in is ``Trainer.state_dict`` (``armswing.agent.trainer``), and
``Trainer.load_state_dict`` resumes from it.

A checkpoint holds everything the next generation depends on:
- ``actor`` (the SAC actor / ES centre network), ``learner`` (critics, target critics, the three
  Adam optimizers, log α, the learner's torch Generator) when SAC is on,
- ``es`` (centre vector, per-parameter noise scale), ``hall_of_fame`` and ``probe_archive`` (candidates for the
  returned policy), ``warm_started``, ``time_to_walk`` (the first walk probe that passed),
- ``replay`` (contents, pointers, observation statistics),
- ``rng``: every numpy Generator's ``bit_generator.state``, the rollout torch Generator's state and
  torch's global RNG state,
- ``curve`` (learning-curve rows so far), ``env_steps``, ``wall_s``, ``next_generation``,
- ``centre_history``: θ_c and its observation statistics at every checkpoint, with the generation,
  env steps and trainer seconds (``armswing.agent.run.snapshot_centre``): what a shorter budget would
  have held, for ``bench/perf/budget_curve.py``; it changes no number of the run,
- ``segments``: the machines and code that trained it, one ``{"from_generation", "machine", "git_sha",
  "git_dirty"}`` per change of either (:func:`note_segment`; the CPU decides the last bits, D-agent-18,
  and a run resumed in a later session may run newer code),
- ``config`` (resolved), ``mode``, ``seed``: a resume with different settings is refused
  (``train.device`` excepted: tensors are saved on the CPU and loaded with ``map_location="cpu"``).

Numeric numpy arrays (the replay buffer, ~300 MB once full) are written as torch tensors, tagged, and
read back as numpy arrays of the same dtype and values (format v2). ``torch.save`` pickles a numpy
array through a bytes copy: the full replay took 5.5 s to write and 3.9 s to read that way, against
1.2 s and 0.14 s as tensors (measured 2026-12-17 with a fixed-mode checkpoint at generation 850,
two trainings running beside it). Format v1 files (numpy inside) still load.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from armswing.agent.device import to_cpu
from armswing.agent.policy import atomic_torch_save

CHECKPOINT_FORMAT = "armswing-checkpoint-v2"
#: formats load_checkpoint reads: v1 kept numpy arrays as numpy (slow to pickle)
READABLE_FORMATS = ("armswing-checkpoint-v1", CHECKPOINT_FORMAT)
CHECKPOINT_NAME = "checkpoint.pt"
#: the key of a numpy array stored as a tensor: {NDARRAY_TAG: tensor}
NDARRAY_TAG = "__armswing_ndarray__"
#: numpy dtypes with a torch twin of the same bytes (every other array stays numpy)
_TENSOR_DTYPES = frozenset(np.dtype(t) for t in (np.float16, np.float32, np.float64, np.int8, np.int16, np.int32,
                                                 np.int64, np.uint8, np.bool_))


def pack_arrays(obj):
    """``obj`` with each numeric numpy array inside dicts, lists and tuples as ``{NDARRAY_TAG: tensor}``."""
    if isinstance(obj, np.ndarray) and obj.dtype in _TENSOR_DTYPES:
        arr = obj if obj.flags.c_contiguous and obj.flags.writeable else np.array(obj, order="C")
        return {NDARRAY_TAG: torch.from_numpy(arr)}
    if isinstance(obj, dict):
        return {k: pack_arrays(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(pack_arrays(v) for v in obj)
    return obj


def unpack_arrays(obj):
    """The inverse of :func:`pack_arrays`: tagged tensors back to numpy arrays (same dtype and values)."""
    if isinstance(obj, dict):
        if len(obj) == 1 and NDARRAY_TAG in obj:
            return obj[NDARRAY_TAG].numpy()
        return {k: unpack_arrays(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(unpack_arrays(v) for v in obj)
    return obj


def checkpoint_path(checkpoint_dir: Path) -> Path:
    return Path(checkpoint_dir) / CHECKPOINT_NAME


def save_checkpoint(checkpoint_dir: Path, state: dict) -> Path:
    """Write ``state`` with every tensor moved to the CPU, so the run can resume on any device."""
    path = checkpoint_path(checkpoint_dir)
    atomic_torch_save(pack_arrays(to_cpu({"format": CHECKPOINT_FORMAT, **state})), path)
    return path


def load_checkpoint(checkpoint_dir: Path) -> dict | None:
    """The saved state, or None when the folder holds no checkpoint."""
    path = checkpoint_path(checkpoint_dir)
    if not path.is_file():
        return None
    state = torch.load(path, map_location="cpu", weights_only=False)
    if state.get("format") not in READABLE_FORMATS:
        raise ValueError(f"{path}: not an armswing checkpoint (format {state.get('format')!r}; this version "
                         f"reads {', '.join(READABLE_FORMATS)})")
    return unpack_arrays(state)


def note_segment(segments: list[dict], from_generation: int, machine: dict, git: dict) -> list[dict]:
    """``segments`` (who trained a run so far) with this process's ``machine`` and ``git`` state
    (:func:`armswing.provenance.git_state`) added from ``from_generation``, unless they are the last
    segment's. A run resumed from a checkpoint that predates the record starts with a segment from
    generation 0 whose machine and code are None (not recorded)."""
    out = [dict(s) for s in segments]
    this = {"machine": dict(machine), "git_sha": git.get("sha"), "git_dirty": git.get("dirty")}
    if not out and from_generation > 0:
        out.append({"from_generation": 0, "machine": None, "git_sha": None, "git_dirty": None})
    if not out or {k: out[-1].get(k) for k in this} != this:
        out.append({"from_generation": int(from_generation), **this})
    return out


