"""What an APT-RL run's saved `config.yaml` ran with. A config saved before an option existed
lacks its key; the run ran with the value listed here (`OPTIONS_BEFORE`). A resume reads its
saved config, the finished experiments' configs are checked against today's commands, and the
reports describe the cells with it."""

from __future__ import annotations

from omegaconf import DictConfig, OmegaConf

from aptrl_torchrl.run.settings import FLOOR_CRITIC_BEFORE_OPTION, RATE_REFERENCE_BEFORE_OPTION

OPTIONS_BEFORE = {
    "loss.return_guard": False,
    "loss.update_order": "parallel",
    "loss.source_choice": "all",
    "loss.source_alpha": "shared",
    "collector.source_frames": 0,
    "collector.source_probe_frames": None,
    "collector.random_probe": False,
    "collector.behaviour": "target",
    "collector.refresh_frames": 5000,
    "deploy": "target",
    "deploy_refresh_frames": None,
    "init_target": "scratch",
    "source_floor": False,
    "source_floor_critic": FLOOR_CRITIC_BEFORE_OPTION,
    "rate_reference": RATE_REFERENCE_BEFORE_OPTION,
}
_ABSENT = object()


def with_options_before(cfg: DictConfig | dict) -> DictConfig:
    """A copy of an APT-RL config with every option it predates set to what its run ran with
    (`OPTIONS_BEFORE`); a config that names them all comes back equal."""
    filled = OmegaConf.create(OmegaConf.to_container(cfg) if isinstance(cfg, DictConfig) else cfg)
    for key, value in OPTIONS_BEFORE.items():
        if OmegaConf.select(filled, key, default=_ABSENT) is _ABSENT:
            OmegaConf.update(filled, key, value, force_add=True)
    return filled


def source_frames(collector: DictConfig) -> int:
    """APT-RL's warm-up frames that act with the source actor (the first ones):
    `collector.source_frames`, null for half of `init_random_frames`; 0 where the script has
    no such key (SAC, fine-tuning)."""
    frames = collector.get("source_frames", 0)
    return collector.init_random_frames // 2 if frames is None else int(frames)
