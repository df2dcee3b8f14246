"""TorchRL transforms that turn a gymnasium MuJoCo source task into a target task."""

from .joint_damping import JointDamping
from .mujoco_model import MujocoModelTransform

__all__ = ["JointDamping", "MujocoModelTransform"]
