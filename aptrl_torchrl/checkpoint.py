"""Checkpoints of trained agents and `load_source`, which turns one into a source actor mu_psi.

A checkpoint is a `torch.save`d dict holding the actor's and the twin critic's weights, the
env's observation and action specs (shapes and bounds), the task name, the run's config and
free-form metadata (frames, seed, eval return). Agents act on the task env's raw float32
observation: no observation normalisation is used, so there is nothing to fold into the actor.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from tensordict import TensorDict
from torchrl.data import Bounded
from torchrl.envs import EnvBase
from torchrl.modules import ProbabilisticActor, ValueOperator

from .models import make_actor, make_critic

FORMAT = "aptrl-torchrl/checkpoint-v1"
SHIPPED = Path(__file__).resolve().parents[1] / "checkpoints"


def env_signature(env: EnvBase) -> dict[str, Any]:
    """Observation and action shapes and action bounds, as stored in a checkpoint."""
    action_spec = env.action_spec
    return {
        "observation_shape": list(env.observation_spec["observation"].shape),
        "action_shape": list(action_spec.shape),
        "action_low": action_spec.space.low.tolist(),
        "action_high": action_spec.space.high.tolist(),
    }


def save_checkpoint(
    path: str | Path,
    *,
    actor: ProbabilisticActor,
    qvalue_params: TensorDict,
    env: EnvBase,
    task: str,
    hidden: list[int],
    config: dict[str, Any] | None = None,
    metadata: dict[str, Any] | None = None,
) -> Path:
    """Write a checkpoint atomically (a partial file never replaces a good one)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "format": FORMAT,
        "task": task,
        "hidden": list(hidden),
        **env_signature(env),
        "actor": actor.state_dict(),
        "qvalue": qvalue_params.detach().flatten_keys(".").to_dict(),
        "config": config or {},
        "metadata": metadata or {},
    }
    return save_atomically(payload, path)


def save_atomically(payload: dict[str, Any], path: str | Path) -> Path:
    """`torch.save` to a temporary file, then rename: a partial file never replaces a good one."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(payload, tmp)
    tmp.replace(path)
    return path


def read_checkpoint(path: str | Path) -> dict[str, Any]:
    """A checkpoint's payload, loaded with `weights_only=True` (no pickled code runs).

    Raises `FileNotFoundError` for a missing file and `ValueError`, naming the path, for a
    file torch cannot read (truncated, corrupt, or holding objects other than tensors and
    plain data), for a foreign file, and for weights holding NaN or inf.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"No checkpoint at {path}.")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises several types for unreadable files
        reason = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise ValueError(
            f"{path} cannot be read as a checkpoint: it is truncated, corrupt or holds more than "
            f"tensors and plain data ({type(error).__name__}: {reason})."
        ) from error
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ValueError(f"{path} is not an aptrl-torchrl checkpoint ({FORMAT}).")
    for part in ("actor", "qvalue"):
        for key, value in payload.get(part, {}).items():
            if torch.is_tensor(value) and value.is_floating_point() and not value.isfinite().all():
                raise ValueError(f"{path} holds NaN or inf weights ({part}: {key}); refusing it.")
    return payload


def check_compatible(payload: dict[str, Any], env: EnvBase) -> None:
    """Raise a ValueError naming both shapes when the checkpoint's specs differ from `env`'s."""
    target = env_signature(env)
    for key in ("observation_shape", "action_shape", "action_low", "action_high"):
        if list(payload[key]) != list(target[key]):
            raise ValueError(
                f"Checkpoint of task {payload['task']!r} does not match the env: "
                f"{key} is {payload[key]} in the checkpoint but {target[key]} in the env."
            )


def load_source(
    path: str | Path, env: EnvBase | None = None
) -> tuple[ProbabilisticActor, dict[str, Any]]:
    """Load a checkpoint's actor as a source policy mu_psi.

    Returns the actor (acting on the env's raw `observation`) and a dict with the checkpoint's
    task, config, metadata and specs. With `env`, the specs are checked first.
    """
    payload = read_checkpoint(path)
    if env is not None:
        check_compatible(payload, env)
    actor = build_actor(payload)
    info = {k: v for k, v in payload.items() if k not in ("actor", "qvalue")}
    return actor, info


def build_actor(payload: dict[str, Any]) -> ProbabilisticActor:
    spec = Bounded(
        low=torch.tensor(payload["action_low"]),
        high=torch.tensor(payload["action_high"]),
        shape=torch.Size(payload["action_shape"]),
    )
    actor = make_actor(payload["observation_shape"][-1], spec, hidden=payload["hidden"])
    actor.load_state_dict(payload["actor"])
    return actor


def load_qvalue_params(path: str | Path) -> TensorDict:
    """The twin critic's stacked weights, as `SACLoss.qvalue_network_params` holds them."""
    return qvalue_params_of(read_checkpoint(path))


def qvalue_params_of(payload: dict[str, Any]) -> TensorDict:
    return TensorDict(payload["qvalue"]).unflatten_keys(".")


def load_source_critic(path: str | Path) -> tuple[ValueOperator, TensorDict]:
    """A checkpoint's twin critic, for `APTLoss(..., source_critic="own")`: the Q(s, a) module
    of its architecture and the stacked weights of both critics (`source_qvalue_params`)."""
    payload = read_checkpoint(path)
    return build_critic(payload), qvalue_params_of(payload)


def build_critic(payload: dict[str, Any]) -> ValueOperator:
    """An (untrained) critic module of the checkpoint's architecture."""
    obs_size, action_size = payload["observation_shape"][-1], payload["action_shape"][-1]
    return make_critic(obs_size, action_size, payload["hidden"])


def resolve_source(task: str, source: str | Path | None = None, shipped: Path = SHIPPED) -> Path:
    """`source`, or the shipped `checkpoints/<robot>_source.pt` of the task's robot."""
    if source is not None:
        return Path(source)
    robot = task.split("/")[0]
    path = shipped / f"{robot}_source.pt"
    if not path.exists():
        names = sorted(p.name for p in shipped.glob("*_source.pt"))
        raise FileNotFoundError(
            f"No shipped {robot} source ({path.name}; shipped: {names}). Train one with "
            f"`python trainers/sac.py task={robot}/.../source` and pass source=<run>/checkpoint.pt."
        )
    return path
