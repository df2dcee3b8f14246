"""APTLoss against analytic answers, against SACLoss, and its gradient and target plumbing."""

from __future__ import annotations

import copy
import math

import pytest
import torch
from helpers import ACT, OBS, action_spec, random_batch, small_actor, small_critic
from torchrl.objectives import SACLoss, SoftUpdate

import aptrl_torchrl.objectives.apt_loss as apt_module
from aptrl_torchrl.models import make_actor, make_critic
from aptrl_torchrl.objectives import APTLoss, tanh_normal_log_prob

ALPHA = 0.3


def linear_actor(weight: torch.Tensor, bias: torch.Tensor):
    """An actor whose loc is weight @ s + bias (no hidden layer), scale ~ 1."""
    actor = make_actor(OBS, action_spec(), hidden=())
    linear = next(m for m in actor.modules() if isinstance(m, torch.nn.Linear))
    with torch.no_grad():
        linear.weight.zero_()
        linear.bias.zero_()
        linear.weight[:ACT] = weight
        linear.bias[:ACT] = bias
    return actor


def known_loss(w: torch.Tensor, offsets=(0.5, -0.25), **options) -> APTLoss:
    """APTLoss with Q_k(s, a) = w . a + offsets[k] and fixed alpha."""
    g = torch.Generator().manual_seed(3)
    actor = linear_actor(torch.randn(ACT, OBS, generator=g), torch.randn(ACT, generator=g))
    source = linear_actor(torch.randn(ACT, OBS, generator=g), torch.randn(ACT, generator=g))
    critic = make_critic(OBS, ACT, hidden=())
    options.setdefault("source_critic", "shared")
    loss = APTLoss(actor, critic, source, alpha_init=ALPHA, fixed_alpha=True, **options)
    params = loss.qvalue_network_params
    weight_key = next(k for k in params.keys(True, True) if k[-1] == "weight")
    bias_key = next(k for k in params.keys(True, True) if k[-1] == "bias")
    with torch.no_grad():
        params[weight_key].zero_()
        params[weight_key][..., OBS:] = w
        params[bias_key].copy_(torch.tensor(offsets).view(2, 1))
    loss.make_value_estimator(gamma=0.99)
    return loss


@pytest.fixture
def mode_actions(monkeypatch):
    """Actions at each actor's mode tanh(loc), with log-prob sum(a): Q and beta become known."""

    def fake_rsample_and_log_prob(dist):
        action = torch.tanh(dist.root_dist.loc)
        return action, action.sum(-1)

    monkeypatch.setattr(apt_module, "compute_rsample_log_prob", fake_rsample_and_log_prob)


def modes(loss: APTLoss, obs: torch.Tensor):
    """(a_pi, a_mu) at the two linear actors' modes."""

    def mode(params):
        flat = {k[-1]: v for k, v in params.items(True, True)}
        return torch.tanh(obs @ flat["weight"][:ACT].T + flat["bias"][:ACT])

    return mode(loss.actor_network_params), mode(loss.source_actor_network_params)


@pytest.mark.parametrize("form", ["q", "soft"])
@pytest.mark.parametrize("reduction", ["batch", "sample"])
def test_beta_against_known_critic(mode_actions, form, reduction):
    w = torch.tensor([0.7, -1.3])
    loss = known_loss(w, advantage=form, beta_reduction=reduction)
    batch = random_batch(64)
    out = loss(batch.clone())

    a_pi, a_mu = modes(loss, batch["observation"])
    q_pi, q_mu = a_pi @ w - 0.25, a_mu @ w - 0.25  # min over the twin offsets
    value = q_pi - ALPHA * a_pi.sum(-1)
    if form == "q":
        adv_source, adv_target = q_mu - value, q_pi - value
    else:
        adv_source = q_mu - ALPHA * a_mu.sum(-1) - value
        adv_target = torch.zeros_like(q_pi)
    gap = adv_source - adv_target
    if form == "q":
        torch.testing.assert_close(gap, q_mu - q_pi)
    beta = torch.exp(gap.mean()).expand(64) if reduction == "batch" else torch.exp(gap)

    torch.testing.assert_close(out["beta"], beta.mean())
    torch.testing.assert_close(out["advantage_source"], adv_source.mean())
    torch.testing.assert_close(out["advantage_target"], adv_target.mean(), atol=1e-6, rtol=0)
    torch.testing.assert_close(out["q_gap"], (q_mu - q_pi).mean())
    log_prob_gap = (a_mu - a_pi).sum(-1).mean()  # log p(a|s) = sum(a) in this fixture
    torch.testing.assert_close(out["log_prob_gap"], log_prob_gap)
    if form == "soft":  # the parts add up to the gap that sets beta
        torch.testing.assert_close(
            out["advantage_source"] - out["advantage_target"],
            out["q_gap"] - ALPHA * out["log_prob_gap"],
        )
    cross_entropy = out["cross_entropy"]
    if reduction == "batch":
        torch.testing.assert_close(out["loss_transfer"], beta[0] * cross_entropy)
    else:  # each sample weighted by its own beta: not the product of the two means
        gap = (out["loss_transfer"] - out["beta"] * cross_entropy).abs()
        assert gap > 1e-3 * out["loss_transfer"].abs(), gap


@pytest.mark.parametrize("reduction", ["batch", "sample"])
def test_critic_scaled_transfer_term_against_known_critic(mode_actions, reduction):
    """j2_scale="critic": the transfer term is the nats one times mean|min Q(s, a_pi)| / 2.5
    (TD3+BC's lambda), the scale carries no gradient, and the SAC terms are untouched."""
    w = torch.tensor([0.7, -1.3])
    batch = random_batch(64)
    nats = known_loss(w, beta_reduction=reduction)
    critic = known_loss(w, beta_reduction=reduction, j2_scale="critic")
    out_nats, out_critic = nats(batch.clone()), critic(batch.clone())
    a_pi, _ = modes(critic, batch["observation"])
    scale = (a_pi @ w - 0.25).abs().mean() / 2.5  # min over the twin offsets
    torch.testing.assert_close(out_critic["loss_transfer"], scale * out_nats["loss_transfer"])
    for key in ("loss_actor", "beta", "cross_entropy"):
        torch.testing.assert_close(out_critic[key], out_nats[key], msg=key)
    grads = []
    for loss, out in ((nats, out_nats), (critic, out_critic)):
        loss.zero_grad()
        out["loss_transfer"].backward()
        grads.append({k: p.grad.clone() for k, p in loss.named_parameters() if p.grad is not None})
    assert set(grads[0]) == set(grads[1])  # the scale reaches no critic parameter
    for name, grad in grads[0].items():
        torch.testing.assert_close(grads[1][name], scale.detach() * grad, msg=name)


def set_linear_critic(params, w: torch.Tensor, offsets) -> None:
    """Twin critic parameters (`make_critic(hidden=())`) set to Q_k(s, a) = w . a + offsets[k]."""
    weight_key = next(k for k in params.keys(True, True) if k[-1] == "weight")
    bias_key = next(k for k in params.keys(True, True) if k[-1] == "bias")
    with torch.no_grad():
        params[weight_key].zero_()
        params[weight_key][..., OBS:] = w
        params[bias_key].copy_(torch.tensor(offsets, dtype=torch.float32).view(2, 1))


def worth_loss(w_target, w_source, source_offsets, **options) -> APTLoss:
    """`known_loss` with advantage="worth" (unless `options` name another) and the source's own
    critic Q_S(s, a) = w_source . a + source_offsets[k] (target critic: offsets 0.5, -0.25)."""
    options.setdefault("advantage", "worth")
    loss = known_loss(
        w_target,
        source_critic="own",
        source_qvalue_network=make_critic(OBS, ACT, hidden=()),
        **options,
    )
    set_linear_critic(loss.source_qvalue_network_params, w_source, source_offsets)
    return loss


@pytest.mark.parametrize("reduction", ["batch", "sample"])
def test_worth_beta_against_known_critics(mode_actions, reduction):
    """A_S - A_T = (1 - gamma) ([Q_S(a_mu) - alpha log mu] - [Q(a_pi) - alpha log pi]), each
    actor under its own critic."""
    w_target, w_source = torch.tensor([0.7, -1.3]), torch.tensor([-0.4, 2.0])
    loss = worth_loss(w_target, w_source, (30.0, 20.0), beta_reduction=reduction)
    batch = random_batch(64)
    out = loss(batch.clone())
    a_pi, a_mu = modes(loss, batch["observation"])
    value_target = a_pi @ w_target - 0.25 - ALPHA * a_pi.sum(-1)  # log p(a|s) = sum(a) here
    value_source = a_mu @ w_source + 20.0 - ALPHA * a_mu.sum(-1)
    gap = 0.01 * (value_source - value_target)
    beta = torch.exp(gap.mean()).expand(64) if reduction == "batch" else torch.exp(gap)
    torch.testing.assert_close(out["advantage_source"], 0.01 * value_source.mean())
    torch.testing.assert_close(out["advantage_target"], 0.01 * value_target.mean())
    torch.testing.assert_close(out["beta"], beta.mean())


@pytest.mark.parametrize("offset, above_one", [(150.0, True), (-150.0, False)])
def test_worth_beta_is_above_one_exactly_where_the_source_is_worth_more(
    mode_actions, offset, above_one
):
    """The target actor sits at its own critic's optimum, where the soft form's gap is < 0
    whatever the source is worth (docs/design.md section 11); the worth form follows the
    source's own value: beta > 1 when it is worth more, < 1 when it is worth less."""
    w = torch.tensor([1.0, 1.0])
    loss = worth_loss(w, torch.zeros(ACT), (offset, offset))
    soft = known_loss(w, advantage="soft")
    for candidate in (loss, soft):  # pi at Q's optimum a = (1, 1); mu elsewhere
        with torch.no_grad():
            for params, bias in (
                (candidate.actor_network_params, 5.0),
                (candidate.source_actor_network_params, -0.5),
            ):
                flat = {k[-1]: v for k, v in params.items(True, True)}
                flat["weight"].zero_()
                flat["bias"][:ACT] = bias
    batch = random_batch(32)
    worth_beta, soft_beta = loss(batch.clone())["beta"], soft(batch.clone())["beta"]
    assert soft_beta < 1.0
    assert (worth_beta > 1.0) == above_one and (worth_beta < 1.0) != above_one


def test_sample_reduction_weights_each_cross_entropy(mode_actions):
    w = torch.tensor([2.0, 1.0])
    loss = known_loss(w, advantage="q", beta_reduction="sample")
    batch = random_batch(16)
    out = loss(batch.clone())
    a_pi, a_mu = modes(loss, batch["observation"])
    beta = torch.exp((a_mu - a_pi) @ w)
    with loss.actor_network_params.to_module(loss.actor_network):
        dist = loss.actor_network.get_dist(batch.clone())
    cross_entropy = -tanh_normal_log_prob(dist, a_mu)
    torch.testing.assert_close(out["loss_transfer"], (beta * cross_entropy).mean())
    torch.testing.assert_close(out["cross_entropy"], cross_entropy.mean())


@pytest.mark.parametrize("reduction", ["batch", "sample"])
def test_beta_clamped_at_beta_max(mode_actions, reduction):
    loss = known_loss(torch.tensor([1e4, -1e4]), advantage="q", beta_reduction=reduction)
    batch = random_batch(32)
    a_pi, a_mu = modes(loss, batch["observation"])
    gap = (a_mu - a_pi) @ torch.tensor([1e4, -1e4])
    out = loss(batch.clone())
    expected = torch.exp(gap.clamp(max=math.log(100.0)))
    expected = (
        expected.mean()
        if reduction == "sample"
        else torch.exp(gap.mean().clamp(max=math.log(100.0)))
    )
    torch.testing.assert_close(out["beta"], expected)
    assert out["beta"] <= 100.0 + 1e-4
    assert torch.isfinite(out["loss_transfer"])


def test_fixed_beta_is_used_as_given(mode_actions):
    loss = known_loss(torch.tensor([1.0, 1.0]), beta=0.25)
    out = loss(random_batch(8))
    assert out["beta"].item() == pytest.approx(0.25)
    torch.testing.assert_close(out["loss_transfer"], 0.25 * out["cross_entropy"])


def test_tanh_normal_log_prob_matches_torchrl_inside_the_box():
    actor = small_actor(0, low=-0.4, high=0.4)
    batch = random_batch(128)
    with torch.no_grad():
        dist = actor.get_dist(batch)
        action = dist.sample()
        keep = action.abs().amax(-1) < 0.399
        torch.testing.assert_close(
            tanh_normal_log_prob(dist, action)[keep],
            dist.log_prob(action)[keep],
            rtol=1e-4,
            atol=1e-4,
        )


def make_pair(**apt_options):
    actor, critic, source = small_actor(0), small_critic(1), small_actor(2)
    torch.manual_seed(10)
    sac = SACLoss(copy.deepcopy(actor), copy.deepcopy(critic), alpha_init=0.5)
    apt = APTLoss(actor, critic, source, alpha_init=0.5, **apt_options)
    apt.qvalue_network_params.data.copy_(sac.qvalue_network_params.data)
    apt.target_qvalue_network_params.data.copy_(sac.target_qvalue_network_params.data)
    for loss in (sac, apt):
        loss.make_value_estimator(gamma=0.99)
    return sac, apt


@pytest.mark.parametrize("j2_scale", ["nats", "critic"])
def test_beta_zero_without_sync_is_exactly_sac(j2_scale):
    sac, apt = make_pair(beta=0.0, sync_source=False, j2_scale=j2_scale)
    batch = random_batch(64)
    torch.manual_seed(123)
    out_sac = sac(batch.clone())
    torch.manual_seed(123)
    out_apt = apt(batch.clone())
    for key in ("loss_actor", "loss_qvalue", "loss_alpha"):
        torch.testing.assert_close(out_apt[key], out_sac[key], atol=1e-6, rtol=0)
    total = lambda out: sum(v for k, v in out.items() if k.startswith("loss_"))  # noqa: E731
    total(out_sac).backward()
    total(out_apt).backward()
    for name in ("actor_network_params", "qvalue_network_params"):
        g_sac = getattr(sac, name).apply(lambda p: p.grad)
        g_apt = getattr(apt, name).apply(lambda p: p.grad)
        for a, b in zip(g_sac.values(True, True), g_apt.values(True, True), strict=True):
            torch.testing.assert_close(b, a, atol=1e-6, rtol=0, msg=name)
    assert abs(sac.log_alpha.grad - apt.log_alpha.grad) < 1e-6
    assert all(p.grad is None for p in apt.source_actor_network_params.values(True, True))


GROUPS = (
    "actor_network_params",
    "qvalue_network_params",
    "source_actor_network_params",
    "source_qvalue_network_params",
    "log_alpha",
    "source_log_alpha",
)
OWNERS = {
    "loss_actor": {"actor_network_params"},
    "loss_transfer": {"actor_network_params"},
    "loss_qvalue": {"qvalue_network_params"},
    "loss_alpha": {"log_alpha"},
    "loss_source_actor": {"source_actor_network_params"},
    "loss_source_qvalue": {"source_qvalue_network_params"},
    "loss_source_alpha": {"source_log_alpha"},
}


def grads_by_group(loss: APTLoss) -> set[str]:
    reached = set()
    for group in GROUPS:
        params = getattr(loss, group, None)
        if params is None:
            continue
        tensors = [params] if isinstance(params, torch.Tensor) else params.values(True, True)
        if any(p.grad is not None and p.grad.abs().sum() > 0 for p in tensors):
            reached.add(group)
    return reached


@pytest.mark.parametrize(
    "source_critic,source_alpha", [("shared", "shared"), ("own", "shared"), ("own", "own")]
)
def test_each_loss_term_reaches_only_its_parameters(source_critic, source_alpha):
    options = {"alpha_init": 0.5, "source_critic": source_critic, "source_alpha": source_alpha}
    if source_critic == "own":
        options.update(source_critic="own", source_qvalue_network=small_critic(4))
    loss = APTLoss(small_actor(0), small_critic(1), small_actor(2), **options)
    loss.make_value_estimator(gamma=0.99)
    expected = set(OWNERS) - ({"loss_source_qvalue"} if source_critic == "shared" else set())
    expected -= {"loss_source_alpha"} if source_alpha == "shared" else set()
    batch = random_batch(32)
    for key in expected:
        loss.zero_grad(set_to_none=True)
        torch.manual_seed(0)
        out = loss(batch.clone())
        assert set(k for k in out.keys() if k.startswith("loss_")) == expected
        out[key].backward()
        assert grads_by_group(loss) == OWNERS[key], key


@pytest.mark.parametrize("source_critic", ["shared", "own"])
def test_soft_update_moves_only_critic_targets(source_critic):
    options = {"source_critic": source_critic}
    if source_critic == "own":
        options.update(source_critic="own", source_qvalue_network=small_critic(4))
    loss = APTLoss(small_actor(0), small_critic(1), small_actor(2), **options)
    updater = SoftUpdate(loss, tau=0.5)
    with torch.no_grad():  # move the online critics so that targets have somewhere to go
        loss.qvalue_network_params.apply_(lambda p: p.add_(1.0))
        if source_critic == "own":
            loss.source_qvalue_network_params.apply_(lambda p: p.add_(1.0))
    before = loss.state_dict()
    before = {k: v.clone() for k, v in before.items()}
    updater.step()
    after = loss.state_dict()
    moved = {k for k in before if not torch.equal(before[k], after[k])}
    assert moved, "nothing moved"
    assert all(k.startswith("target_") and "qvalue" in k for k in moved), moved
    targets = {k for k in before if k.startswith("target_")}
    assert moved == targets


def test_no_nan_with_saturated_actions_and_large_q():
    actor, source = small_actor(0), small_actor(2)
    for module in (actor, source):  # push every action onto +-1
        last = [m for m in module.modules() if isinstance(m, torch.nn.Linear)][-1]
        with torch.no_grad():
            last.bias[:ACT] = torch.tensor([60.0, -60.0])
    critic = make_critic(OBS, ACT, hidden=())
    loss = APTLoss(
        actor, critic, source, advantage="soft", beta_reduction="sample", source_critic="shared"
    )
    with torch.no_grad():
        for key, value in loss.qvalue_network_params.items(True, True):
            value.fill_(1e4 if key[-1] == "bias" else 0.0)
    loss.make_value_estimator(gamma=0.99)
    out = loss(random_batch(32))
    with loss.actor_network_params.to_module(loss.actor_network):
        dist = loss.actor_network.get_dist(random_batch(32))
        assert (1 - dist.sample().abs()).max() < 1e-5  # saturated
        assert torch.isfinite(tanh_normal_log_prob(dist, torch.ones(32, ACT))).all()
    for key, value in out.items():
        assert torch.isfinite(value).all(), key
    sum(v for k, v in out.items() if k.startswith("loss_")).backward()
    for p in loss.parameters():
        if p.grad is not None:
            assert torch.isfinite(p.grad).all()


def test_set_keys_reaches_both_actors():
    loss = APTLoss(small_actor(0), small_critic(1), small_actor(2), source_critic="shared")
    loss.set_keys(reward="r")
    assert ("next", "r") in loss.in_keys
    assert "observation" in loss.in_keys


@pytest.mark.parametrize(
    "options",
    [
        {"beta": "fancy"},
        {"beta": -1.0},
        {"beta": float("nan")},
        {"advantage": "v"},
        {"beta_reduction": "median"},
        {"source_critic": "theirs"},
        {"beta_max": 0.0},
        {"source_critic": "own"},
        {"advantage": "worth", "source_critic": "shared"},
        {"source_alpha": "target"},
        {"source_alpha": "own", "sync_source": False},
    ],
)
def test_bad_options_raise(options):
    with pytest.raises(ValueError):
        APTLoss(small_actor(0), small_critic(1), small_actor(2), **options)


# -- several sources -----------------------------------------------------------------------
def two_source_loss(w: torch.Tensor, **options) -> APTLoss:
    """Two linear sources on the shared critic Q_k(s, a) = w . a + offsets[k]."""
    g = torch.Generator().manual_seed(3)
    actor, *sources = (
        linear_actor(torch.randn(ACT, OBS, generator=g), torch.randn(ACT, generator=g))
        for _ in range(3)
    )
    critic = make_critic(OBS, ACT, hidden=())
    loss = APTLoss(
        actor,
        critic,
        sources,
        alpha_init=ALPHA,
        fixed_alpha=True,
        source_critic="shared",
        **options,
    )
    set_linear_critic(loss.qvalue_network_params, w, (0.5, -0.25))
    loss.make_value_estimator(gamma=0.99)
    return loss


def test_two_sources_against_known_critic(mode_actions):
    """Each source's beta_i = exp(mean Q(a_mu_i) - Q(a_pi)) ("q" form); the transfer term is
    sum_i beta_i * J2_i."""
    w = torch.tensor([0.7, -1.3])
    loss = two_source_loss(w, advantage="q", beta_reduction="sample")
    batch = random_batch(64)
    out = loss(batch.clone())
    obs = batch["observation"]

    def mode(params):
        flat = {k[-1]: v for k, v in params.items(True, True)}
        return torch.tanh(obs @ flat["weight"][:ACT].T + flat["bias"][:ACT])

    a_pi = mode(loss.actor_network_params)
    gaps = torch.stack([(mode(loss.source_params(i)) - a_pi) @ w for i in range(2)])  # [2, B]
    betas = gaps.exp()
    assert 0 < int((gaps[0] > gaps[1]).sum()) < 64  # each source is the better one somewhere
    for i in range(2):
        torch.testing.assert_close(out[f"beta{i}"], betas[i].mean())
        torch.testing.assert_close(out[f"q_gap{i}"], gaps[i].mean())
    torch.testing.assert_close(out["beta"], betas.sum(0).mean())
    # J2_i per sample: -log pi(a_mu_i | s) with the target actor's TanhNormal
    dist = loss.actor_network.get_dist(batch.clone())
    j2 = torch.stack([-tanh_normal_log_prob(dist, mode(loss.source_params(i))) for i in range(2)])
    torch.testing.assert_close(out["loss_transfer"], (betas * j2).sum(0).mean())


def own_two_source_loss(seed: int = 0, **options) -> APTLoss:
    loss = APTLoss(
        small_actor(seed),
        small_critic(seed + 1),
        [small_actor(seed + 2), small_actor(seed + 3)],
        source_qvalue_network=[small_critic(seed + 4), small_critic(seed + 5)],
        alpha_init=0.5,
        **options,
    )
    loss.make_value_estimator(gamma=0.99)
    return loss


def test_each_source_trains_only_its_own_networks():
    """J1 and the own critics' losses of source 1 do not change when source 0 changes, and
    each source's terms reach only its own actor and critic."""
    batch = random_batch(32)

    def source_grads(loss) -> dict[str, torch.Tensor]:
        loss.zero_grad(set_to_none=True)
        torch.manual_seed(0)
        out = loss(batch.clone())
        (out["loss_source_actor"] + out["loss_source_qvalue"]).backward()
        return {k: v.grad for k, v in loss.named_parameters() if v.grad is not None}

    loss = own_two_source_loss()
    before = source_grads(loss)
    assert {k.split("_network")[0] for k in before} == {
        "source_actor",
        "source1_actor",
        "source_qvalue",
        "source1_qvalue",
    }
    with torch.no_grad():
        for p in loss.source_actor_network_params.values(True, True):
            p.add_(torch.randn_like(p))
    after = source_grads(loss)
    for name, grad in before.items():
        changed = not torch.allclose(after[name], grad)
        assert changed == name.startswith("source_"), name


def test_a_list_of_one_source_is_the_single_source_loss():
    single = APTLoss(
        small_actor(0), small_critic(1), small_actor(2), source_qvalue_network=small_critic(3)
    )
    listed = APTLoss(
        small_actor(0), small_critic(1), [small_actor(2)], source_qvalue_network=[small_critic(3)]
    )
    batch = random_batch(16)
    outs = []
    for loss in (single, listed):
        loss.make_value_estimator(gamma=0.99)
        torch.manual_seed(5)
        outs.append(loss(batch.clone()))
    assert listed.num_sources == 1 and set(outs[0].keys()) == set(outs[1].keys())
    for key, value in outs[0].items():
        torch.testing.assert_close(outs[1][key], value, msg=key)


def test_several_sources_need_one_critic_each():
    with pytest.raises(ValueError, match="one entry per source"):
        APTLoss(
            small_actor(0),
            small_critic(1),
            [small_actor(2), small_actor(3)],
            source_qvalue_network=[small_critic(4)],
        )


# -- the source's temperature --------------------------------------------------------------
def own_critic_loss(**options) -> APTLoss:
    """One source with its own critic."""
    loss = APTLoss(
        small_actor(0),
        small_critic(1),
        small_actor(2),
        source_qvalue_network=small_critic(4),
        **options,
    )
    loss.make_value_estimator(gamma=0.99)
    return loss


def source_update_terms(loss: APTLoss, batch) -> dict[str, torch.Tensor]:
    torch.manual_seed(0)
    out = loss(batch.clone())
    return {k: out[k].detach() for k in ("loss_source_actor", "loss_source_qvalue")}


@pytest.mark.parametrize("source_alpha", ["shared", "own"])
def test_the_source_update_follows_its_own_temperature(source_alpha):
    """J1(psi) and the source critic's loss are the same for both forms while the two
    temperatures agree; moving the target actor's alpha moves them only with "shared",
    moving the source's own only with "own"."""
    batch = random_batch(32)
    loss = own_critic_loss(alpha_init=0.5, source_alpha=source_alpha)
    shared = own_critic_loss(alpha_init=0.5)
    start = source_update_terms(loss, batch)
    for key, value in source_update_terms(shared, batch).items():
        torch.testing.assert_close(start[key], value, rtol=0, atol=0, msg=key)
    with torch.no_grad():
        loss.log_alpha.fill_(math.log(5.0))
    moved = source_update_terms(loss, batch)
    for key in start:
        assert torch.equal(moved[key], start[key]) == (source_alpha == "own"), key
    if source_alpha == "own":
        with torch.no_grad():
            loss.source_log_alpha.fill_(math.log(5.0))
        moved = source_update_terms(loss, batch)
        assert all(not torch.equal(moved[key], start[key]) for key in start)


def test_the_source_temperature_loss_tracks_the_source_entropy():
    """`loss_source_alpha` is SAC's temperature loss on the source's own draws: its gradient
    in log alpha_S is -(E[log mu(a|s)] + target entropy), as `loss_alpha`'s is for pi."""
    loss = own_critic_loss(source_alpha="own")
    batch = random_batch(64)
    torch.manual_seed(0)
    out = loss(batch.clone())
    out["loss_source_alpha"].backward()
    torch.manual_seed(0)
    with torch.no_grad():  # the same draws: bootstrap of pi, a_pi, then a_mu
        loss._critic_loss(
            batch.clone(),
            loss.actor_network,
            loss.actor_network_params,
            loss.qvalue_network_params,
            loss.target_qvalue_network_params,
            loss._vmap_qnetworkN0,
        )
        loss._sample(loss.actor_network, loss.actor_network_params, batch)
        mu = loss._sample(loss.source_actors[0], loss.source_params(0), batch)
    expected = -(mu.log_prob.mean() + loss.target_entropy)
    torch.testing.assert_close(loss.source_log_alpha.grad, expected.reshape(1))
    torch.testing.assert_close(out["source_alpha"], loss.source_log_alpha.detach().exp()[0])
