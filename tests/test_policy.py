"""policy.pt: save → load → deterministic mean actions with the stored observation normalisation."""

import numpy as np
import torch

from armswing.agent.networks import Actor
from armswing.agent.policy import load_policy, normalize_obs, save_policy


def test_normalize_obs_clips_at_ten_sigma():
    out = normalize_obs(np.array([1.0, 3.0, 1000.0]), np.array([1.0, 1.0, 0.0]), np.array([1.0, 4.0, 1.0]))
    assert np.allclose(out, [0.0, 1.0, 10.0], atol=1e-6)
    assert np.array_equal(normalize_obs(np.array([2.0]), None, None), [2.0])


def test_save_load_act(tmp_path):
    torch.manual_seed(0)
    actor = Actor(4, 2, 8, 6, "lstm")
    mean, var = np.array([0.5, 0, 0, 1], np.float32), np.array([4, 1, 1, 1], np.float32)
    save_policy(tmp_path / "policy.pt", actor, mean, var, "normal", 3, {"control_dt_s": 0.025})
    policy = load_policy(tmp_path / "policy.pt")
    assert policy.meta["format"] == "armswing-policy-v1" and policy.meta["seed"] == 3
    assert policy.arm_mode == "normal" and policy.obs_dim == 4 and policy.act_dim == 2
    obs = np.random.default_rng(0).normal(size=(5, 4)).astype(np.float32)
    policy.reset()
    acts = np.stack([policy.act(o) for o in obs])
    x = torch.from_numpy(normalize_obs(obs, mean, var)).unsqueeze(0)  # one episode of 5 steps
    expected = torch.tanh(actor(x)[0][0]).detach().numpy()
    assert acts.shape == (5, 2) and np.all(np.abs(acts) <= 1.0)
    assert np.allclose(acts, expected, atol=1e-5)
    policy.reset()
    assert np.allclose(policy.act(obs[0]), expected[0], atol=1e-6)
    assert list(tmp_path.iterdir()) == [tmp_path / "policy.pt"]  # no temporary file left behind


def test_policy_file_holds_cpu_tensors(tmp_path):
    save_policy(tmp_path / "policy.pt", Actor(4, 2, 8, 6, "mlp"), None, None, "fixed", 0, {})
    data = torch.load(tmp_path / "policy.pt", map_location="cpu", weights_only=False)
    assert {v.device.type for v in data["actor_state_dict"].values()} == {"cpu"}
    assert data["obs_mean"] is None and load_policy(tmp_path / "policy.pt").meta["arm_mode"] == "fixed"
