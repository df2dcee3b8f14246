"""Exact resume: everything a `Driver` needs to continue, in one file written at each evaluation
and at the batch where a first stop signal ends the training.

The resume file (`resume.pt`, written atomically) holds, for every run: the loss's parameters
and target networks (alpha, the source actor and critic included), its replay buffer, its
counters and eval schedule, every random stream (warm-up and exploration noise, the buffer's
sampling, the torchrl modules' RNG fork) and its training env's mid-episode state (the MuJoCo
integration state, the gymnasium RNG, the time-limit counter); for every updater its optimiser
state and random streams; the driver's current env tensordict; the tau hooks' state. Loading it
into a driver built from the same config continues the runs where they were: bit for bit with
the eager updater, up to float rounding with the fused one (its ensemble is rebuilt from the
restored losses).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import torch
from tensordict import TensorDict
from torchrl.envs import EnvBase

from ..checkpoint import save_atomically
from .metrics import MetricsTable

FORMAT = "aptrl-torchrl/resume-v1"
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def _gym_env(env: EnvBase) -> Any:
    base = getattr(env, "base_env", env)
    return base._env  # the gymnasium env (with its wrappers) inside torchrl's GymEnv


def env_state(env: EnvBase) -> dict[str, Any]:
    """A gymnasium MuJoCo env's mid-episode state: MuJoCo's integration state, the env's RNG
    and the time-limit counter."""
    gym_env = _gym_env(env)
    unwrapped = gym_env.unwrapped
    size = mujoco.mj_stateSize(unwrapped.model, _STATE)
    physics = np.empty(size)
    mujoco.mj_getState(unwrapped.model, unwrapped.data, physics, _STATE)
    return {
        "physics": torch.from_numpy(physics),
        "rng": unwrapped.np_random.bit_generator.state,
        "elapsed_steps": getattr(gym_env, "_elapsed_steps", None),
    }


def set_env_state(env: EnvBase, state: dict[str, Any]) -> None:
    gym_env = _gym_env(env)
    unwrapped = gym_env.unwrapped
    mujoco.mj_setState(unwrapped.model, unwrapped.data, state["physics"].numpy(), _STATE)
    mujoco.mj_forward(unwrapped.model, unwrapped.data)
    unwrapped.np_random.bit_generator.state = state["rng"]
    if state["elapsed_steps"] is not None:
        gym_env._elapsed_steps = state["elapsed_steps"]


def truncate_table(table: MetricsTable, frames: float) -> None:
    """Drop rows after `frames` (written after the resume file, by a run that then died); the
    kept lines stay as they were written."""
    if not table.path.exists():
        return
    header, *lines = table.path.read_text().splitlines(keepends=True)
    column = next(csv.reader([header])).index("frames")
    kept = [line for line in lines if float(next(csv.reader([line]))[column]) <= frames]
    if len(kept) < len(lines):
        tmp = table.path.with_suffix(".csv.tmp")
        tmp.write_text(header + "".join(kept))
        tmp.replace(table.path)


def save(driver: Any, path: str | Path, extra: dict[str, Any] | None = None) -> Path:
    """Write `driver`'s state to `path` atomically (weights synced into the torchrl modules
    first, as before an evaluation); `extra` is stored with it (e.g. the launch config)."""
    path = Path(path)
    for updater in driver.updaters:
        updater.sync()
    payload = {
        "format": FORMAT,
        "runs": [run.state_dict() for run in driver.runs],
        "updaters": [updater.state_dict() for updater in driver.updaters],
        "env": None if driver._state is None else driver._state.to_dict(),
        "tau": [hook.state_dict() for hook in driver.relative_transfer],
        "extra": extra or {},
    }
    return save_atomically(payload, path)


def read(path: str | Path) -> dict[str, Any]:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"No resume file at {path}: nothing to resume.")
    payload = torch.load(path, map_location="cpu", weights_only=True)
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ValueError(f"{path} is not an aptrl-torchrl resume file ({FORMAT}).")
    return payload


def load(driver: Any, payload: dict[str, Any]) -> None:
    """Continue `driver` (built from the same config) from a `read` payload."""
    if len(payload["runs"]) != len(driver.runs):
        raise ValueError(
            f"The resume file holds {len(payload['runs'])} runs, the driver {len(driver.runs)}."
        )
    driver.env.reset()  # starts the batched env; the runs' env states are restored below
    for run, state in zip(driver.runs, payload["runs"], strict=True):
        run.load_state_dict(state)
    for updater, state in zip(driver.updaters, payload["updaters"], strict=True):
        updater.load_state_dict(state)
    for hook, state in zip(driver.relative_transfer, payload["tau"], strict=True):
        hook.load_state_dict(state)
    if payload["env"] is not None:
        driver._state = TensorDict(payload["env"], batch_size=[len(driver.runs)])
