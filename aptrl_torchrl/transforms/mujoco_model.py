"""A base transform that edits the MuJoCo model of the gymnasium env it wraps.

`aptrl_torchrl.make_env` applies the edit when it builds the env; otherwise it is applied in
`_reset_env_preprocess`, i.e. before the base env resets. It is re-applied only to a model it
has not edited yet, so it survives every reset and a step does no work for it. Over a
torchrl `GymWrapper` of a gymnasium vector env (`make_env(..., num_envs=N)`) the edit applies
to every sub-env's model. A transform on a torchrl batched env (`SerialEnv`, `ParallelEnv`)
cannot reach its workers' models: put it inside each worker's env.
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
        self._edited_model_ids: set[int] = set()

    def edit(self, mujoco_env: Any) -> None:
        raise NotImplementedError

    def check(self, mujoco_env: Any) -> None:
        """Raise `ValueError` now if the edit cannot apply to this env's model (subclasses
        override it; `make_env` calls it when it builds the env)."""

    @property
    def mujoco_envs(self) -> list[Any]:
        """The unwrapped gymnasium MuJoCo envs under the parent TransformedEnv: one for a
        `GymEnv`, each sub-env's for a `GymWrapper` of a gymnasium vector env."""
        parent = self.parent
        if parent is None:
            raise RuntimeError(f"{type(self).__name__} must be attached to a TransformedEnv.")
        base = parent.base_env
        gym_env = getattr(base, "_env", None)
        envs = getattr(gym_env, "envs", [gym_env])  # a gymnasium SyncVectorEnv's sub-envs
        unwrapped = [getattr(env, "unwrapped", None) for env in envs]
        if not all(hasattr(env, "model") for env in unwrapped):
            raise TypeError(
                f"{type(self).__name__} needs a GymEnv wrapping a MuJoCo env (or a synchronous "
                f"vector env of them); got {type(base)}."
            )
        return unwrapped

    @property
    def mujoco_env(self) -> Any:
        """The (first) unwrapped gymnasium MuJoCo env under the parent TransformedEnv."""
        return self.mujoco_envs[0]

    def apply(self) -> None:
        """Edit the wrapped models now, once per model object."""
        for mujoco_env in self.mujoco_envs:
            if id(mujoco_env.model) not in self._edited_model_ids:
                self.edit(mujoco_env)
                self._edited_model_ids.add(id(mujoco_env.model))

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
