"""Where the learner and the batched population actor run: ``train.device`` → a ``torch.device``.

Env stepping (MuJoCo) and the replay buffer stay numpy on the CPU whatever the device; the
networks, optimizers, log α and the torch Generators that draw their noise live on the device.
``to_cpu`` turns any nest of tensors into CPU tensors, for checkpoints and policy.pt, so they load
on any machine.

In training: device (``train.device``: cpu | cuda | auto): the SAC learner (networks, target critics, log α,
optimizers, replay batches) and the batched population actor run on it; MuJoCo stepping, the
replay buffer and observation normalisation stay numpy on the CPU, and each control step moves the
population's observations to the device in one transfer (and the actions back in one). Networks
are initialised on the CPU and then moved, so every device starts from the same weights.
Checkpoints and policy.pt hold CPU tensors only; a checkpoint resumes on another device (exactly on
the same device type; across types the learner's and rollout's torch Generators are re-seeded,
since CPU and CUDA Generator states differ). Same-seed determinism is promised on the CPU only.
"""

from __future__ import annotations

import torch

DEVICES = ("cpu", "cuda", "auto")


def resolve_device(name: str, cuda_available: bool | None = None) -> torch.device:
    """``cpu`` | ``cuda`` | ``auto`` (cuda when ``torch.cuda.is_available()``, else cpu).

    ``cuda_available`` overrides the probe (tests). Raises ValueError naming ``train.device`` for an
    unknown name or for ``cuda`` on a machine without a usable CUDA device.
    """
    if name not in DEVICES:
        raise ValueError(f"train.device must be one of {DEVICES}, got {name!r}")
    if cuda_available is None:
        cuda_available = torch.cuda.is_available()
    if name == "auto":
        name = "cuda" if cuda_available else "cpu"
    if name == "cuda" and not cuda_available:
        raise ValueError(
            "train.device is 'cuda' but torch.cuda.is_available() is False (no GPU visible, or a CPU-only "
            f"torch {torch.__version__}); set train.device to 'cpu' or 'auto'"
        )
    return torch.device(name)


def to_cpu(obj):
    """``obj`` with every tensor inside dicts, lists and tuples on the CPU (CPU tensors are not copied)."""
    if isinstance(obj, torch.Tensor):
        return obj.detach().cpu()
    if isinstance(obj, dict):
        return {k: to_cpu(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(to_cpu(v) for v in obj)
    return obj
