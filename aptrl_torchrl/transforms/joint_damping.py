"""`JointDamping`: set the damping of named MuJoCo joints (table `table:exp`, HalfCheetah)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import mujoco

from .mujoco_model import MujocoModelTransform

_ONE_DOF_JOINTS = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


class JointDamping(MujocoModelTransform):
    """Set `model.dof_damping` of named joints, e.g. ``JointDamping({"bthigh": 9.0})``.

    Damping enters the equations of motion only through `dof_damping`, so editing the
    compiled model is exact (no recompilation needed). Each joint must have one degree of
    freedom (hinge or slide).
    """

    def __init__(self, damping: Mapping[str, float]) -> None:
        super().__init__()
        for joint, value in damping.items():
            if not value >= 0:  # also rejects NaN
                raise ValueError(f"Damping of joint {joint!r} must be >= 0, got {value}.")
        self.damping = dict(damping)

    def edit(self, mujoco_env: Any) -> None:
        model = mujoco_env.model
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(model.njnt)]
        for joint, value in self.damping.items():
            if joint not in names:
                raise ValueError(f"Unknown joint {joint!r}; the model's joints are {names}.")
            jid = names.index(joint)
            if model.jnt_type[jid] not in _ONE_DOF_JOINTS:
                raise ValueError(f"Joint {joint!r} has more than one degree of freedom.")
            model.dof_damping[model.jnt_dofadr[jid]] = value

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.damping})"
