"""Networks: shapes, bounded log-std, flat parameter round trip, batched population actor == N forwards."""

import pytest
import torch

from armswing.agent.networks import Actor, PopulationActor, TwinCritic, get_flat_params, set_flat_params


@pytest.mark.parametrize("network", ["mlp", "lstm", "linear"])
def test_shapes_and_log_std_bounds(network):
    torch.manual_seed(0)
    actor, critic = Actor(5, 3, 16, 8, network, -5.0, 2.0), TwinCritic(5, 3, 16, 8, network)
    obs = 100 * torch.randn(4, 7, 5)
    mean, log_std, hidden = actor(obs)
    assert mean.shape == log_std.shape == (4, 7, 3)
    assert log_std.min() >= -5.0 and log_std.max() <= 2.0
    assert (hidden is None) == (network != "lstm")
    q1, q2 = critic(obs, torch.rand(4, 7, 3))
    assert q1.shape == q2.shape == (4, 7) and not torch.equal(q1, q2)
    with pytest.raises(ValueError, match="network"):
        Actor(5, 3, network="gru")


def test_flat_params_round_trip():
    actor = Actor(5, 3, 16, 8, "lstm")
    flat = get_flat_params(actor)
    assert flat.numel() == sum(p.numel() for p in actor.parameters())
    other = Actor(5, 3, 16, 8, "lstm")
    set_flat_params(other, flat)
    assert torch.equal(get_flat_params(other), flat)
    with pytest.raises(ValueError, match="flat"):
        set_flat_params(other, flat[:-1])


@pytest.mark.parametrize("network", ["mlp", "lstm", "linear"])
def test_population_actor_equals_separate_forwards(network):
    torch.manual_seed(1)
    template = Actor(5, 3, 16, 8, network)
    actors = [Actor(5, 3, 16, 8, network) for _ in range(4)]
    pop = PopulationActor(template, torch.stack([get_flat_params(a) for a in actors]))
    obs = torch.randn(6, 4, 5)  # 6 control steps of 4 members
    state, hidden = pop.initial_state(), [None] * 4
    for t in range(6):
        if t == 3:  # member 2 starts a new episode: its LSTM state is zeroed
            state = pop.reset_members(state, torch.tensor([2]))
            hidden[2] = None
        mean, log_std, state = pop(obs[t], state)
        for i, a in enumerate(actors):
            m, s, hidden[i] = a(obs[t, i].view(1, 1, 5), hidden[i])
            assert torch.allclose(mean[i], m.view(3), atol=1e-5)
            assert torch.allclose(log_std[i], s.view(3), atol=1e-5)


def test_linear_actor_is_two_affine_heads_and_keeps_mlp_critics():
    """network: linear (D-walk-9): mean = W·obs + b with no hidden layer; the critics stay the MLP."""
    torch.manual_seed(0)
    actor = Actor(5, 3, hidden_size=16, lstm_hidden_size=16, network="linear")
    assert [n for n, _ in actor.named_parameters()] == [
        "mean_head.weight", "mean_head.bias", "log_std_head.weight", "log_std_head.bias"]
    obs = torch.randn(2, 1, 5)
    mean, _, _ = actor(obs)
    torch.testing.assert_close(mean, obs @ actor.mean_head.weight.T + actor.mean_head.bias)
    critic = TwinCritic(5, 3, 16, 16, "linear")
    assert critic.q1.network == "mlp" and critic.q1.fc.in_features == 32
