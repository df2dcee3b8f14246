"""The fast path (`FusedUpdate`) computes exactly `APTLoss`'s / `SACLoss`'s losses and gradients."""

from __future__ import annotations

import contextlib
import logging
import math

import pytest
import torch
import torch.distributions.normal as normal_module
from helpers import HIDDEN, OBS, action_spec, random_batch, small_actor, small_critic
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import SACLoss, SoftUpdate

from aptrl_torchrl.models import make_actor
from aptrl_torchrl.objectives import APTLoss
from aptrl_torchrl.objectives import functional as F
from aptrl_torchrl.run.fused_update import CRITIC_KEYS, FusedUpdate, action_box

TOL = 1e-5
LOSS_KEYS = ("loss_actor", "loss_qvalue", "loss_alpha")
APT_KEYS = (
    "loss_transfer",
    "beta",
    "advantage_source",
    "advantage_target",
    "q_gap",
    "log_prob_gap",
    "cross_entropy",
)


@contextlib.contextmanager
def recorded_noise(draws: list[torch.Tensor]):
    """Records every standard-normal draw of torch's `Normal.rsample` (TanhNormal's noise)."""
    original = normal_module._standard_normal

    def record(*args, **kwargs):
        out = original(*args, **kwargs)
        draws.append(out.clone())
        return out

    normal_module._standard_normal = record
    try:
        yield draws
    finally:
        normal_module._standard_normal = original


def make_loss(
    kind: str,
    seed: int = 0,
    low: float = -1.0,
    high: float = 1.0,
    loss_function: str = "l2",
    source_hidden: tuple[int, ...] | None = None,
    sources: int = 1,
    **options,
):
    actor, critic = small_actor(seed, low, high), small_critic(seed + 1)
    spec = action_spec(low, high)
    if kind == "sac":
        loss = SACLoss(
            actor,
            critic,
            action_spec=spec,
            delay_qvalue=True,
            loss_function=loss_function,
            **options,
        )
    else:
        torch.manual_seed(seed + 2)
        source = [make_actor(OBS, spec, source_hidden or HIDDEN) for _ in range(sources)]
        if options.get("source_critic", "own") == "own" and options.get("sync_source", True):
            critics = [small_critic(seed + 3 + 10 * i) for i in range(sources)]
            options["source_qvalue_network"] = critics if sources > 1 else critics[0]
        loss = APTLoss(
            actor,
            critic,
            source if sources > 1 else source[0],
            action_spec=spec,
            delay_qvalue=True,
            loss_function=loss_function,
            **options,
        )
    loss.make_value_estimator(gamma=0.99)
    with torch.no_grad():  # targets unlike the critic, and a non-zero temperature
        targets = [loss.target_qvalue_network_params]
        if getattr(loss, "own_source_critic", False):
            targets += [loss.source_params(i, "target_qvalue") for i in range(loss.num_sources)]
        for params in targets:
            for p in params.values(True, True):
                p.add_(0.05 * torch.randn_like(p))
        loss.log_alpha.fill_(-0.7)
        if getattr(loss, "source_alpha", "shared") == "own":  # unlike the target actor's
            loss.source_log_alpha.copy_(torch.linspace(-1.2, -0.4, loss.num_sources))
    return loss


def eager(loss, batch) -> tuple[TensorDict, list[torch.Tensor], dict[str, torch.Tensor]]:
    """The torchrl loss's outputs, its noise draws and the gradients of its parameters."""
    draws: list[torch.Tensor] = []
    loss.zero_grad(set_to_none=True)
    with recorded_noise(draws):
        out = loss(batch.clone())
    sum(v for k, v in out.items() if k.startswith("loss_")).backward()
    grads = {k: v.grad.clone() for k, v in loss.named_parameters() if v.grad is not None}
    return out.detach(), draws, grads


def fused_grads(fused: FusedUpdate, loss) -> dict[str, torch.Tensor]:
    """The fused gradients written into a copy of `loss`'s parameter layout."""
    for p in fused.parameters():
        p.data.copy_(p.grad if p.grad is not None else torch.zeros_like(p))
    fused.write_back()  # now the loss's parameters hold the fused gradients
    return {k: v.detach().clone() for k, v in loss.named_parameters() if v.requires_grad}


AUTHORS = {"advantage": "authors", "j2": "bce", "beta_grad": True}
OPTIONS = [
    {},
    {"source_critic": "shared"},
    {"advantage": "q"},
    {"advantage": "authors"},
    {"advantage": "worth"},
    {"advantage": "worth", "beta_reduction": "sample"},
    {"advantage": "worth", "beta_reduction": "sample", "return_guard": True},
    {"j2": "bce"},
    {"j2_scale": "critic"},
    {"j2_scale": "critic", "beta_reduction": "sample", "advantage": "worth"},
    {"beta_grad": True},
    {"beta_grad": True, "source_critic": "shared", "advantage": "q"},
    AUTHORS,
    {**AUTHORS, "beta_reduction": "sample"},
    {"beta_reduction": "sample"},
    {"advantage": "q", "beta_reduction": "sample", "source_critic": "shared"},
    {"beta": 0.0, "sync_source": False},
    {"beta": 1.5},
    {"sync_source": False},
    {"beta_max": 1.01},
    {"beta_max": 1.01, "beta_grad": True},
    {"source_hidden": (8, 8, 8)},  # a source checkpoint with other widths than the target
    {"source_hidden": (8, 8, 8), "source_critic": "shared"},
    {"min_alpha": 0.6, "max_alpha": 0.9},  # log alpha starts at -0.7: clamped up
    {"source_alpha": "own"},
    {"source_alpha": "own", "advantage": "worth", "return_guard": True},
    {"source_alpha": "own", "fixed_alpha": True},
]


@pytest.mark.parametrize(
    "options", OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "default"
)
def test_fused_equals_apt_loss(options):
    loss = make_loss("apt", **options)
    batch = random_batch(48, seed=3)
    out, draws, grads = eager(loss, batch)
    fused = FusedUpdate([loss], lr=3e-4, alpha_lr=3e-4)
    fused_out = fused(batch.unsqueeze(0), noise=[d.unsqueeze(0) for d in draws])
    keys = [*LOSS_KEYS, *APT_KEYS] + (["loss_source_actor"] if loss.sync_source else [])
    keys += ["loss_source_qvalue"] if loss.own_source_critic else []
    keys += ["loss_source_alpha", "source_alpha"] if loss.source_alpha == "own" else []
    assert set(k for k in fused_out.keys() if k.startswith("loss_")) == set(
        k for k in out.keys() if k.startswith("loss_")
    )
    for key in keys:
        torch.testing.assert_close(fused_out[key][0], out[key], atol=TOL, rtol=TOL, msg=key)
    sum(v.sum() for k, v in fused_out.items() if k.startswith("loss_")).backward()
    fused_g = fused_grads(fused, loss)
    assert set(grads) <= set(fused_g)
    for name, grad in grads.items():
        torch.testing.assert_close(fused_g[name], grad, atol=TOL, rtol=TOL, msg=name)
    if not loss.sync_source:  # no gradient reaches a frozen source
        assert all(p.grad is None for p in fused.source.parameters())


MULTI_SOURCE_OPTIONS = [
    {},
    {"advantage": "worth", "return_guard": True},
    {"source_critic": "shared"},
    AUTHORS,
    {"beta_grad": True, "beta_reduction": "sample"},
    {"sync_source": False, "beta": 0.5},
    {"source_hidden": (8, 8, 8)},
    {"source_alpha": "own"},
    {"j2_scale": "critic"},
]


@pytest.mark.parametrize(
    "options",
    MULTI_SOURCE_OPTIONS,
    ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "default",
)
def test_fused_equals_apt_loss_with_several_sources(options):
    """Three sources per run, K=2 runs: each run's losses, per-source diagnostics and
    gradients are `APTLoss`'s."""
    losses = [make_loss("apt", seed=seed, sources=3, **options) for seed in (0, 20)]
    for loss in losses:  # measured gaps that cap some betas and not others
        loss.source_rate_gap.copy_(torch.tensor([float("inf"), 0.0, -3.0]))
    batches = [random_batch(24, seed=1), random_batch(24, seed=2)]
    singles, noises, grads = [], [], []
    for loss, batch in zip(losses, batches, strict=True):
        out, draws, grad = eager(loss, batch)
        singles.append(out)
        noises.append(draws)
        grads.append(grad)
    fused = FusedUpdate(losses, lr=3e-4, alpha_lr=3e-4)
    fused.source_rate_gap.copy_(torch.stack([loss.source_rate_gap for loss in losses], 1))
    fused_out = fused(
        torch.stack(batches), noise=[torch.stack(d) for d in zip(*noises, strict=True)]
    )
    assert set(fused_out.keys()) == set(singles[0].keys())
    assert {"beta0", "beta2", "cross_entropy1"} <= set(fused_out.keys())
    for k, single in enumerate(singles):
        for key, value in single.items():
            torch.testing.assert_close(fused_out[key][k], value, atol=TOL, rtol=TOL, msg=key)
    sum(v.sum() for k, v in fused_out.items() if k.startswith("loss_")).backward()
    for p in fused.parameters():
        p.data.copy_(p.grad if p.grad is not None else torch.zeros_like(p))
    fused.write_back()
    for loss, grad in zip(losses, grads, strict=True):
        params = {k: v.detach() for k, v in loss.named_parameters() if v.requires_grad}
        for name, value in grad.items():
            torch.testing.assert_close(params[name], value, atol=TOL, rtol=TOL, msg=name)


@pytest.mark.parametrize("measured", [float("inf"), 0.0, -3.0])
def test_the_return_guard_caps_beta_alike_in_both_paths(measured):
    """`return_guard`: beta <= exp(the source's measured reward-rate gap), in `APTLoss` and in
    `FusedUpdate` alike; without evidence (inf), nothing changes."""
    loss = make_loss("apt", advantage="worth", return_guard=True)
    loss.source_rate_gap.fill_(measured)
    batch = random_batch(48, seed=3)
    out, draws, grads = eager(loss, batch)
    fused = FusedUpdate([loss], lr=3e-4, alpha_lr=3e-4)
    fused.source_rate_gap.fill_(measured)
    fused_out = fused(batch.unsqueeze(0), noise=[d.unsqueeze(0) for d in draws])
    for key in ("beta", "loss_transfer", "loss_actor"):
        torch.testing.assert_close(fused_out[key][0], out[key], atol=TOL, rtol=TOL, msg=key)
    gap = out["advantage_source"] - out["advantage_target"]
    expected = gap.clamp(max=measured).exp().clamp(max=100.0)  # one beta per step
    torch.testing.assert_close(out["beta"], expected)


def test_each_runs_return_guard_caps_only_its_own_beta():
    """One source, K=2 runs with different measured gaps (as the updater sets them, [K]):
    each run's beta, transfer and actor losses are its own `APTLoss`'s, not a mix of every
    run's caps."""
    losses = [make_loss("apt", seed=seed, advantage="worth", return_guard=True) for seed in (0, 20)]
    gaps = torch.tensor([0.5, -3.0])
    batches = [random_batch(24, seed=1), random_batch(24, seed=2)]
    singles, noises = [], []
    for loss, batch, gap in zip(losses, batches, gaps, strict=True):
        loss.source_rate_gap.fill_(gap)
        out, draws, _ = eager(loss, batch)
        singles.append(out)
        noises.append(draws)
    fused = FusedUpdate(losses, lr=3e-4, alpha_lr=3e-4)
    fused.source_rate_gap.copy_(gaps)
    fused_out = fused(
        torch.stack(batches), noise=[torch.stack(d) for d in zip(*noises, strict=True)]
    )
    for k, single in enumerate(singles):
        for key in ("beta", "loss_transfer", "loss_actor"):
            torch.testing.assert_close(fused_out[key][k], single[key], atol=TOL, rtol=TOL, msg=key)
    assert singles[1]["beta"].max() <= math.exp(-3.0) + 1e-6


@pytest.mark.parametrize("source_alpha", ["shared", "own"])
def test_a_sequential_step_is_the_eager_sequential_step(source_alpha):
    """`update_order="sequential"`: one Adam step per stage, each stage computed after the
    previous ones; the fused step gives the torchrl loss's weights (same noise per stage), its
    first stage (the source critic) moves as in a parallel step, its last (the target actor,
    against the updated source and critic) does not."""
    from aptrl_torchrl.run.updaters import gradient_step

    batch = random_batch(32, seed=4)
    eager_loss, fused_loss, parallel_loss = (
        make_loss("apt", update_order=order, source_alpha=source_alpha)
        for order in ("sequential", "sequential", "parallel")
    )
    optimizer = torch.optim.Adam(eager_loss.parameters(), lr=1e-3)
    stages: list[list[torch.Tensor]] = []
    original = eager_loss.forward

    def forward_recording(tensordict):
        draws: list[torch.Tensor] = []
        with recorded_noise(draws):
            out = original(tensordict.clone())
        stages.append(draws)
        return out

    eager_loss.forward = forward_recording
    gradient_step(eager_loss, batch, optimizer, None)
    assert len(stages) == 4
    fused = FusedUpdate([fused_loss], lr=1e-3, alpha_lr=1e-3)
    fused.step(batch.unsqueeze(0), noise=[[d.unsqueeze(0) for d in s] for s in stages])
    fused.write_back()
    for key, value in eager_loss.state_dict().items():
        if "target" not in key:  # the Polyak update is the updater's, after the stages
            torch.testing.assert_close(fused_loss.state_dict()[key], value, atol=1e-6, rtol=1e-5)
    parallel = FusedUpdate([parallel_loss], lr=1e-3, alpha_lr=1e-3)
    parallel.step(batch.unsqueeze(0), noise=[d.unsqueeze(0) for d in stages[0]])
    parallel.write_back()
    for name in ("source_qvalue_network_params", "actor_network_params"):
        same = [
            torch.allclose(a, b, atol=1e-7)
            for a, b in zip(
                getattr(parallel_loss, name).values(True, True),
                getattr(fused_loss, name).values(True, True),
                strict=True,
            )
        ]
        assert all(same) == (name == "source_qvalue_network_params"), name


@pytest.mark.parametrize("loss_function", ["l2", "smooth_l1"])
@pytest.mark.parametrize("bounds", [(-1.0, 1.0), (-0.4, 2.0)])
def test_fused_equals_sac_loss(bounds, loss_function):
    loss = make_loss("sac", low=bounds[0], high=bounds[1], loss_function=loss_function)
    batch = random_batch(40, seed=5)
    batch["action"] = batch["action"] * (bounds[1] - bounds[0]) / 2 + sum(bounds) / 2
    out, draws, grads = eager(loss, batch)
    fused = FusedUpdate([loss], lr=3e-4, alpha_lr=3e-4)
    fused_out = fused(batch.unsqueeze(0), noise=[d.unsqueeze(0) for d in draws])
    for key in (*LOSS_KEYS, "entropy"):
        torch.testing.assert_close(fused_out[key][0], out[key], atol=TOL, rtol=TOL, msg=key)
    sum(v.sum() for k, v in fused_out.items() if k.startswith("loss_")).backward()
    fused_g = fused_grads(fused, loss)
    for name, grad in grads.items():
        torch.testing.assert_close(fused_g[name], grad, atol=TOL, rtol=TOL, msg=name)


def test_runs_in_one_ensemble_are_independent():
    """K=2 in one ensemble gives each run the losses it gets alone (its own batch and noise)."""
    losses = [make_loss("apt", seed=0), make_loss("apt", seed=10)]
    batches = [random_batch(32, seed=1), random_batch(32, seed=2)]
    singles, noises = [], []
    for loss, batch in zip(losses, batches, strict=True):
        out, draws, _ = eager(loss, batch)
        singles.append(out)
        noises.append(draws)
    fused = FusedUpdate(losses, lr=3e-4, alpha_lr=3e-4)
    noise = [torch.stack(d) for d in zip(*noises, strict=True)]
    fused_out = fused(torch.stack(batches), noise=noise)
    for k, single in enumerate(singles):
        for key in (*LOSS_KEYS, *APT_KEYS, "loss_source_actor"):
            torch.testing.assert_close(fused_out[key][k], single[key], atol=TOL, rtol=TOL)


def test_step_matches_adam_and_soft_update_of_the_torchrl_loss():
    """One fused step = an Adam step of the loss's parameters and a SoftUpdate (same noise)."""
    loss = make_loss("apt")
    batch = random_batch(32, seed=4)
    updater = SoftUpdate(loss, tau=0.01)  # copies the critic into its target first
    fused = FusedUpdate([loss], lr=1e-3, alpha_lr=1e-3, target_update_rate=0.01)
    optimizer = torch.optim.Adam(loss.parameters(), lr=1e-3)
    _, draws, _ = eager(loss, batch)  # gradients in the loss's .grad
    optimizer.step()
    updater.step()
    fused.step(batch.unsqueeze(0), noise=[d.unsqueeze(0) for d in draws])
    reference = {k: v.detach().clone() for k, v in loss.state_dict().items()}
    fused.write_back()
    for key, value in loss.state_dict().items():
        torch.testing.assert_close(value, reference[key], atol=1e-6, rtol=1e-5, msg=key)


def test_write_back_round_trip_and_collector_actor_sees_new_weights():
    loss = make_loss("apt")
    actor_weight = next(loss.actor_network.parameters())
    fused = FusedUpdate([loss], lr=1e-2, alpha_lr=1e-2)
    before = {k: v.detach().clone() for k, v in loss.state_dict().items()}
    fused.write_back()
    for key, value in loss.state_dict().items():
        assert torch.equal(value, before[key]), key
    for _ in range(3):
        fused.step(random_batch(16).unsqueeze(0))
    fused.write_back()
    assert not torch.equal(
        loss.actor_network_params["module", "0", "module", "0", "0", "weight"],
        before["actor_network_params.module.0.module.0.0.weight"],
    )
    # the user-facing actor module shares its storage with the loss's parameters
    assert torch.equal(
        actor_weight, loss.actor_network_params["module", "0", "module", "0", "0", "weight"]
    )
    assert torch.equal(fused.actor.w0[0].T, actor_weight)


def test_unsupported_options_raise():
    from torchrl.objectives import ValueEstimators

    lambda_targets = make_loss("apt")
    lambda_targets.make_value_estimator(ValueEstimators.TDLambda, gamma=0.99, lmbda=0.9)
    with pytest.raises(NotImplementedError, match="TD"):
        FusedUpdate([lambda_targets], lr=1e-3, alpha_lr=1e-3)
    with pytest.raises(NotImplementedError, match="twin"):
        FusedUpdate([make_loss("sac", num_qvalue_nets=3)], lr=1e-3, alpha_lr=1e-3)
    with pytest.raises(ValueError, match="gamma"):
        FusedUpdate([make_loss("apt")], lr=1e-3, alpha_lr=1e-3, gamma=0.9)
    with pytest.raises(ValueError, match="same transfer"):
        FusedUpdate([make_loss("apt"), make_loss("apt", j2="bce")], lr=1e-3, alpha_lr=1e-3)
    mixed = make_loss("apt", sources=2)
    mixed_widths = APTLoss(  # a second source of other widths
        small_actor(0),
        small_critic(1),
        [mixed.source_actor_network, make_actor(OBS, action_spec(), (8, 8))],
        source_qvalue_network=[small_critic(2), small_critic(3)],
        action_spec=action_spec(),
        delay_qvalue=True,
    )
    mixed_widths.make_value_estimator(gamma=0.99)
    with pytest.raises(NotImplementedError, match="equal widths"):
        FusedUpdate([mixed_widths], lr=1e-3, alpha_lr=1e-3)
    with pytest.raises(TypeError, match="one class"):
        FusedUpdate([make_loss("apt"), make_loss("sac")], lr=1e-3, alpha_lr=1e-3)


@pytest.mark.parametrize("bounds", [(-1.0, 1.0), (-0.4, 2.0)])
def test_fast_acting_draws_the_actors_sample(bounds):
    """The fused updater's acting formula gives the actor's TanhNormal draw for the same noise."""
    actor = small_actor(0, *bounds)
    obs = torch.randn(5, OBS)
    draws: list[torch.Tensor] = []
    with recorded_noise(draws), set_exploration_type(ExplorationType.RANDOM):
        out = actor(TensorDict({"observation": obs}, [5]))
    centre, half_range = action_box(actor)
    sampled = F.tanh_normal_action(out["loc"], out["scale"], draws[0], centre, half_range)
    torch.testing.assert_close(sampled, out["action"], atol=1e-6, rtol=1e-6)


def test_gradient_clipping_is_per_run_as_clip_grad_norm():
    """Each run's gradient is clipped to the total norm over its own parameters only."""
    fused = FusedUpdate([make_loss("apt", seed=s) for s in (0, 10)], lr=1e-3, alpha_lr=1e-3)
    batch = random_batch(16, seed=3)
    stacked = torch.stack([batch, random_batch(16, seed=4)])
    sum(v.sum() for k, v in fused(stacked).items() if k.startswith("loss_")).backward()
    params = [p for g in fused.optimizer.param_groups for p in g["params"] if p.grad is not None]
    before = [p.grad.clone() for p in params]
    per_run = [torch.cat([g.reshape(2, -1)[k] for g in before]).norm() for k in range(2)]
    max_norm = float(min(per_run)) * 0.5 + float(max(per_run)) * 0.5  # between the two
    norms = fused.clip_per_run(max_norm)
    torch.testing.assert_close(norms, torch.stack(per_run))
    for k in range(2):  # torch's clip_grad_norm_ on run k's gradients alone
        reference = []
        for g in before:
            param = torch.nn.Parameter(torch.zeros_like(g.reshape(2, -1)[k]))
            param.grad = g.reshape(2, -1)[k].clone()
            reference.append(param)
        torch.nn.utils.clip_grad_norm_(reference, max_norm)
        for p, ref in zip(params, reference, strict=True):
            torch.testing.assert_close(p.grad.reshape(2, -1)[k], ref.grad)
    clipped = [torch.cat([p.grad.reshape(2, -1)[k] for p in params]).norm() for k in range(2)]
    assert max(clipped) <= max_norm * (1 + 1e-5) and min(clipped) == pytest.approx(min(per_run))


def test_a_subclass_of_the_losses_is_refused():
    """A subclass may change the objective, which the fused math would silently ignore."""

    class MyAPTLoss(APTLoss):
        pass

    loss = make_loss("apt")
    loss.__class__ = MyAPTLoss
    with pytest.raises(TypeError, match="not a subclass"):
        FusedUpdate([loss], lr=3e-4, alpha_lr=3e-4)


# -- the compiled terms (`FusedUpdate.compile_terms`) ------------------------------------
def compiled_equals_eager(options: dict) -> None:
    """The compiled terms on `APTLoss`'s own draws: its losses and gradients to 1e-5 (each
    test a fresh Dynamo cache: one process compiling 27 instances would pass torch's limit of
    8 graphs per function, a limit no script reaches)."""
    torch._dynamo.reset()
    loss = make_loss("apt", **options)
    batch = random_batch(48, seed=3)
    out, draws, grads = eager(loss, batch)
    fused = FusedUpdate([loss], lr=3e-4, alpha_lr=3e-4)
    assert fused.compile_terms()
    stacked = {key: batch[key].unsqueeze(0) for key in CRITIC_KEYS}
    terms = fused._compiled(stacked, [d.unsqueeze(0) for d in draws], fused._started())
    for key in (k for k in out.keys() if k.startswith("loss_")):
        torch.testing.assert_close(terms[key][0], out[key], atol=TOL, rtol=TOL, msg=key)
    sum(v.sum() for k, v in terms.items() if k.startswith("loss_")).backward()
    fused_g = fused_grads(fused, loss)
    for name, grad in grads.items():
        torch.testing.assert_close(fused_g[name], grad, atol=TOL, rtol=TOL, msg=name)


@pytest.mark.compile  # one compile each: `pytest -m compile tests/test_fused_update.py`
@pytest.mark.parametrize(
    "options", OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "default"
)
def test_compiled_terms_equal_apt_loss(options):
    compiled_equals_eager(options)


class Messages(logging.Handler):
    """Collects the messages of a logger."""

    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


def test_compiled_steps_are_the_eager_steps_without_recompiling():
    """The suite's one compile: two runs' `step`s, eager against compiled, give the same
    losses and weights (the compiled terms take the eager order of draws); the graph is built
    once, and torch's recompile log (which names any guard that failed) stays empty."""
    batch = random_batch(24, seed=1)
    stacked = {key: torch.stack([batch[key], batch[key].flip(0)]) for key in CRITIC_KEYS}
    updates = [
        FusedUpdate([make_loss("apt", seed=s) for s in (0, 20)], lr=3e-4, alpha_lr=3e-4)
        for _ in range(2)
    ]
    assert updates[1].compile_terms()
    dynamo_log, log = logging.getLogger("torch._dynamo"), Messages()
    torch._logging.set_logs(recompiles=True)
    dynamo_log.addHandler(log)
    try:
        for _ in range(5):
            eager_out, compiled_out = (update.step(stacked) for update in updates)
            for key in eager_out.keys():
                torch.testing.assert_close(compiled_out[key], eager_out[key], atol=TOL, rtol=TOL)
    finally:
        dynamo_log.removeHandler(log)
        torch._logging.set_logs()
    assert not [m for m in log.messages if "Recompiling" in m], log.messages
    assert updates[1]._draw_count == 4  # bootstrap, a_pi, a_mu, the source's bootstrap
    for a, b in zip(updates[0].parameters(), updates[1].parameters(), strict=True):
        torch.testing.assert_close(a, b, atol=TOL, rtol=TOL)
