"""`ModelParams`: set or scale any named element of a MuJoCo model's arrays.

Keys are ``"<field>/<name>"``: an `MjModel` array and the element it indexes, e.g.
``"body_mass/torso"``, ``"geom_friction/floor"``, ``"dof_damping/bthigh"`` (a joint's degrees
of freedom), ``"jnt_range/thigh_joint"``, ``"actuator_gear/bthigh"`` (an unnamed element by
its index: ``"actuator_gear/#0"``); or ``"opt/<field>"``
for the simulation options, e.g. ``"opt/gravity"``, ``"opt/timestep"``. A value is a number
(applied to every component of the element, e.g. all three friction coefficients) or a list
with one number per component.

The compiled model is edited in place, then `mj_setConst` recomputes the constants derived
from it (subtree masses, ...): exact for parameters that enter the dynamics directly (masses,
damping, friction, gear, gravity). A body's inertia does not follow its mass, and geometry
(sizes, lengths) is not recompiled: use `BodyGeometry` for geometry.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import mujoco
import numpy as np

from .mujoco_model import MujocoModelTransform

# the prefix of an MjModel array -> the kind of element it indexes
OBJECTS = {
    "body": mujoco.mjtObj.mjOBJ_BODY,
    "geom": mujoco.mjtObj.mjOBJ_GEOM,
    "jnt": mujoco.mjtObj.mjOBJ_JOINT,
    "dof": mujoco.mjtObj.mjOBJ_JOINT,  # by joint name: the joint's degrees of freedom
    "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR,
    "site": mujoco.mjtObj.mjOBJ_SITE,
    "tendon": mujoco.mjtObj.mjOBJ_TENDON,
    "cam": mujoco.mjtObj.mjOBJ_CAMERA,
    "light": mujoco.mjtObj.mjOBJ_LIGHT,
}
_COUNTS = {"body": "nbody", "geom": "ngeom", "jnt": "njnt", "dof": "nv", "actuator": "nu"}
_COUNTS.update(site="nsite", tendon="ntendon", cam="ncam", light="nlight")
Value = float | Sequence[float]


def element_names(model: Any, kind: str) -> list[str]:
    """The names of a model's bodies, geoms, joints, ... (`kind` as in `OBJECTS`); an unnamed
    element is ``"#<index>"``."""
    obj, count = OBJECTS[kind], getattr(model, _COUNTS["jnt" if kind == "dof" else kind])
    return [mujoco.mj_id2name(model, obj, i) or f"#{i}" for i in range(count)]


def _check_value(key: str, value: Any) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.ndim > 1 or not np.all(np.isfinite(array)):
        raise ValueError(
            f"{key}: the value must be a finite number or list of numbers, got {value!r}."
        )
    return array


class ModelParams(MujocoModelTransform):
    """Set (`set`) or multiply (`scale`) named elements of the MuJoCo model, e.g.

    ``ModelParams(scale={"body_mass/torso": 1.5}, set={"opt/gravity": [0, 0, -4.9]})``.

    `check(env)` (called by `make_env`) validates every key against the env's model and raises
    `ValueError` with the valid fields or names; an unchecked transform validates at its first
    edit.
    """

    def __init__(
        self, set: Mapping[str, Value] | None = None, scale: Mapping[str, Value] | None = None
    ) -> None:
        super().__init__()
        self.edits: list[tuple[str, str, np.ndarray]] = []
        for mode, mapping in (("set", set or {}), ("scale", scale or {})):
            for key, value in mapping.items():
                if key.count("/") != 1:
                    raise ValueError(f"Keys are '<field>/<name>' or 'opt/<field>', got {key!r}.")
                self.edits.append((mode, key, _check_value(key, value)))
        if not self.edits:
            raise ValueError("ModelParams needs at least one `set` or `scale` entry.")

    # -- finding the elements -------------------------------------------------------------
    @staticmethod
    def _target(model: Any, key: str) -> tuple[Any, Any]:
        """(array, index) of `key`'s element in `model`; index None: the whole array."""
        field, name = key.split("/")
        if field == "opt":
            if not isinstance(getattr(model.opt, name, None), (np.ndarray, float, int)):
                raise ValueError(
                    f"Unknown option {key!r}; model.opt has fields like gravity, "
                    "timestep, wind, density, viscosity."
                )
            return model.opt, name
        kind = field.split("_")[0]
        array = getattr(model, field, None)
        if kind not in OBJECTS or not isinstance(array, np.ndarray):
            fields = sorted(
                f
                for f in dir(model)
                if f.split("_")[0] in OBJECTS and isinstance(getattr(model, f), np.ndarray)
            )
            raise ValueError(f"Unknown model field {field!r} in {key!r}; fields: {fields}.")
        names = element_names(model, kind)
        if name not in names:
            raise ValueError(f"Unknown {kind} {name!r} in {key!r}; the model's are {names}.")
        index = names.index(name)
        if kind == "dof":
            start = model.jnt_dofadr[index]
            ndof = {0: 6, 1: 3}.get(int(model.jnt_type[index]), 1)  # free, ball, hinge/slide
            return array, slice(start, start + ndof)
        return array, index

    def check(self, mujoco_env: Any) -> None:
        """Raise `ValueError` for a key the env's model does not have."""
        for _, key, _ in self.edits:
            self._target(mujoco_env.model, key)

    def edit(self, mujoco_env: Any) -> None:
        model = mujoco_env.model
        for mode, key, value in self.edits:
            array, index = self._target(model, key)
            if array is model.opt:
                old = np.asarray(getattr(model.opt, index), dtype=float)
                new = value if mode == "set" else old * value
                if old.ndim == 0:
                    setattr(model.opt, index, float(new))
                else:
                    getattr(model.opt, index)[:] = new
            elif mode == "set":
                array[index] = value
            else:
                array[index] = array[index] * value
        mujoco.mj_setConst(model, mujoco_env.data)  # derived constants (subtree masses, ...)

    def __repr__(self) -> str:
        parts = [f"{mode} {key}={value.tolist()}" for mode, key, value in self.edits]
        return f"{type(self).__name__}({', '.join(parts)})"
