"""Resumable training checkpoints (one file, ``checkpoint.pt``, rewritten atomically).

A checkpoint holds everything the next generation depends on:
- ``actor`` (the SAC actor / ES centre network), ``learner`` (critics, target critics, the three
  Adam optimizers, log α, the learner's torch Generator) when SAC is on,
- ``es`` (centre vector, per-parameter noise scale), ``hall_of_fame`` (candidates for the
  returned policy),
- ``replay`` (contents, pointers, observation statistics),
- ``rng``: every numpy Generator's ``bit_generator.state``, the rollout torch Generator's state and
  torch's global RNG state,
- ``curve`` (learning-curve rows so far), ``env_steps``, ``wall_s``, ``next_generation``,
- ``config`` (resolved), ``mode``, ``seed``: a resume with different settings is refused
  (``train.device`` excepted: tensors are saved on the CPU and loaded with ``map_location="cpu"``).
"""

from __future__ import annotations

from pathlib import Path

import torch

from armswing.agent.device import to_cpu
from armswing.agent.policy import atomic_torch_save

CHECKPOINT_FORMAT = "armswing-checkpoint-v1"
CHECKPOINT_NAME = "checkpoint.pt"


def checkpoint_path(checkpoint_dir: Path) -> Path:
    return Path(checkpoint_dir) / CHECKPOINT_NAME


def save_checkpoint(checkpoint_dir: Path, state: dict) -> Path:
    """Write ``state`` with every tensor moved to the CPU, so the run can resume on any device."""
    path = checkpoint_path(checkpoint_dir)
    atomic_torch_save(to_cpu({"format": CHECKPOINT_FORMAT, **state}), path)
    return path


def load_checkpoint(checkpoint_dir: Path) -> dict | None:
    """The saved state, or None when the folder holds no checkpoint."""
    path = checkpoint_path(checkpoint_dir)
    if not path.is_file():
        return None
    state = torch.load(path, map_location="cpu", weights_only=False)
    if state.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not an {CHECKPOINT_FORMAT} file")
    return state
