"""Soft actor-critic (§3.2, Eqs 3.2–3.5) with twin critics, target critics and automatic entropy tuning.

The loss functions are pure: they take tensors and return a scalar loss, so each one can be checked
against a hand calculation. ``SACLearner`` holds the networks, target critics, Adam optimizers (with
``weight_decay`` = the L2 regularisation of Table 4), gradient-norm clipping and log α, and performs
one gradient step per ``update(batch)`` call.

Device: the learner runs where the actor's parameters are (``train.device``); the target critics
and log α are created there, the ``generator`` must be a Generator of that device, and ``update``
moves the batch there (a no-op when it already is). ``state_dict`` returns CPU tensors, and
``load_state_dict`` accepts CPU tensors whatever the learner's device.

Batch format (one layout for both networks; see ``replay.py``): with ``L`` steps per sequence,
``obs_seq`` (B, L+1, obs_dim) = [s_0, s'_0, s'_1, …, s'_{L-1}] (already normalised), ``actions``
(B, L, act_dim), ``rewards`` (B, L), ``terminated`` (B, L) in {0, 1}, ``mask`` (B, L) in {0, 1}
(1 = the step enters the losses). For the mlp network L = 1: ordinary transitions.
Every mean below is the masked mean Σ mask·x / Σ mask, i.e. (1/M) Σ over the M valid samples.
"""

from __future__ import annotations

import hashlib
import math

import torch
from torch import nn

from armswing.agent.device import to_cpu
from armswing.agent.networks import Actor, TwinCritic, squashed_gaussian_sample


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Σ mask·x / Σ mask (the 1/M Σ_i of the paper's equations over valid samples)."""
    return (x * mask).sum() / mask.sum().clamp_min(1.0)


def soft_target(
    reward: torch.Tensor,
    terminated: torch.Tensor,
    next_q1: torch.Tensor,
    next_q2: torch.Tensor,
    next_log_prob: torch.Tensor,
    gamma: float,
    alpha: float | torch.Tensor,
) -> torch.Tensor:
    """y = r + γ (1 − terminated) [min_j Q̄_j(s', a') − α log π(a'|s')]   (target inside Eq 3.2).

    Only termination (a fall, Gymnasium's ``terminated``) stops the bootstrap; a time-limit
    truncation bootstraps from the final observation as usual (Gymnasium 1.x semantics).
    """
    soft_value = torch.minimum(next_q1, next_q2) - alpha * next_log_prob
    return reward + gamma * (1.0 - terminated) * soft_value


def critic_loss(q1: torch.Tensor, q2: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """L_1 + L_2 with L_k = 1/(2M) Σ_i (y_i − Q_φk(s_i, a_i))²   (Eq 3.2); ``target`` carries no gradient."""
    target = target.detach()
    return 0.5 * masked_mean((target - q1).pow(2), mask) + 0.5 * masked_mean((target - q2).pow(2), mask)


def actor_loss(
    log_prob: torch.Tensor, q1_pi: torch.Tensor, q2_pi: torch.Tensor, alpha: float | torch.Tensor, mask: torch.Tensor
) -> torch.Tensor:
    """J_π(θ) = 1/M Σ_i (α log π_θ(ã_i|s_i) − min_j Q_φj(s_i, ã_i)),  ã_i ~ π_θ(·|s_i)   (Eq 3.4)."""
    return masked_mean(alpha * log_prob - torch.minimum(q1_pi, q2_pi), mask)


def alpha_loss(
    log_alpha: torch.Tensor, log_prob: torch.Tensor, target_entropy: float, mask: torch.Tensor
) -> torch.Tensor:
    """L_α = 1/M Σ_i −α (log π(a_i|s_i) + H̄)   (Eq 3.5), α = exp(log_alpha), log π detached.

    H̄ is the target entropy (nats); with the config's ``target_entropy_per_action`` = −1 it is
    −|A| (SAC's usual choice). If the policy's entropy −log π falls below H̄ the gradient with
    respect to log α is negative, so gradient descent raises α (more exploration), and vice versa.
    """
    return masked_mean(-log_alpha.exp() * (log_prob.detach() + target_entropy), mask)


@torch.no_grad()
def polyak_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """φ̄ ← τ φ + (1 − τ) φ̄ for every parameter, in place   (Eq 3.3)."""
    if not 0.0 < tau <= 1.0:
        raise ValueError(f"tau must be in (0, 1], got {tau}")
    targets, sources = list(target.parameters()), list(source.parameters())
    if len(targets) != len(sources):
        raise ValueError(f"target and source differ in parameter count: {len(targets)} != {len(sources)}")
    torch._foreach_mul_(targets, 1.0 - tau)  # one fused pass over all tensors, same arithmetic as a loop
    torch._foreach_add_(targets, sources, alpha=tau)


class SACLearner:
    """Networks, targets, optimizers and log α of one gradient-trained SAC agent."""

    def __init__(
        self,
        actor: Actor,
        critic: TwinCritic,
        *,
        gamma: float,
        polyak_tau: float,
        actor_lr: float,
        critic_lr: float,
        alpha_lr: float,
        grad_clip_norm: float,
        weight_decay: float,
        initial_alpha: float,
        target_entropy: float,
        generator: torch.Generator,
    ) -> None:
        self.actor, self.critic = actor, critic
        self.device = next(actor.parameters()).device
        if next(critic.parameters()).device != self.device:
            raise ValueError(f"critic must be on the actor's device {self.device}, got {next(critic.parameters()).device}")
        if generator.device.type != self.device.type:
            raise ValueError(f"generator must be a {self.device.type} Generator (the actor's device), "
                             f"got {generator.device.type}")
        self.critic_target = TwinCritic(
            actor.obs_dim, actor.act_dim, actor.hidden_size, actor.lstm_hidden_size, actor.network
        ).to(self.device)
        self.critic_target.load_state_dict(critic.state_dict())
        self.critic_target.requires_grad_(False)
        self.gamma, self.tau, self.grad_clip_norm = gamma, polyak_tau, grad_clip_norm
        self.actor_lr, self.weight_decay = actor_lr, weight_decay
        self.target_entropy = target_entropy
        self.log_alpha = torch.tensor(math.log(initial_alpha), device=self.device, requires_grad=True)
        self.actor_opt = self.new_actor_optimizer()
        self.critic_opt = adam(critic.parameters(), lr=critic_lr, weight_decay=weight_decay)
        self.alpha_opt = adam([self.log_alpha], lr=alpha_lr)
        self.generator = generator
        # the mlp network needs only s'; the recurrent one runs over the whole sequence for its state
        self._seq_from = 0 if actor.recurrent else 1

    def new_actor_optimizer(self) -> torch.optim.Adam:
        return adam(self.actor.parameters(), lr=self.actor_lr, weight_decay=self.weight_decay)

    @property
    def alpha(self) -> float:
        return float(self.log_alpha.detach().exp())

    def update(self, batch: dict[str, torch.Tensor]) -> dict[str, float]:
        """One gradient step on critics (Eq 3.2), actor (Eq 3.4), α (Eq 3.5), then targets (Eq 3.3).

        Speed without changing the maths: the target (r, s', a' ~ π(s')) is built under
        ``no_grad``; for the mlp network the actor runs on s with gradients and on s' without
        (the s' half never receives a gradient); the actor-loss pass through the critics computes
        input gradients only (critic parameters frozen); the actor and α losses share one backward
        (they touch disjoint parameters); Adam is fused; the three returned numbers leave the
        device in one transfer.
        """
        batch = {k: v.to(self.device, non_blocking=True) for k, v in batch.items()}
        obs_seq, actions, mask = batch["obs_seq"], batch["actions"], batch["mask"]
        n_batch, n_obs = obs_seq.shape[0], obs_seq.shape[1]
        steps = actions.shape[1]
        alpha = self.log_alpha.detach().exp()
        # one noise draw for all L+1 positions: ã at s_0..s_{L-1} (actor loss), a' at s'_0..s'_{L-1} (target)
        noise = torch.randn((n_batch, n_obs, self.actor.act_dim), generator=self.generator, device=self.device)
        if self.actor.recurrent:  # one pass over the whole window (the hidden state needs every step)
            mean, log_std, _ = self.actor(obs_seq)
            a_pi, logp_pi = squashed_gaussian_sample(mean, log_std, noise)
            a_next, logp_next = a_pi.detach(), logp_pi.detach()
            a_pi, logp_pi = a_pi[:, :steps], logp_pi[:, :steps]
        else:  # L = 1: s = obs_seq[:, :1], s' = obs_seq[:, 1:]
            with torch.no_grad():
                mean, log_std, _ = self.actor(obs_seq[:, 1:].contiguous())
                a_next, logp_next = squashed_gaussian_sample(mean, log_std, noise[:, 1:])
            mean, log_std, _ = self.actor(obs_seq[:, :1].contiguous())
            a_pi, logp_pi = squashed_gaussian_sample(mean, log_std, noise[:, :1])

        with torch.no_grad():
            s = self._seq_from
            nq1, nq2 = self.critic_target(obs_seq[:, s:].contiguous(), a_next)
            target = soft_target(
                batch["rewards"], batch["terminated"], nq1[:, -steps:], nq2[:, -steps:],
                logp_next[:, -steps:], self.gamma, alpha,
            )
        obs = obs_seq[:, :steps].contiguous()  # contiguous (B, T, F): linear layers run as one 2-D matmul
        q1, q2 = self.critic(obs, actions)
        loss_q = critic_loss(q1, q2, target, mask)
        self.critic_opt.zero_grad(set_to_none=True)
        loss_q.backward()
        nn.utils.clip_grad_norm_(self.critic.parameters(), self.grad_clip_norm, foreach=True)
        self.critic_opt.step()

        self.critic.requires_grad_(False)
        q1_pi, q2_pi = self.critic(obs, a_pi)
        self.critic.requires_grad_(True)
        loss_pi = actor_loss(logp_pi, q1_pi, q2_pi, alpha, mask)
        loss_a = alpha_loss(self.log_alpha, logp_pi, self.target_entropy, mask)  # log π detached inside
        self.actor_opt.zero_grad(set_to_none=True)
        self.alpha_opt.zero_grad(set_to_none=True)
        (loss_pi + loss_a).backward()  # disjoint parameters: the same gradients as two backward calls
        nn.utils.clip_grad_norm_(self.actor.parameters(), self.grad_clip_norm, foreach=True)
        self.actor_opt.step()
        self.alpha_opt.step()

        polyak_update(self.critic_target, self.critic, self.tau)
        out = torch.stack([loss_q.detach(), loss_pi.detach(), self.log_alpha.detach().exp()]).tolist()
        return dict(zip(("critic_loss", "actor_loss", "alpha"), out, strict=True))

    @torch.no_grad()
    def q0(self, obs0: torch.Tensor) -> float:
        """min_j Q_φj(s_0, μ(s_0)) at initial observations (B, obs_dim): MATLAB's "Episode Q0", averaged."""
        x = obs0.to(self.device).unsqueeze(1)
        mean, _, _ = self.actor(x)
        q1, q2 = self.critic(x, torch.tanh(mean))
        return float(torch.minimum(q1, q2).mean())

    def state_dict(self) -> dict:
        """Every tensor on the CPU (checkpoints resume on any device)."""
        return to_cpu({
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "critic_target": self.critic_target.state_dict(),
            "actor_opt": self.actor_opt.state_dict(),
            "critic_opt": self.critic_opt.state_dict(),
            "alpha_opt": self.alpha_opt.state_dict(),
            "log_alpha": self.log_alpha.detach().clone(),
            "generator": self.generator.get_state(),
            "generator_device": self.generator.device.type,
        })

    def load_state_dict(self, state: dict) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.critic_target.load_state_dict(state["critic_target"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.alpha_opt.load_state_dict(state["alpha_opt"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        self.set_generator_state(state["generator"], state.get("generator_device", "cpu"))

    def set_generator_state(self, gen_state: torch.Tensor, saved_device: str) -> bool:
        """Restore the noise Generator; True when restored exactly.

        A CPU Generator's state (Mersenne twister) and a CUDA one's (Philox seed + offset) differ, so a
        checkpoint written on another device type cannot continue the same stream: the Generator is
        then re-seeded from a hash of the saved state (deterministic, not the uninterrupted stream).
        """
        if saved_device == self.generator.device.type:
            self.generator.set_state(gen_state)
            return True
        self.generator.manual_seed(reseed_from_state(gen_state))
        return False


def adam(params, lr: float, weight_decay: float = 0.0) -> torch.optim.Adam:
    """Adam with the fused kernel (CPU and CUDA): the same update rule, one pass over all tensors."""
    return torch.optim.Adam(params, lr=lr, weight_decay=weight_decay, fused=True)


def reseed_from_state(gen_state: torch.Tensor) -> int:
    """A deterministic 63-bit seed from a saved Generator state (device changed on resume)."""
    digest = hashlib.sha256(gen_state.cpu().numpy().tobytes()).digest()
    return int.from_bytes(digest[:8], "little") % (2**63 - 1)
