"""TorchRL loss modules for transfer RL."""

from .apt_loss import APTLoss, tanh_normal_log_prob
from .repaint_loss import REPAINTLoss

__all__ = ["APTLoss", "REPAINTLoss", "tanh_normal_log_prob"]
