"""Small networks and synthetic batches shared by the tests."""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Bounded

from aptrl_torchrl.models import make_actor, make_critic

OBS, ACT, HIDDEN = 3, 2, (16, 16)


def action_spec(low: float = -1.0, high: float = 1.0) -> Bounded:
    return Bounded(low, high, shape=(ACT,))


def small_actor(seed: int, low: float = -1.0, high: float = 1.0):
    torch.manual_seed(seed)
    return make_actor(OBS, action_spec(low, high), HIDDEN)


def small_critic(seed: int):
    torch.manual_seed(seed)
    return make_critic(OBS, ACT, HIDDEN)


def random_batch(batch: int = 32, seed: int = 0) -> TensorDict:
    g = torch.Generator().manual_seed(seed)
    return TensorDict(
        {
            "observation": torch.randn(batch, OBS, generator=g),
            "action": torch.rand(batch, ACT, generator=g) * 2 - 1,
            "next": {
                "observation": torch.randn(batch, OBS, generator=g),
                "reward": torch.randn(batch, 1, generator=g),
                "done": torch.zeros(batch, 1, dtype=torch.bool),
                "terminated": torch.zeros(batch, 1, dtype=torch.bool),
            },
        },
        [batch],
    )


def untrained_checkpoint(path, task: str, hidden=(32, 32), seed: int = 7, **extra):
    """A checkpoint of a fresh SAC agent on `task`: (path, env, actor, loss)."""
    from torchrl.objectives import SACLoss

    from aptrl_torchrl import make_env, save_checkpoint
    from aptrl_torchrl.run import make_actor_critic

    env = make_env(task)
    torch.manual_seed(seed)
    actor, critic = make_actor_critic(env, list(hidden))
    loss = SACLoss(actor, critic, action_spec=env.action_spec)
    save_checkpoint(
        path,
        actor=actor,
        qvalue_params=loss.qvalue_network_params,
        env=env,
        task=task,
        hidden=list(hidden),
        **extra,
    )
    return path, env, actor, loss


def untrained_halfcheetah_checkpoint(path, hidden=(32, 32), seed: int = 7, **extra):
    """`untrained_checkpoint` on the HalfCheetah source."""
    return untrained_checkpoint(path, "halfcheetah/damping/source", hidden, seed, **extra)


def launch_in_process(script: str, run_dir, overrides=()):
    """`python trainers/<script>.py <overrides> hydra.run.dir=<run_dir>` in this process, as
    Hydra runs it (its config set, the run folder made); returns what `main` returned, or
    the `SystemExit` that it raised (a bad config's `error: ...` line)."""
    import importlib.util
    from pathlib import Path

    from hydra import compose, initialize_config_dir
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import open_dict

    trainers = Path(__file__).resolve().parents[1] / "trainers"
    spec = importlib.util.spec_from_file_location(f"trainers_{script}", trainers / f"{script}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    overrides = [*overrides, f"hydra.run.dir={run_dir}"]
    with initialize_config_dir(str(trainers / "config"), version_base=None):
        cfg = compose(script, overrides, return_hydra_config=True)
    with open_dict(cfg):
        cfg.hydra.runtime.output_dir = str(Path(run_dir).resolve())
    HydraConfig.instance().set_config(cfg)
    Path(run_dir).mkdir(parents=True, exist_ok=True)
    with open_dict(cfg):
        del cfg["hydra"]
    try:
        return module.main.__wrapped__(cfg)
    except SystemExit as exit_:
        return exit_


def apt_trainer(collector, loss, total_frames: int, optim_steps_per_batch: int, buffer):
    """torchrl's own `Trainer` over `collector` for `loss` (Adam, lr 3e-4), its replay buffer
    `buffer` filled and sampled by `ReplayBufferHook`; the stepper FutureWarning silenced."""
    import warnings

    from torchrl.trainers import Trainer

    from aptrl_torchrl.run import ReplayBufferHook

    warnings.filterwarnings("ignore", message=".*OptimizationStepper.*", category=FutureWarning)
    trainer = Trainer(
        collector=collector,
        total_frames=total_frames,
        frame_skip=1,
        optim_steps_per_batch=optim_steps_per_batch,
        loss_module=loss,
        optimizer=torch.optim.Adam(loss.parameters(), lr=3e-4),
        progress_bar=False,
    )
    ReplayBufferHook(buffer, flatten_tensordicts=True).register(trainer)
    return trainer


def wandb_records(path):
    """The protobuf records of an offline W&B run file (`run-<id>.wandb`): a 7-byte header,
    then LevelDB's log format, 32 KiB blocks of chunks (crc32, length, type: 1 full, 2 first,
    3 middle, 4 last), each record a `wandb_internal_pb2.Record`."""
    import struct

    from wandb.proto import wandb_internal_pb2

    data, block = path.read_bytes(), 32768
    assert data[:4] == b":W&B", "not a W&B run file"
    pos, chunks = 7, []
    while pos + 7 <= len(data):
        left = block - pos % block
        _crc, length, kind = struct.unpack("<IHB", data[pos : pos + 7])
        if left < 7 or (kind == 0 and length == 0):  # a block's zero-filled tail
            pos += left
            continue
        chunks.append(data[pos + 7 : pos + 7 + length])
        pos += 7 + length
        if kind in (1, 4):
            record = wandb_internal_pb2.Record()
            record.ParseFromString(b"".join(chunks))
            chunks = []
            yield record


def wandb_run_facts(path) -> dict:
    """An offline W&B run file's name, tags, group and summary (key -> JSON text)."""
    facts: dict = {"summary": {}}
    for record in wandb_records(path):
        kind = record.WhichOneof("record_type")
        if kind == "run":
            facts.update(
                name=record.run.display_name, tags=list(record.run.tags), group=record.run.run_group
            )
        elif kind == "summary":
            for item in record.summary.update:
                facts["summary"][item.key or "/".join(item.nested_key)] = item.value_json
    return facts
