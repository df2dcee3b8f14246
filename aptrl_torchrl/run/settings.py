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


# who acts (`CollectSettings.behaviour`) and what is deployed (`RunSettings.deploy`)
BEHAVIOURS = ("target", "worth", "guarded", "returns", "evidence")
DEPLOYS = ("target", "worth", "returns", "episodes", "evidence")
# how APT-RL's target actor (and critic) start their updates (`RunSettings.init_target`)
INIT_TARGETS = ("scratch", "source", "guarded")
# which critic a source floor keeps with a source's best actor (`RunSettings.source_floor_critic`)
FLOOR_CRITICS = ("best", "trained")
# what a config saved before `source_floor_critic` existed ran: the floor's first form
FLOOR_CRITIC_BEFORE_OPTION = "best"
# what a source's reward rate is measured against before the target actor or random actions
# played (`RunSettings.rate_reference`), and what a config saved before the option ran
RATE_REFERENCES = ("sources", "none")
RATE_REFERENCE_BEFORE_OPTION = "none"


def _choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}.")


def probed_candidates(
    sources: int, source_frames: int, probe_frames: int | None, random_probe: bool
) -> int:
    """How many warm-up candidates play a probe (`CollectSettings.source_probe_frames`): the
    `sources`, and random actions where `random_probe`; 0 where no probes run (no probe
    length, one candidate, or probes that would fill the `source_frames`: then the sources
    share them in equal blocks, `probes_do_not_fit` says so)."""
    candidates = sources + int(random_probe)
    if probe_frames is None or candidates < 2:
        return 0
    return candidates if candidates * probe_frames < source_frames else 0


def probes_do_not_fit(
    sources: int, source_frames: int, probe_frames: int | None, random_probe: bool
) -> str | None:
    """Why the probes asked for do not run (a warning for the run's log), or None: they run,
    or none were asked for (no probe length, one source without `random_probe`, or no
    source-acted frames: the warm-up is all random already)."""
    candidates = sources + int(random_probe)
    if probe_frames is None or candidates < 2 or not source_frames:
        return None
    if probed_candidates(sources, source_frames, probe_frames, random_probe):
        return None
    return (
        f"{candidates} warm-up probes of {probe_frames} frames do not fit in the "
        f"{source_frames} source-acted warm-up frames: no probe runs, and "
        + ("the sources share them in equal blocks" if sources > 1 else "the source acts in all")
        + " (lengthen the warm-up or shorten collector.source_probe_frames)."
    )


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
    knows the sources).

    `behaviour`: who acts after the warm-up. ``"target"``: the target actor pi_phi (the
    paper). ``"worth"`` (APT-RL only): at each episode's start, the source actor mu_psi if the
    last update round's A_S - A_T was > 0 (the source is worth more), else pi_phi; so the
    source's own updates see its own data (docs/design.md section 13). ``"guarded"``: as
    ``"worth"``, and the source's measured reward per step must also be at least the target
    actor's (`EpisodeLedger.source_earns_more`, the return guard's evidence), so that a
    source whose critic still rates it by its source task does not play the episodes.
    ``"returns"``: at each episode's start, the candidate source if its last whole training
    episode returned at least the target actor's last one (or either has none yet), else
    pi_phi, by the returns alone; and whichever of the two has not acted for
    `refresh_frames` frames plays the episode instead, its reward window emptied first, so
    that both returns stay those of current weights (docs/design.md section 22)."""

    total_frames: int = 100_000
    frames_per_batch: int = 50
    init_random_frames: int = 5000
    learning_starts: int | None = None
    source_frames: int = 0
    source_probe_frames: int | None = None
    random_probe: bool = False
    behaviour: str = "target"
    refresh_frames: int = 5000

    def __post_init__(self) -> None:
        _choice("collector behaviour", self.behaviour, BEHAVIOURS)
        _positive("refresh_frames", self.refresh_frames)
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
class RunSettings:
    """Everything one run needs besides its loss: task, seed, device and the groups above.

    `tracked` names loss outputs averaged into each eval row (e.g. APT-RL's ``beta``).
    `deploy`: the policy the run hands its user, evaluated as `eval_return` and saved in its
    checkpoint. ``"target"``: the target actor. APT-RL only, choices from training data,
    never from evaluations: ``"returns"``: the source actor while its last 1000 training
    frames earned at least the reward per step of the target actor's last 1000 (before the
    target actor acted: of the random warm-up's; before any frame: the source;
    `EpisodeLedger.source_earns_more`); ``"worth"``: the source while the last update
    round's A_S - A_T is > 0 (and before any update), by the critics; ``"episodes"``: the source
    while its last whole training episode returned at least the target actor's (or the
    target actor has none), the evidence of `collector.behaviour="returns"`; a rate per step
    favours an actor whose episodes end early (Ant, docs/design.md section 22).
    `deploy_refresh_frames` (``deploy="returns"``; None: off): when the deployed source has not
    acted for this many frames, it plays the next training episode, its reward window emptied
    first, so that the comparison and the source floor see the source's current weights; the
    source update J1(psi) goes on changing them while the target actor acts (docs/design.md
    section 22).

    `init_target` (APT-RL only): what the target actor pi_phi is at the first update.
    ``"scratch"``: fresh weights (the paper). ``"source"``: a copy of the source actor mu_psi,
    and, where the source has its own critic, the target critic (and its delayed copy) a copy
    of that critic. ``"guarded"``: ``"source"`` if the warm-up's source-acted frames earned at
    least the reward per step of its random frames (`EpisodeLedger.source_earns_more`), else
    ``"scratch"``: an adversarial source is not copied. Needs a source of the target actor's
    widths.

    `source_floor` (APT-RL only): keep each source's weights of its best whole training
    episode and put them back after one that earned less per step than its first, unchanged
    episode did (`SourceFloor`), so that the source update J1(psi) cannot leave a source
    worse than it came. False: the source update runs unchecked (the paper, the authors'
    code). `source_floor_critic`: which of the source's own critics comes back with it.
    ``"trained"`` (default, design section 19): the one of the best episode after updates
    began; an actor kept before (the warm-up's unchanged source) comes back alone, and its
    critic keeps what it learnt rather than returning to its untrained start. ``"best"``
    (the floor's first form): the one of the best episode, whenever that was.

    `rate_reference` (APT-RL only): what each source's recent reward per step is measured
    against (`EpisodeLedger.source_rate_gap`: the return guard, `deploy="returns"`,
    `behaviour="guarded"`) before the target actor or random actions have played, as after a
    warm-up the sources played throughout. ``"sources"`` (default, design section 20): the
    best other source's; ``"none"``: nothing, each source unchecked until then.

    ``behaviour="evidence"`` with ``deploy="evidence"`` (APT-RL only): `EvidenceChoice`, who
    acts and who is deployed by fresh training returns; `evidence_max_age`: updates an
    episode's return stays evidence of its actor; `evidence_z`: the deployed actor's lower
    bound is its mean fresh return minus this many standard errors.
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
    deploy: str = "target"
    deploy_refresh_frames: int | None = None
    init_target: str = "scratch"
    source_floor: bool = False
    source_floor_critic: str = "trained"
    rate_reference: str = "sources"
    evidence_max_age: int = 5000
    evidence_z: float = 1.0

    def __post_init__(self) -> None:
        _choice("deploy", self.deploy, DEPLOYS)
        if (self.deploy == "evidence") != (self.collect.behaviour == "evidence"):
            raise ValueError(
                "collector.behaviour=evidence and deploy=evidence are one choice "
                f"(`EvidenceChoice`): set both, got behaviour={self.collect.behaviour!r}, "
                f"deploy={self.deploy!r}."
            )
        _positive("evidence_max_age", self.evidence_max_age)
        if self.deploy_refresh_frames is not None:
            _positive("deploy_refresh_frames", self.deploy_refresh_frames)
            if self.deploy != "returns":
                raise ValueError(
                    f"deploy_refresh_frames refreshes the evidence of deploy='returns'; got "
                    f"deploy={self.deploy!r} (set deploy_refresh_frames=null)."
                )
        _choice("rate_reference", self.rate_reference, RATE_REFERENCES)
        _choice("init_target", self.init_target, INIT_TARGETS)
        _choice("source_floor_critic", self.source_floor_critic, FLOOR_CRITICS)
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
