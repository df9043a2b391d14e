"""Training throughput of the mlp and LSTM paths, as ratios against references, printed in one run:

1. population rollout: control steps/s of 24 batched mlp actors + ``BatchWalker`` (``population.rollout``)
   against the raw physics rate (the same ``BatchWalker`` stepped with fixed zero actions).
2. mlp SAC: gradient steps/s of ``SACLearner`` against Stable-Baselines3 SAC (net_arch [256, 256], batch 256),
   both on a filled buffer (5000 random transitions, obs 37, act 8). Each counted step is "sample one
   mini-batch of 256 from the replay buffer + one gradient step" on both sides: SB3's
   ``model.train(gradient_steps=N, batch_size=256)`` against N × (``ReplayBuffer.sample`` + normalise +
   ``SACLearner.update``). The two critics differ: ours is Figure 1(b) (obs→256, act→256,
   concat 512→256, →1; 143 k multiply-adds per sample), SB3's is concat(obs, act)→256→256→1 (77 k),
   so the FLOP-normalised ratio is printed too.
3. lstm SAC (batch 256 × sequence 8): ``SACLearner.update`` against a naive ``nn.LSTM`` version of the same
   update (two separate concat critics, per-tensor Adam, the actor-loss pass and α loss as separate
   backward passes, the actor's gradient graph over the whole window).

Issue 3's targets for these ratios (≥ 0.75×, ≥ 2×, ≥ 3×) are retired (issue 40). Measured on the
project's 2-core machine they gave 0.64×, 0.76× (1.41× per FLOP) and 1.10×, and each printed FAIL.
They were set for an mlp and the paper's LSTM agent. The default agent is now a linear actor with mlp
critics (D-walk-9), and no shipped policy uses the mlp actor or the LSTM. The default's population
rollout is held to issue 26's target by ``physics_cost.py`` (raw physics ≥ 0.9 of the whole rollout;
0.97 in issue 40). A run's time is held per generation and per run (``generation_time.py``,
``budget_tradeoff.py``), not against Stable-Baselines3 or a naive LSTM. Meeting 2× over SB3 with a
critic of 1.85× its multiply-adds would take 3.7× per FLOP. The script stays to compare the three
paths when one of them changes. It prints ratios and no verdict (paper/notebook/stability.md,
"Retired speed targets").

Medians of ``--repeats`` runs, one torch thread by default (``--threads``). Needs Stable-Baselines3
(``envs/bench-requirements.txt``).

    OMP_NUM_THREADS=1 .venv/bin/python bench/perf/train_throughput.py [--repeats 3] [--threads 1]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from armswing.agent.networks import (
    Actor,
    TwinCritic,
    squashed_gaussian_sample,
)
from armswing.agent.policy import normalize_obs
from armswing.agent.replay import ReplayBuffer
from armswing.agent.sac import SACLearner, actor_loss, alpha_loss, critic_loss, polyak_update, soft_target

OBS, ACT, HID, BATCH = 37, 8, 256, 256


# ------------------------------------------------------------------ 1. population rollout


def rollout_ratio(config: dict, n: int = 24, steps: int = 200) -> tuple[float, float]:
    """(population control steps/s with 24 mlp actors, physics-only steps/s with zero actions)."""
    from agent_speed import population_rate  # bench/perf/ is on sys.path when this script runs

    torch.manual_seed(0)
    return population_rate(config, "mlp", n, steps)


# ------------------------------------------------------------------ 2. mlp SAC against SB3


def _learner(network: str) -> SACLearner:
    torch.manual_seed(0)
    return SACLearner(
        Actor(OBS, ACT, HID, HID, network), TwinCritic(OBS, ACT, HID, HID, network), gamma=0.99, polyak_tau=0.005,
        actor_lr=1e-4, critic_lr=5e-4, alpha_lr=3e-4, grad_clip_norm=1.0, weight_decay=1e-5, initial_alpha=0.2,
        target_entropy=-float(ACT), generator=torch.Generator().manual_seed(0),
    )


def _random_episodes(buf: ReplayBuffer, rng: np.random.Generator, n: int = 5000, length: int = 200) -> None:
    for _ in range(n // length):
        buf.add_episode(rng.standard_normal((length, OBS)), rng.uniform(-1, 1, (length, ACT)),
                        rng.standard_normal(length), rng.standard_normal((length, OBS)), np.zeros(length))


def ours_mlp_rate(steps: int) -> float:
    """Gradient steps/s: replay sample (256) + normalise + ``SACLearner.update``, as ``Trainer.sac_phase``."""
    learner, rng = _learner("mlp"), np.random.default_rng(0)
    buf = ReplayBuffer(10_000, OBS, ACT)
    _random_episodes(buf, rng)
    mean, var = buf.obs_mean, buf.obs_var

    def step():
        b = buf.sample(BATCH, rng)
        b["obs_seq"] = normalize_obs(b["obs_seq"], mean, var)
        learner.update({k: torch.from_numpy(b[k]) for k in ("obs_seq", "actions", "rewards", "terminated", "mask")})

    for _ in range(3):
        step()
    t0 = time.perf_counter()
    for _ in range(steps):
        step()
    return steps / (time.perf_counter() - t0)


def sb3_mlp_rate(steps: int) -> float:
    """Gradient steps/s of SB3 SAC ``model.train(gradient_steps, batch_size=256)`` on a filled buffer."""
    import gymnasium as gym
    from stable_baselines3 import SAC
    from stable_baselines3.common.logger import configure

    env = gym.make("armswing/Walker-v0", arm_mode="normal")
    model = SAC("MlpPolicy", env, policy_kwargs={"net_arch": [HID, HID]}, batch_size=BATCH, buffer_size=10_000,
                learning_starts=0, device="cpu", seed=0)
    model.set_logger(configure(None, []))
    rb, n, rng = model.replay_buffer, 5000, np.random.default_rng(0)
    rb.observations[:n] = rng.standard_normal((n, 1, OBS))
    rb.next_observations[:n] = rng.standard_normal((n, 1, OBS))
    rb.actions[:n] = rng.uniform(-1, 1, (n, 1, ACT))
    rb.rewards[:n] = rng.standard_normal((n, 1))
    rb.pos = n
    model.train(gradient_steps=3, batch_size=BATCH)
    t0 = time.perf_counter()
    model.train(gradient_steps=steps, batch_size=BATCH)
    return steps / (time.perf_counter() - t0)


def critic_macs(ours: bool) -> int:
    """Multiply-adds per sample of one critic (ours: Figure 1(b) without LSTM; SB3: [256, 256])."""
    if ours:
        return OBS * HID + ACT * HID + 2 * HID * HID + HID
    return (OBS + ACT) * HID + HID * HID + HID


# ------------------------------------------------------------------ 3. lstm SAC against a naive nn.LSTM update


class NaiveCritic(nn.Module):
    """Figure 1(b) written plainly: concat, FC–ReLU, nn.LSTM, linear (the same function as ``Critic``)."""

    def __init__(self) -> None:
        super().__init__()
        self.fc_state, self.fc_action = nn.Linear(OBS, HID), nn.Linear(ACT, HID)
        self.fc, self.lstm, self.out = nn.Linear(2 * HID, HID), nn.LSTM(HID, HID, batch_first=True), nn.Linear(HID, 1)

    def forward(self, obs, act):
        x = F.relu(self.fc(F.relu(torch.cat([self.fc_state(obs), self.fc_action(act)], -1))))
        return self.out(self.lstm(x)[0]).squeeze(-1)


class NaiveSAC:
    """The straightforward SAC update (Eqs 3.2–3.5) with nn.LSTM networks and per-tensor Adam."""

    def __init__(self) -> None:
        torch.manual_seed(0)
        self.actor = Actor(OBS, ACT, HID, HID, "lstm")
        self.q1, self.q2 = NaiveCritic(), NaiveCritic()
        self.t1, self.t2 = NaiveCritic(), NaiveCritic()
        self.t1.load_state_dict(self.q1.state_dict())
        self.t2.load_state_dict(self.q2.state_dict())
        self.critics = nn.ModuleList([self.q1, self.q2])
        self.log_alpha = torch.tensor(math.log(0.2), requires_grad=True)
        self.opt_pi = torch.optim.Adam(self.actor.parameters(), lr=1e-4, weight_decay=1e-5, foreach=False)
        self.opt_q = torch.optim.Adam(self.critics.parameters(), lr=5e-4, weight_decay=1e-5, foreach=False)
        self.opt_a = torch.optim.Adam([self.log_alpha], lr=3e-4, foreach=False)

    def update(self, b: dict) -> dict:
        obs_seq, actions, mask = b["obs_seq"], b["actions"], b["mask"]
        steps = actions.shape[1]
        alpha = self.log_alpha.exp().detach()
        mean, log_std, _ = self.actor(obs_seq)
        a_pi, logp = squashed_gaussian_sample(mean, log_std, torch.randn(mean.shape))
        with torch.no_grad():
            y = soft_target(b["rewards"], b["terminated"], self.t1(obs_seq, a_pi)[:, -steps:],
                            self.t2(obs_seq, a_pi)[:, -steps:], logp[:, -steps:], 0.99, alpha)
        obs = obs_seq[:, :steps]
        loss_q = critic_loss(self.q1(obs, actions), self.q2(obs, actions), y, mask)
        self.opt_q.zero_grad()
        loss_q.backward()
        nn.utils.clip_grad_norm_(self.critics.parameters(), 1.0)
        self.opt_q.step()
        loss_pi = actor_loss(logp[:, :steps], self.q1(obs, a_pi[:, :steps]), self.q2(obs, a_pi[:, :steps]), alpha, mask)
        self.opt_pi.zero_grad()
        loss_pi.backward()
        nn.utils.clip_grad_norm_(self.actor.parameters(), 1.0)
        self.opt_pi.step()
        loss_a = alpha_loss(self.log_alpha, logp[:, :steps], -float(ACT), mask)
        self.opt_a.zero_grad()
        loss_a.backward()
        self.opt_a.step()
        for t, q in ((self.t1, self.q1), (self.t2, self.q2)):
            polyak_update(t, q, 0.005)
        return {"critic_loss": loss_q.item(), "actor_loss": loss_pi.item(), "alpha": float(self.log_alpha.detach().exp())}


def lstm_batch(seq: int = 8) -> dict:
    g = torch.Generator().manual_seed(0)
    return {"obs_seq": torch.randn(BATCH, seq + 1, OBS, generator=g),
            "actions": torch.rand(BATCH, seq, ACT, generator=g) * 2 - 1,
            "rewards": torch.randn(BATCH, seq, generator=g), "terminated": torch.zeros(BATCH, seq),
            "mask": torch.ones(BATCH, seq)}


def update_rate(learner, batch: dict, steps: int) -> float:
    learner.update(batch)  # warm-up
    t0 = time.perf_counter()
    for _ in range(steps):
        learner.update(batch)
    return steps / (time.perf_counter() - t0)


# ------------------------------------------------------------------ report


def ratio_text(ratio: float) -> str:
    return f"ratio {ratio:.2f}"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--config", default="config.yaml")
    args = p.parse_args()
    from agent_speed import load_bench_config  # bench/perf/ is on sys.path when this script runs

    torch.set_num_threads(args.threads)
    med = statistics.median
    config = load_bench_config(args.config)
    print(f"torch {torch.__version__}, {args.threads} thread(s), medians of {args.repeats} repeats")

    rates = [rollout_ratio(config) for _ in range(args.repeats)]
    pop, phys = med(r[0] for r in rates), med(r[1] for r in rates)
    print(f"1. rollout n=24 mlp: {pop:7.1f} population control steps/s vs raw physics {phys:7.1f}/s; "
          f"{ratio_text(pop / phys)}")

    ours = med(ours_mlp_rate(40) for _ in range(args.repeats))
    sb3 = med(sb3_mlp_rate(40) for _ in range(args.repeats))
    flops = critic_macs(True) / critic_macs(False)
    print(f"2. mlp SAC batch 256 (replay sample + 1 gradient step): ours {ours:6.1f}/s ({1000 / ours:.1f} ms) vs "
          f"SB3 {sb3:6.1f}/s ({1000 / sb3:.1f} ms); {ratio_text(ours / sb3)}; our critic has "
          f"{flops:.2f}x SB3's multiply-adds per sample, FLOP-normalised ratio {ours / sb3 * flops:.2f}")

    batch = lstm_batch()
    fast = med(update_rate(_learner("lstm"), batch, 3) for _ in range(args.repeats))
    naive = med(update_rate(NaiveSAC(), batch, 3) for _ in range(args.repeats))
    print(f"3. lstm SAC batch 256 x seq 8 (1 gradient step): ours {fast:5.2f}/s ({1000 / fast:.0f} ms) vs naive "
          f"nn.LSTM {naive:5.2f}/s ({1000 / naive:.0f} ms); {ratio_text(fast / naive)}")


if __name__ == "__main__":
    main()
