"""A base transform that edits the MuJoCo model of the gymnasium env it wraps.

The edit is applied in `_reset_env_preprocess`, i.e. before the base env resets, and re-applied
only when the wrapped env holds a model it has not edited yet, so it survives every reset.
A transform on a batched env cannot reach its workers' models: put it inside the `EnvCreator`
of each worker (`aptrl_torchrl.make_env` does so).
"""

from __future__ import annotations

from typing import Any

import mujoco
from tensordict import TensorDictBase
from torchrl.envs import Transform


class MujocoModelTransform(Transform):
    """Base class: subclasses implement `edit(mujoco_env)`, editing or replacing its model."""

    def __init__(self) -> None:
        super().__init__(in_keys=[], out_keys=[])
        self._edited_model_id: int | None = None

    def edit(self, mujoco_env: Any) -> None:
        raise NotImplementedError

    def check(self, mujoco_env: Any) -> None:
        """Raise `ValueError` now if the edit cannot apply to this env's model (subclasses
        override it; `make_env` calls it when it builds the env)."""

    @property
    def mujoco_env(self) -> Any:
        """The unwrapped gymnasium MuJoCo env under the parent TransformedEnv."""
        parent = self.parent
        if parent is None:
            raise RuntimeError(f"{type(self).__name__} must be attached to a TransformedEnv.")
        base = parent.base_env
        gym_env = getattr(base, "_env", None)
        unwrapped = getattr(gym_env, "unwrapped", None)
        if unwrapped is None or not hasattr(unwrapped, "model"):
            raise TypeError(
                f"{type(self).__name__} needs a GymEnv wrapping a MuJoCo env; got {type(base)}."
            )
        return unwrapped

    def apply(self) -> None:
        """Edit the wrapped model now, once per model object."""
        mujoco_env = self.mujoco_env
        if self._edited_model_id != id(mujoco_env.model):
            self.edit(mujoco_env)
            self._edited_model_id = id(mujoco_env.model)

    def _reset_env_preprocess(self, tensordict: TensorDictBase | None) -> TensorDictBase | None:
        self.apply()
        return tensordict

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict

    def _reset(
        self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase
    ) -> TensorDictBase:
        return tensordict_reset


def swap_model(mujoco_env: Any, model: Any) -> None:
    """Install a recompiled `MjModel` in a live gymnasium `MujocoEnv`.

    Refreshes `model`, `data`, `init_qpos`/`init_qvel` (the reset distribution's centre)
    and the renderer, which re-creates its viewers from the new model on the next render.
    """
    old = mujoco_env.model
    model.vis.global_.offwidth = old.vis.global_.offwidth
    model.vis.global_.offheight = old.vis.global_.offheight
    data = mujoco.MjData(model)
    mujoco_env.model, mujoco_env.data = model, data
    mujoco_env.init_qpos = data.qpos.ravel().copy()
    mujoco_env.init_qvel = data.qvel.ravel().copy()
    renderer = getattr(mujoco_env, "mujoco_renderer", None)
    if renderer is not None:
        renderer.close()
        renderer._viewers, renderer.viewer = {}, None
        renderer.model, renderer.data = model, data
