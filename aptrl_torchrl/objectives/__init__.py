"""TorchRL loss modules for transfer RL."""

from .apt import APTLoss, tanh_normal_log_prob

__all__ = ["APTLoss", "tanh_normal_log_prob"]
