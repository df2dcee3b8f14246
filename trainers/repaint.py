"""REPAINT baseline: `python trainers/repaint.py task=halfcheetah/damping/T2`.

PPO (`REPAINTLoss`, a `ClipPPOLoss`) on `torchrl.trainers.Trainer`, with `REPAINTHook` adding
the source-policy batch, the advantage filter, the instance loss and the kickstarting decay.
Writes the common run folder (`config.yaml`, `metrics.csv`, `summary.json`, `checkpoint.pt`
holding the actor and the value network).
"""

from __future__ import annotations

from pathlib import Path

import hydra
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from torchrl.collectors import Collector
from torchrl.objectives.value import GAE
from torchrl.trainers import Trainer

from aptrl_torchrl.checkpoint import load_source, save_checkpoint
from aptrl_torchrl.models import make_actor, make_value
from aptrl_torchrl.objectives import REPAINTLoss
from aptrl_torchrl.tasks import make_env
from aptrl_torchrl.trainers.hooks import EvaluationHook, MetricsTable
from aptrl_torchrl.trainers.loggers import make_logger
from aptrl_torchrl.trainers.off_policy import (
    format_summary,
    source_from_config,
    train_and_summarize,
)
from aptrl_torchrl.trainers.repaint import REPAINTHook


@hydra.main(config_path="config", config_name="repaint", version_base=None)
def main(cfg: DictConfig) -> None:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    OmegaConf.save(cfg, run_dir / "config.yaml", resolve=True)
    config = OmegaConf.to_container(cfg, resolve=True)
    source_path = source_from_config(cfg)
    env, source_env = make_env(cfg.task, seed=cfg.seed), make_env(cfg.task, seed=cfg.seed + 1)
    source, _ = load_source(source_path, env)
    obs_size = env.observation_spec["observation"].shape[-1]
    actor = make_actor(obs_size, env.action_spec, cfg.model.hidden, return_log_prob=True)
    value = make_value(obs_size, cfg.model.hidden)
    loss = REPAINTLoss(
        actor,
        value,
        source,
        clip_epsilon=cfg.ppo.clip_epsilon,
        entropy_coeff=cfg.ppo.entropy_coeff,
        critic_coeff=cfg.ppo.critic_coeff,
        loss_critic_type="l2",
        normalize_advantage=True,
        **cfg.repaint,
    )
    advantage = GAE(gamma=cfg.ppo.gamma, lmbda=cfg.ppo.lmbda, value_network=value)
    frames = cfg.collector.frames_per_batch
    collector = Collector(
        env, actor, frames_per_batch=frames, total_frames=cfg.collector.total_frames
    )
    source_collector = Collector(source_env, source, frames_per_batch=frames, total_frames=-1)
    logger = make_logger(
        run_dir, f"repaint-{cfg.task}-s{cfg.seed}", config, cfg.wandb.mode, cfg.wandb.project
    )
    trainer = Trainer(
        collector=collector,
        total_frames=cfg.collector.total_frames,
        frame_skip=1,
        optim_steps_per_batch=cfg.ppo.epochs * frames // cfg.ppo.minibatch,
        loss_module=loss,
        optimizer=torch.optim.Adam(
            [p for p in loss.parameters() if p.requires_grad], lr=cfg.ppo.lr
        ),
        logger=logger,
        clip_grad_norm=True,
        clip_norm=cfg.ppo.max_grad_norm,
        progress_bar=cfg.progress_bar,
        log_interval=cfg.log_interval,
    )
    REPAINTHook(loss, advantage, source_collector, frames, cfg.ppo.minibatch).register(trainer)

    def save(row: dict[str, float]) -> None:
        save_checkpoint(
            run_dir / "checkpoint.pt",
            actor=actor,
            qvalue_params=loss.critic_network_params,
            env=env,
            task=cfg.task,
            hidden=list(cfg.model.hidden),
            config=config,
            metadata={"algorithm": "repaint", "seed": cfg.seed, "critic": "state_value", **row},
        )

    evaluation = EvaluationHook(
        make_env(cfg.task, seed=cfg.eval.seed),
        actor,
        MetricsTable(run_dir / "metrics.csv"),
        cfg.eval.interval,
        cfg.eval.episodes,
        cfg.eval.seed,
        cfg.eval.max_steps,
        on_eval=save,
    )
    evaluation.register(trainer)
    result = train_and_summarize(trainer, evaluation, run_dir, "repaint", cfg)
    logger.close()
    source_collector.shutdown()
    print(("Interrupted. " if result.interrupted else "") + f"Run folder: {run_dir}")
    print(format_summary(result.summary))


if __name__ == "__main__":
    main()
