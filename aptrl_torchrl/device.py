"""The `device=` setting of every training script and of `Run`."""

from __future__ import annotations

import torch


def resolve_device(device: str | torch.device) -> torch.device:
    """``cpu``, ``cuda`` (``cuda:1``, ...) or ``auto`` (cuda when available) as a device."""
    name = str(device)
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        device = torch.device(name)
    except RuntimeError:  # not a device name at all
        device = None
    if device is None or device.type not in ("cpu", "cuda"):
        raise ValueError(f"device must be cpu, cuda or auto, got {name!r}.")
    if device.type == "cuda" and not torch.cuda.is_available():
        raise ValueError("device=cuda, but torch sees no CUDA device; use device=cpu or auto.")
    return device
