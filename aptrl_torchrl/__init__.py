"""aptrl-torchrl: TorchRL components for transfer RL between MuJoCo tasks (APT-RL, TMLR)."""

from .checkpoint import load_source, save_checkpoint
from .objectives import APTLoss
from .tasks import list_tasks, make_env

__all__ = ["APTLoss", "list_tasks", "load_source", "make_env", "save_checkpoint"]
