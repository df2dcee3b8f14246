"""`BodyGeometry`: capsule lengths and geom radii of a MuJoCo model (table `table:exp`).

Edits go through `mujoco.MjSpec` and a recompile, so masses, inertias and centres of mass follow
the new geometry (`inertiafromgeom`). Editing `geom_size`/`body_pos` of a compiled model would
leave them at the source's values. Models whose XML sets `settotalmass` (HalfCheetah) still
renormalise the total mass after the edit.

Put `BodyGeometry` before other model transforms (e.g. `JointDamping`): it recompiles the XML,
which drops edits made to the compiled model before it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from .mujoco_model import MujocoModelTransform, swap_model

_CAPSULE_LIKE = (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER))


@dataclass(frozen=True)
class GeomEdit:
    """One geom's edit.

    Args:
        length_scale: multiply the capsule's `fromto` vector (its start stays put).
        radius: the geom's new radius, `size[0]` (capsule, cylinder or sphere).
        carry_children: the child bodies of the geom's body move with the capsule's end, so a
            shorter shin also lifts the foot (the default). ``False`` edits the capsule alone.
    """

    length_scale: float | None = None
    radius: float | None = None
    carry_children: bool = True

    def __post_init__(self) -> None:
        for name in ("length_scale", "radius"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value}.")


class BodyGeometry(MujocoModelTransform):
    """Edit named geoms, e.g. ``BodyGeometry({"right_shin1": GeomEdit(length_scale=1/6)})``."""

    def __init__(self, edits: Mapping[str, GeomEdit]) -> None:
        super().__init__()
        self.edits = {
            name: GeomEdit(**e) if isinstance(e, Mapping) else e for name, e in edits.items()
        }

    def compile_spec(self, xml_path: str) -> Any:
        """The edited model, compiled from the XML at `xml_path`."""
        spec = mujoco.MjSpec.from_file(xml_path)
        for name, edit in self.edits.items():
            geom = spec.geom(name)
            if geom is None:
                valid = sorted(
                    g.name for g in spec.worldbody.find_all(mujoco.mjtObj.mjOBJ_GEOM) if g.name
                )
                raise ValueError(f"Unknown geom {name!r}; the model's named geoms are {valid}.")
            if edit.length_scale is not None:
                _scale_capsule(geom, name, edit.length_scale, edit.carry_children)
            if edit.radius is not None:
                size = np.array(geom.size, dtype=float)
                size[0] = edit.radius
                geom.size = size
        return spec.compile()

    def edit(self, mujoco_env: Any) -> None:
        swap_model(mujoco_env, self.compile_spec(mujoco_env.fullpath))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.edits})"


def _scale_capsule(geom: Any, name: str, scale: float, carry_children: bool) -> None:
    fromto = np.array(geom.fromto, dtype=float)
    if int(geom.type) not in _CAPSULE_LIKE or not np.isfinite(fromto).all():
        raise ValueError(f"Geom {name!r} is not a capsule or cylinder given by `fromto`.")
    start, end = fromto[:3], fromto[3:]
    new_end = start + scale * (end - start)
    geom.fromto = np.concatenate([start, new_end])
    if carry_children:
        for child in geom.parent.bodies:
            child.pos = np.asarray(child.pos) + (new_end - end)
