"""`JointDamping`: set the damping of named MuJoCo joints (table `table:exp`, HalfCheetah)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import mujoco

from .model_params import ModelParams, element_names

_ONE_DOF_JOINTS = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


class JointDamping(ModelParams):
    """Set `model.dof_damping` of named joints, e.g. ``JointDamping({"bthigh": 9.0})``: the
    `ModelParams` edit ``set={"dof_damping/bthigh": 9.0}``, for one-DOF joints only.

    Damping enters the equations of motion only through `dof_damping`, so editing the
    compiled model is exact (no recompilation needed).
    """

    def __init__(self, damping: Mapping[str, float]) -> None:
        for joint, value in damping.items():
            if not value >= 0:  # also rejects NaN
                raise ValueError(f"Damping of joint {joint!r} must be >= 0, got {value}.")
        super().__init__(set={f"dof_damping/{joint}": v for joint, v in damping.items()})
        self.damping = dict(damping)

    def check(self, mujoco_env: Any) -> None:
        super().check(mujoco_env)
        model = mujoco_env.model
        names = element_names(model, "jnt")
        for joint in self.damping:
            if model.jnt_type[names.index(joint)] not in _ONE_DOF_JOINTS:
                raise ValueError(f"Joint {joint!r} has more than one degree of freedom.")

    def edit(self, mujoco_env: Any) -> None:
        self.check(mujoco_env)
        super().edit(mujoco_env)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.damping})"
