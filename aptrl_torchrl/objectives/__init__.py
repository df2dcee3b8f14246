"""TorchRL loss modules for transfer RL."""

from .apt import APTLoss, tanh_normal_log_prob
from .repaint import REPAINTLoss

__all__ = ["APTLoss", "REPAINTLoss", "tanh_normal_log_prob"]
