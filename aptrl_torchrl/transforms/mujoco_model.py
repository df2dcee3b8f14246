"""A base transform that edits the MuJoCo model of the gymnasium env it wraps.

The edit is applied in `_reset_env_preprocess`, i.e. before the base env resets, and re-applied
only when the wrapped env holds a model it has not edited yet, so it survives every reset.
A transform on a batched env cannot reach its workers' models: put it inside the `EnvCreator`
of each worker (`aptrl_torchrl.make_env` does so).
"""

from __future__ import annotations

from typing import Any

from tensordict import TensorDictBase
from torchrl.envs import Transform


class MujocoModelTransform(Transform):
    """Base class: subclasses implement `edit_model(model)` on a compiled `mujoco.MjModel`."""

    def __init__(self) -> None:
        super().__init__(in_keys=[], out_keys=[])
        self._edited_model_id: int | None = None

    def edit_model(self, model: Any) -> None:
        raise NotImplementedError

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
        model = self.mujoco_env.model
        if self._edited_model_id != id(model):
            self.edit_model(model)
            self._edited_model_id = id(model)

    def _reset_env_preprocess(self, tensordict: TensorDictBase | None) -> TensorDictBase | None:
        self.apply()
        return tensordict

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict

    def _reset(
        self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase
    ) -> TensorDictBase:
        return tensordict_reset
