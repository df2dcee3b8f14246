"""Deterministic evaluation of any checkpoint on any task, with the scripts' eval episodes.

    python trainers/evaluate.py checkpoint=checkpoints/halfcheetah_source.pt \
        task=halfcheetah/damping/T2 episodes=10

Prints the mean, std and per-episode returns (episode i seeded with `seed + i`, as every
run's evaluation). Writes nothing, unless `video=true`: then episode 0 is also recorded as
`<video_dir>/<task>.mp4` in real time (MuJoCo's offscreen renderer; MUJOCO_GL defaults to egl).
"""

from __future__ import annotations

from pathlib import Path

import hydra
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script
from script_support.typed_settings import register_config_tasks

from aptrl_torchrl import load_source, make_env
from aptrl_torchrl.device import resolve_device
from aptrl_torchrl.run.evaluation import evaluate_policy, on_device
from aptrl_torchrl.run.video import real_time_fps, record_episode, use_default_gl


@hydra.main(config_path="config", config_name="evaluate", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    if int(cfg.episodes) < 1 or int(cfg.max_steps) < 1 or int(cfg.threads) < 1:
        raise ValueError("episodes, max_steps and threads must be >= 1.")
    torch.set_num_threads(cfg.threads)
    register_config_tasks(cfg)
    path = Path(hydra.utils.to_absolute_path(cfg.checkpoint))
    _, info = load_source(path)
    task = cfg.task or info["task"]
    env = make_env(task)
    actor, _ = load_source(path, env)  # checks the checkpoint's specs against the task
    device = resolve_device(cfg.device)
    policy = on_device(actor.to(device), device)
    returns = torch.tensor(evaluate_policy(env, policy, cfg.episodes, cfg.seed, cfg.max_steps))
    std = returns.std().item() if len(returns) > 1 else 0.0
    print(f"{path} on {task}: {returns.mean().item():.1f} ± {std:.1f} over {len(returns)} episodes")
    print("per episode: " + ", ".join(f"{r:.1f}" for r in returns.tolist()))
    if cfg.video:
        folder = path.parent / "videos" if cfg.video_dir is None else cfg.video_dir
        size = tuple(int(v) for v in cfg.video_size)
        video = record_episode(
            lambda: make_env(task, render=size),
            policy,
            Path(hydra.utils.to_absolute_path(str(folder))),
            task.replace("/", "_"),
            cfg.seed,
            cfg.max_steps,
            real_time_fps(env),
        )
        print(f"video of episode 0: {video}")


if __name__ == "__main__":
    exit_on_help("evaluate", __doc__)
    use_default_gl()
    main()
