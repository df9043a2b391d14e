"""Replay: sequence windows never cross an episode boundary (also after wrap-around), stats, state."""

import numpy as np
import pytest

from armswing.agent.replay import ReplayBuffer


def fill(buf, lengths, first_ep=0):
    """Episodes whose obs[:, 0] = 100·episode + step and next_obs[:, 0] = obs + 1; the last step terminates."""
    for e, n in enumerate(lengths, start=first_ep):
        steps = np.arange(n)
        obs = np.zeros((n, 2), np.float32)
        obs[:, 0] = 100 * e + steps
        obs[:, 1] = 1.0
        nxt = obs.copy()
        nxt[:, 0] += 1
        term = np.zeros(n)
        term[-1] = 1.0
        buf.add_episode(obs, np.full((n, 1), e, np.float32), steps.astype(np.float32), nxt, term)


def check_windows(b, seq_len, burn_in, oldest_step=None):
    """``oldest_step``: episode → its first step still stored (after wrap-around), default 0."""
    oldest_step = oldest_step or {}
    L = seq_len + burn_in
    ep, step, mask = b["episode_id"], b["step"], b["mask"]
    for i in range(ep.shape[0]):
        valid = ep[i] >= 0
        assert valid[0]  # the window starts inside an episode
        n_valid = valid.sum()
        assert valid[:n_valid].all()  # a prefix: never re-enters after leaving
        assert (ep[i, :n_valid] == ep[i, 0]).all()  # one episode only
        assert np.array_equal(step[i, :n_valid], step[i, 0] + np.arange(n_valid))  # consecutive steps
        assert np.array_equal(b["obs_seq"][i, :n_valid, 0], 100 * ep[i, 0] + step[i, :n_valid])
        assert np.array_equal(b["obs_seq"][i, 1 : n_valid + 1, 0], 100 * ep[i, 0] + step[i, :n_valid] + 1)
        trained = np.flatnonzero(mask[i])
        assert trained.size >= 1 and trained.size <= seq_len and valid[trained].all()
        assert np.array_equal(trained, np.arange(trained[0], trained[-1] + 1))
        burn = trained[0]  # steps before the first trained one only warm the LSTM
        assert burn <= burn_in and (burn == burn_in or step[i, 0] == oldest_step.get(ep[i, 0], 0))
        assert L == ep.shape[1]


@pytest.mark.parametrize(("seq_len", "burn_in"), [(4, 2), (3, 0), (1, 0)])
def test_sequences_never_cross_episode_boundaries(seq_len, burn_in):
    buf = ReplayBuffer(100, 2, 1)
    fill(buf, [3, 10, 1, 7, 12])
    b = buf.sample(500, np.random.default_rng(0), seq_len, burn_in)
    assert b["obs_seq"].shape == (500, seq_len + burn_in + 1, 2)
    check_windows(b, seq_len, burn_in)
    # the terminal flag sits on each episode's last step
    valid = b["episode_id"] >= 0
    last = b["step"] == np.array([3, 10, 1, 7, 12])[np.clip(b["episode_id"], 0, None)] - 1
    assert np.array_equal((b["terminated"] == 1.0)[valid], last[valid])


def test_wrap_around_overwrites_oldest_and_keeps_windows_valid():
    buf = ReplayBuffer(20, 2, 1)
    fill(buf, [8, 9, 7, 9])  # 33 transitions into 20 slots: episode 0 and part of 1 are gone
    assert len(buf) == 20 and buf.n_episodes == 4
    b = buf.sample(1000, np.random.default_rng(1), 4, 3)
    # 13 slots overwritten: episode 0 (8 steps) and steps 0..4 of episode 1 are gone
    check_windows(b, 4, 3, oldest_step={1: 5})
    assert set(np.unique(b["episode_id"][:, 0])) == {1, 2, 3}
    assert b["step"][b["episode_id"][:, 0] == 1, 0].min() == 5


def test_uniform_transitions_and_running_stats():
    buf = ReplayBuffer(100, 2, 1)
    fill(buf, [5, 6])
    b = buf.sample(64, np.random.default_rng(2))
    assert b["obs_seq"].shape == (64, 2, 2) and np.all(b["mask"] == 1.0)
    assert np.array_equal(b["obs_seq"][:, 1, 0], b["obs_seq"][:, 0, 0] + 1)
    all_obs = np.concatenate([100 * e + np.arange(n) for e, n in enumerate([5, 6])])
    assert buf.obs_mean[0] == pytest.approx(all_obs.mean(), rel=1e-6)
    assert buf.obs_var[0] == pytest.approx(all_obs.var(), rel=1e-6)
    assert buf.obs_var[1] == pytest.approx(0.0)


def test_state_dict_round_trip_gives_same_samples():
    a = ReplayBuffer(20, 2, 1)
    fill(a, [8, 9, 7])
    b = ReplayBuffer(20, 2, 1)
    b.load_state_dict(a.state_dict())
    sa, sb = a.sample(32, np.random.default_rng(3), 4, 2), b.sample(32, np.random.default_rng(3), 4, 2)
    assert all(np.array_equal(sa[k], sb[k]) for k in sa)
    fill(a, [5], first_ep=3)
    fill(b, [5], first_ep=3)
    assert np.array_equal(a.obs, b.obs) and np.array_equal(a.episode_id, b.episode_id)


def test_bad_input():
    with pytest.raises(ValueError, match="empty"):
        ReplayBuffer(10, 2, 1).sample(4, np.random.default_rng(0))
    with pytest.raises(ValueError, match="capacity"):
        fill(ReplayBuffer(3, 2, 1), [5])
