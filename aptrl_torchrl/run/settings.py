"""Typed settings of a training run. The scripts turn their Hydra config into these; the library
never reads a config key.

Defaults are the paper's hyperparameters (appendix `table:algo_params`): 4x200 networks,
lr 3e-4, replay 1e5, batch 64, 50 updates per 50 collected frames, 1000-step episodes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

PAPER_HIDDEN = (200, 200, 200, 200)


def _positive(name: str, value: float, allow_zero: bool = False) -> None:
    if not (value >= 0 if allow_zero else value > 0):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be {bound}, got {value!r}.")


# who acts after the warm-up and who is deployed (`ChoiceSettings.rule`, `actor_choice`)
CHOICE_RULES = ("target", "worth", "evidence")


def _choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}.")


@dataclass(frozen=True)
class SACSettings:
    """The SAC-family objective: networks, discount, critic loss and temperature."""

    hidden: tuple[int, ...] = PAPER_HIDDEN
    gamma: float = 0.99
    loss_function: str = "l2"
    alpha_init: float = 0.2
    fixed_alpha: bool = False

    def __post_init__(self) -> None:
        if not 0 < self.gamma <= 1:
            raise ValueError(f"gamma must be in (0, 1], got {self.gamma}.")
        _positive("alpha_init", self.alpha_init)
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))


@dataclass(frozen=True)
class OptimSettings:
    """Adam learning rates, updates per frame, minibatch and the target critics' Polyak rate.

    `source_lr` is APT-RL's alpha_S (Algorithm `alg:apt_rl`) for the source actor and its
    own critic; None: `lr`. `grad_clip`: clip each run's gradient to this total norm (None:
    off, as in the paper).
    """

    lr: float = 3e-4
    alpha_lr: float = 3e-4
    source_lr: float | None = None
    utd: float = 1.0
    batch_size: int = 64
    buffer_size: int = 100_000
    target_update_rate: float = 0.005
    grad_clip: float | None = None

    def __post_init__(self) -> None:
        if self.grad_clip is not None:
            _positive("grad_clip", self.grad_clip)
        _positive("lr", self.lr)
        _positive("alpha_lr", self.alpha_lr)
        if self.source_lr is not None:
            _positive("source_lr", self.source_lr)
        _positive("utd", self.utd, allow_zero=True)
        _positive("batch_size", self.batch_size)
        _positive("buffer_size", self.buffer_size)
        if not 0 < self.target_update_rate <= 1:
            raise ValueError(
                f"target_update_rate must be in (0, 1], got {self.target_update_rate}."
            )


@dataclass(frozen=True)
class CollectSettings:
    """Frames: the budget, one batch between two update rounds, the warm-up, and the frame of
    the first update (`learning_starts`; None: the end of the warm-up). APT-RL acts with its
    source actor for the first `source_frames` frames of the warm-up, at random for the rest;
    other learners act at random throughout it. Several sources share those frames: one equal
    block each, source 0 first, each block from a reset; or (`source_probe_frames`) a probe of
    that many frames each, from a reset, then the source of the largest probe reward per step
    for the rest, the warm-up's last episode cut at its end (docs/design.md section 21; probes
    that would fill the source frames give the equal blocks). `random_probe`: uniform random
    actions are one more candidate, probed after the sources (one source too), and play the
    rest if they earned more per step than every source; their frames then measure what a
    source earns before the target actor acts (the return guard's reference). Probes that do
    not fit in the source frames do not run, with a warning (`probes_do_not_fit`; the updater
    knows the sources)."""

    total_frames: int = 100_000
    frames_per_batch: int = 50
    init_random_frames: int = 5000
    learning_starts: int | None = None
    source_frames: int = 0
    source_probe_frames: int | None = None
    random_probe: bool = False

    def __post_init__(self) -> None:
        _positive("total_frames", self.total_frames)
        _positive("frames_per_batch", self.frames_per_batch)
        _positive("init_random_frames", self.init_random_frames, allow_zero=True)
        _positive("source_frames", self.source_frames, allow_zero=True)
        if self.source_frames > self.init_random_frames:
            raise ValueError(
                f"source_frames ({self.source_frames}) are part of the warm-up and cannot "
                f"exceed init_random_frames ({self.init_random_frames})."
            )
        probe = self.source_probe_frames
        if self.random_probe and probe is None:
            raise ValueError(
                "random_probe needs source_probe_frames, the probes' length (for the equal "
                "blocks of before, set random_probe=false too)."
            )
        if probe is not None:
            _positive("source_probe_frames", probe)
            if probe % self.frames_per_batch:  # the probes' rewards are in when the best is chosen
                raise ValueError(
                    f"source_probe_frames ({probe}) must be a multiple of frames_per_batch "
                    f"({self.frames_per_batch})."
                )

    @property
    def first_update(self) -> int:
        """Frames collected before the first update: at least the random warm-up."""
        start = self.learning_starts
        return self.init_random_frames if start is None else max(start, self.init_random_frames)


@dataclass(frozen=True)
class EvalSettings:
    """Deterministic evaluation every `interval` frames; episode i of each uses `seed + i`."""

    interval: int = 5000
    episodes: int = 5
    seed: int = 1000
    max_steps: int = 1000

    def __post_init__(self) -> None:
        _positive("eval interval", self.interval)
        _positive("eval episodes", self.episodes)
        _positive("eval max_steps", self.max_steps)


@dataclass(frozen=True)
class LogSettings:
    """Loss scalars every `interval` frames to CSV, and to W&B in `wandb_mode`."""

    interval: int = 1000
    wandb_mode: str = "offline"
    wandb_project: str = "aptrl-torchrl"

    def __post_init__(self) -> None:
        if self.wandb_mode not in ("offline", "online", "disabled"):
            raise ValueError(
                f"wandb mode must be offline, online or disabled, got {self.wandb_mode!r}."
            )


@dataclass(frozen=True)
class ChoiceSettings:
    """Who acts and who is deployed in an APT-RL run (`actor_choice.make_actor_choice`).

    `rule`: ``"target"``: the target actor pi_phi acts after the warm-up and is deployed (the
    paper, the authors' code; `TargetChoice`). ``"worth"``: at each training episode's start
    the source acts if the last update round's A_S - A_T was > 0, and the source is deployed
    while its last 1000 training frames earned at least the target actor's reward per step
    (`WorthChoice`, docs/design.md sections 13, 21). ``"evidence"``: by fresh training
    returns, `max_age` and `z` (`EvidenceChoice`, docs/design.md section 25).

    `source_floor`: keep each source's weights of its best whole training episode and put them
    back after one that earned less per step than its first (`SourceFloor`, design section
    18); False: the source update runs unchecked (the paper, the authors' code).
    """

    rule: str = "target"
    source_floor: bool = False
    max_age: int = 5000
    z: float = 1.0

    def __post_init__(self) -> None:
        _choice("choice rule", self.rule, CHOICE_RULES)
        _positive("choice max_age", self.max_age)
        _positive("choice z", self.z, allow_zero=True)


@dataclass(frozen=True)
class RunSettings:
    """Everything one run needs besides its loss: task, seed, device and the groups above.

    `tracked` names loss outputs averaged into each eval row (e.g. APT-RL's ``beta``).
    `choice`: who acts after the warm-up and who is deployed, APT-RL's only
    (`ChoiceSettings`, `aptrl_torchrl.actor_choice`).
    """

    task: str
    seed: int = 0
    algorithm: str = "sac"
    device: str = "cpu"
    collect: CollectSettings = field(default_factory=CollectSettings)
    optim: OptimSettings = field(default_factory=OptimSettings)
    eval: EvalSettings = field(default_factory=EvalSettings)
    log: LogSettings = field(default_factory=LogSettings)
    tracked: tuple[str, ...] = ()
    choice: ChoiceSettings = field(default_factory=ChoiceSettings)

    def __post_init__(self) -> None:
        first = self.collect.first_update
        if self.updates_per_batch and self.collect.total_frames <= first:
            raise ValueError(
                f"total_frames ({self.collect.total_frames}) is at or below the first update "
                f"at {first} frames (init_random_frames={self.collect.init_random_frames}, "
                f"learning_starts={self.collect.learning_starts}): the run could make no "
                "update. Raise collector.total_frames or lower collector.init_random_frames "
                "(and collector.learning_starts)."
            )

    @property
    def updates_per_batch(self) -> int:
        return int(self.collect.frames_per_batch * self.optim.utd)
