"""SAC losses (Eqs 3.2–3.5) against hand calculations, polyak (Eq 3.3), entropy-coefficient direction."""

import math

import pytest
import torch

from armswing.agent.networks import Actor, TwinCritic, squashed_gaussian_sample
from armswing.agent.sac import SACLearner, actor_loss, alpha_loss, critic_loss, polyak_update, soft_target


def t(*v):
    return torch.tensor(v, dtype=torch.float32)


def test_soft_target_bootstraps_only_when_not_terminated():
    # y0 = 1 + 0.9 (min(3, 4) - 0.2 * (-1)) = 3.88 ; y1 = 2 (terminated: no bootstrap)
    y = soft_target(t(1, 2), t(0, 1), t(3, 5), t(4, 1), t(-1, 0.5), gamma=0.9, alpha=0.2)
    assert torch.allclose(y, t(3.88, 2.0))


def test_critic_loss_hand_calculation():
    q1, q2, y = t(3, 1), t(4, 2), t(3.88, 2)
    # L1 = 1/(2·2) (0.88² + 1²) = 0.4436 ; L2 = 1/(2·2) (0.12² + 0) = 0.0036
    assert critic_loss(q1, q2, y, t(1, 1)).item() == pytest.approx(0.4472, abs=1e-6)
    # the masked-out second sample does not count: M = 1
    assert critic_loss(q1, q2, y, t(1, 0)).item() == pytest.approx(0.5 * 0.7744 + 0.5 * 0.0144, abs=1e-6)


def test_actor_loss_hand_calculation():
    # (0.2·(−1) − min(3, 4) + 0.2·0.5 − min(1, 2)) / 2 = (−3.2 − 0.9)/2
    assert actor_loss(t(-1, 0.5), t(3, 1), t(4, 2), 0.2, t(1, 1)).item() == pytest.approx(-2.05, abs=1e-6)


@pytest.mark.parametrize(("log_prob", "expected_loss", "alpha_goes"), [((-1.0, -3.0), 2.0, "down"), ((3.0, 3.0), -0.5, "up")])
def test_alpha_loss_value_and_update_direction(log_prob, expected_loss, alpha_goes):
    log_alpha = torch.tensor(math.log(0.5), requires_grad=True)
    loss = alpha_loss(log_alpha, t(*log_prob), target_entropy=-2.0, mask=t(1, 1))
    assert loss.item() == pytest.approx(expected_loss, abs=1e-6)
    loss.backward()
    # d/dlogα [−α (logπ + H̄)] = −α (logπ + H̄) = the loss itself; descent moves against it
    assert log_alpha.grad.item() == pytest.approx(expected_loss, abs=1e-6)
    opt = torch.optim.SGD([log_alpha], lr=0.1)
    opt.step()
    assert (log_alpha.item() < math.log(0.5)) == (alpha_goes == "down")


def test_polyak_update():
    target, source = torch.nn.Linear(2, 1), torch.nn.Linear(2, 1)
    with torch.no_grad():
        target.weight.copy_(t(1.0, 2.0).view(1, 2))
        target.bias.fill_(4.0)
        source.weight.copy_(t(3.0, -2.0).view(1, 2))
        source.bias.fill_(0.0)
    polyak_update(target, source, tau=0.25)
    assert torch.allclose(target.weight, t(1.5, 1.0).view(1, 2))
    assert torch.allclose(target.bias, t(3.0))
    with pytest.raises(ValueError, match="tau"):
        polyak_update(target, source, tau=0.0)


def test_squashed_gaussian_log_prob_matches_change_of_variables():
    mean, log_std, noise = t(0.3, -0.5), t(-0.2, 0.1), t(0.7, -1.1)
    a, logp = squashed_gaussian_sample(mean, log_std, noise)
    u = mean + log_std.exp() * noise
    normal = torch.distributions.Normal(mean, log_std.exp())
    expected = (normal.log_prob(u) - torch.log(1 - torch.tanh(u) ** 2)).sum()
    assert torch.allclose(a, torch.tanh(u))
    assert logp.item() == pytest.approx(expected.item(), abs=1e-5)


@pytest.mark.parametrize("network", ["mlp", "lstm"])
def test_learner_update_moves_targets_by_tau(network):
    torch.manual_seed(0)
    actor = Actor(3, 2, 8, 4, network)
    critic = TwinCritic(3, 2, 8, 4, network)
    learner = SACLearner(actor, critic, gamma=0.99, polyak_tau=0.1, actor_lr=1e-3, critic_lr=1e-3, alpha_lr=1e-3,
                         grad_clip_norm=1.0, weight_decay=1e-5, initial_alpha=0.2, target_entropy=-2.0,
                         generator=torch.Generator().manual_seed(0))
    steps = 1 if network == "mlp" else 5
    batch = {"obs_seq": torch.randn(6, steps + 1, 3), "actions": torch.rand(6, steps, 2) * 2 - 1,
             "rewards": torch.randn(6, steps), "terminated": torch.zeros(6, steps), "mask": torch.ones(6, steps)}
    old_target = [p.clone() for p in learner.critic_target.parameters()]
    old_actor = [p.clone() for p in actor.parameters()]
    out = learner.update(batch)
    assert set(out) == {"critic_loss", "actor_loss", "alpha"} and all(math.isfinite(v) for v in out.values())
    for p_t, p_old, p in zip(learner.critic_target.parameters(), old_target, critic.parameters(), strict=True):
        assert torch.allclose(p_t, 0.9 * p_old + 0.1 * p, atol=1e-6)
    assert any(not torch.equal(a, b) for a, b in zip(actor.parameters(), old_actor, strict=True))
    assert out["alpha"] != pytest.approx(0.2, abs=1e-9)


def _learner(seed=0):
    torch.manual_seed(0)
    return SACLearner(Actor(3, 2, 8, 4, "mlp"), TwinCritic(3, 2, 8, 4, "mlp"), gamma=0.99, polyak_tau=0.1,
                      actor_lr=1e-3, critic_lr=1e-3, alpha_lr=1e-3, grad_clip_norm=1.0, weight_decay=1e-5,
                      initial_alpha=0.2, target_entropy=-2.0, generator=torch.Generator().manual_seed(seed))


def test_learner_state_dict_restores_the_noise_stream_on_the_same_device_type():
    a, b = _learner(0), _learner(1)
    state = a.state_dict()
    assert state["generator_device"] == "cpu" and state["log_alpha"].device.type == "cpu"
    b.load_state_dict(state)
    assert torch.equal(torch.randn(5, generator=a.generator), torch.randn(5, generator=b.generator))


def test_a_generator_state_from_another_device_type_reseeds_deterministically():
    """A CUDA Generator's state cannot drive a CPU Generator: both learners re-seed from its hash."""
    a, b = _learner(0), _learner(1)
    foreign = torch.arange(16, dtype=torch.uint8)  # stands in for a CUDA (Philox) state
    assert a.set_generator_state(foreign, "cuda") is False and b.set_generator_state(foreign, "cuda") is False
    assert torch.equal(torch.randn(5, generator=a.generator), torch.randn(5, generator=b.generator))
    assert a.set_generator_state(_learner(0).generator.get_state(), "cpu") is True
    assert torch.equal(torch.randn(5, generator=a.generator),
                       torch.randn(5, generator=torch.Generator().manual_seed(0)))
