"""TorchRL transforms that turn a gymnasium MuJoCo source task into a target task."""

from .body_geometry import BodyGeometry, GeomEdit
from .joint_damping import JointDamping
from .model_params import ModelParams
from .mujoco_model import MujocoModelTransform, swap_model
from .reward_weights import RewardWeights, read_reward_terms

__all__ = [
    "BodyGeometry",
    "GeomEdit",
    "JointDamping",
    "ModelParams",
    "MujocoModelTransform",
    "RewardWeights",
    "read_reward_terms",
    "swap_model",
]
