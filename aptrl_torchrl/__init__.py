"""aptrl-torchrl: TorchRL components for transfer RL between MuJoCo tasks (APT-RL, TMLR)."""

from .checkpoint import load_source, load_source_critic, save_checkpoint
from .objectives import APTLoss
from .tasks import list_tasks, make_env

__all__ = [
    "APTLoss",
    "list_tasks",
    "load_source",
    "load_source_critic",
    "make_env",
    "save_checkpoint",
]
