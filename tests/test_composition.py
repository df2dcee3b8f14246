"""`composition.transfer_terms`: APT-RL's terms over network outputs, with a sources axis."""

from __future__ import annotations

import pytest
import torch

from aptrl_torchrl.objectives import functional as F
from aptrl_torchrl.objectives.composition import Draws, SourceUpdate, transfer_terms

K, B, A = 3, 8, 2


def draws(seed: int, sources: int | None = None) -> Draws:
    g = torch.Generator().manual_seed(seed)
    lead = (K, B) if sources is None else (sources, K, B)
    loc, scale = torch.randn(*lead, A, generator=g), torch.rand(*lead, A, generator=g) + 0.1
    action = torch.tanh(loc + scale * torch.randn(*lead, A, generator=g))
    return Draws(action, torch.randn(*lead, generator=g), loc, scale)


def terms(options, mu: Draws, q_mu: torch.Tensor, q_own: torch.Tensor):
    pi, q_pi = draws(0), torch.randn(K, B, generator=torch.Generator().manual_seed(1))
    alpha = torch.full((K, 1), 0.2)
    box = torch.zeros(A), torch.ones(A)
    update = SourceUpdate(sync=True, own_critic=True)
    return transfer_terms(options, update, alpha, pi, q_pi, mu, q_mu, q_own, *box, value_scale=0.01)


def one_source(mu: Draws, s: int) -> Draws:
    return Draws(*(t[s : s + 1] for t in (mu.action, mu.log_prob, mu.loc, mu.scale)))


@pytest.mark.parametrize("advantage", ["worth", "soft", "q"])
@pytest.mark.parametrize("j2", ["cross_entropy", "bce"])
def test_two_sources_are_the_sum_of_each_alone(advantage, j2):
    """With sources [S=2, K, B], the loss terms are the sums of each source's terms alone and
    the diagnostics are each source's own (a wrong axis or broadcast breaks both)."""
    options = F.TransferOptions(advantage=advantage, j2=j2, beta_reduction="sample")
    mu = draws(2, sources=2)
    g = torch.Generator().manual_seed(3)
    q_mu, q_own = torch.randn(2, K, B, generator=g), torch.randn(2, K, B, generator=g)
    both = terms(options, mu, q_mu, q_own)
    alone = [terms(options, one_source(mu, s), q_mu[s : s + 1], q_own[s : s + 1]) for s in (0, 1)]
    for key in ("loss_transfer", "loss_source_actor"):
        assert both[key].shape == (K, B)
        torch.testing.assert_close(both[key], alone[0][key] + alone[1][key])
    for key in ("beta", "advantage_source", "advantage_target", "q_gap", "cross_entropy"):
        assert both[key].shape == (2, K, B)
        torch.testing.assert_close(both[key], torch.cat([alone[0][key], alone[1][key]]))
    assert not torch.allclose(both["beta"][0], both["beta"][1])  # the sources differ


def test_beta_grad_needs_its_draws():
    mu = draws(2, sources=1)
    q = torch.randn(1, K, B)
    with pytest.raises(ValueError, match="redraw"):
        terms(F.TransferOptions(beta_grad=True), mu, q, q)
