"""REPAINT baseline: `python trainers/repaint.py task=halfcheetah/damping/T2`.

PPO (`REPAINTLoss`, a `ClipPPOLoss`) stepped by the project's `Driver`, with `REPAINTUpdater`
adding the source-policy batch, the advantage filter, the instance loss and the kickstarting
decay. Writes the common run folder (`config.yaml`, `metrics.csv`, `summary.json`,
`checkpoint.pt` holding the actor and the value network).
"""

from __future__ import annotations

import hydra
import torch
from omegaconf import DictConfig, OmegaConf
from script_support.cli import exit_on_help, script
from script_support.launch import Launch
from script_support.training import train, wandb_group, wandb_tags
from script_support.typed_settings import eval_settings, source_path, validate

from aptrl_torchrl.checkpoint import load_source
from aptrl_torchrl.models import make_actor, make_value
from aptrl_torchrl.objectives import REPAINTLoss
from aptrl_torchrl.run import CollectSettings, LogSettings, OptimSettings, Run, RunSettings
from aptrl_torchrl.run.loggers import make_logger
from aptrl_torchrl.run.repaint_updater import PPOSettings, REPAINTUpdater, minibatch_buffer
from aptrl_torchrl.run.streams import stream_seed
from aptrl_torchrl.tasks import make_env


@hydra.main(config_path="config", config_name="repaint", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    launch = Launch(cfg)
    cfg, folder = launch.cfg, launch.folder
    validate(cfg, "repaint")
    torch.set_num_threads(cfg.threads)
    folder.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(cfg, folder / "config.yaml", resolve=True)
    config = OmegaConf.to_container(cfg, resolve=True)
    frames, ppo = cfg.collector.frames_per_batch, cfg.ppo
    settings = RunSettings(
        task=cfg.task,
        seed=cfg.seed,
        algorithm="repaint",
        device=cfg.device,
        collect=CollectSettings(cfg.collector.total_frames, frames, init_random_frames=0),
        optim=OptimSettings(lr=ppo.lr, batch_size=ppo.minibatch, buffer_size=frames),
        eval=eval_settings(cfg),
        log=LogSettings(cfg.log_interval, cfg.wandb.mode, cfg.wandb.project),
    )
    env = make_env(cfg.task, seed=stream_seed(cfg.seed, "env"))
    source, _ = load_source(source_path(cfg), env)
    torch.manual_seed(stream_seed(cfg.seed, "init"))
    obs_size = env.observation_spec["observation"].shape[-1]
    actor = make_actor(obs_size, env.action_spec, cfg.model.hidden, return_log_prob=True)
    loss = REPAINTLoss(
        actor,
        make_value(obs_size, cfg.model.hidden),
        source,
        clip_epsilon=ppo.clip_epsilon,
        entropy_coeff=ppo.entropy_coeff,
        critic_coeff=ppo.critic_coeff,
        loss_critic_type="l2",
        normalize_advantage=True,
        **cfg.repaint,
    )
    name = f"repaint-{cfg.task}-s{cfg.seed}"
    logger = make_logger(
        folder,
        name,
        config,
        cfg.wandb.mode,
        cfg.wandb.project,
        wandb_group(cfg, "repaint", 1),
        cfg.logger,
        wandb_tags(cfg, "repaint"),
    )
    run = Run(
        settings,
        folder,
        loss,
        actor,
        env=env,
        critic_params=loss.critic_network_params,
        logger=logger,
        metadata={"critic": "state_value"},
        buffer=minibatch_buffer(frames, ppo.minibatch, cfg.device),
        resuming=launch.resuming,
    )
    updater = REPAINTUpdater(
        [run],
        [source],
        PPOSettings(ppo.epochs, ppo.gamma, ppo.lmbda, ppo.max_grad_norm),
    )
    train(cfg, [updater], launch=launch)


if __name__ == "__main__":
    exit_on_help("repaint", __doc__)
    main()
