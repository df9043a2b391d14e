"""Actor and critic networks of §3.3 (Figure 1), a batched population actor, flat-parameter helpers.

Shapes: every network takes sequences ``(batch, time, features)``. The ``mlp`` variant (a CPU-budget
deviation, paper/DEVIATIONS.md D-agent-3) drops the LSTM layers and treats each time step
independently, so the same training code serves both variants. The ``linear`` variant (DEVIATIONS
D-walk-9) is the actor's only: its two heads read the normalised observation directly (no hidden
layers, as Mania et al. 2018's linear policies), while the critics stay the ``mlp`` network.

Actor (Figure 1a): obs → FC(H)–ReLU → FC(H)–ReLU → [LSTM(Hl)] → mean head, log-std head.
The policy is a tanh-squashed Gaussian: ``u ~ N(mean, exp(log_std)^2)``, ``a = tanh(u)`` in
[-1, 1]; the environment maps [-1, 1] onto torques or set-points. ``log_std`` is bounded smoothly,
``log_std = min + (max - min) * (tanh(raw) + 1) / 2`` (CleanRL's form), so it never leaves
[log_std_min, log_std_max].

Critic (Figure 1b): obs → FC(H), action → FC(H), concatenate, ReLU, FC(H)–ReLU, [LSTM(Hl)],
linear output (one Q value per step).
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

NETWORKS = ("lstm", "mlp", "linear")
LOG2 = math.log(2.0)


def _check_network(network: str) -> None:
    if network not in NETWORKS:
        raise ValueError(f"network must be one of {NETWORKS}, got {network!r}")


def bound_log_std(raw: torch.Tensor, log_std_min: float, log_std_max: float) -> torch.Tensor:
    """Map an unbounded head output smoothly into [log_std_min, log_std_max]."""
    return log_std_min + 0.5 * (log_std_max - log_std_min) * (torch.tanh(raw) + 1.0)


def squashed_gaussian_sample(
    mean: torch.Tensor, log_std: torch.Tensor, noise: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Reparameterised sample a = tanh(mean + std * noise) and its log-density log π(a|s).

    log π(a|s) = Σ_j [log N(u_j; mean_j, std_j) − log(1 − tanh(u_j)^2)], with the Jacobian term in
    the numerically stable form log(1 − tanh(u)^2) = 2 (log 2 − u − softplus(−2u)).
    Returns ``(action, log_prob)`` with log_prob summed over the last (action) axis.
    """
    std = log_std.exp()
    u = mean + std * noise
    gauss = -0.5 * noise.pow(2) - log_std - 0.5 * math.log(2.0 * math.pi)
    jacobian = 2.0 * (LOG2 - u - F.softplus(-2.0 * u))
    return torch.tanh(u), (gauss - jacobian).sum(-1)


class Actor(nn.Module):
    """Gaussian policy network of Figure 1(a); ``forward`` returns (mean, log_std, hidden)."""

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden_size: int = 256,
        lstm_hidden_size: int = 256,
        network: str = "lstm",
        log_std_min: float = -5.0,
        log_std_max: float = 2.0,
    ) -> None:
        super().__init__()
        _check_network(network)
        self.obs_dim, self.act_dim, self.network = obs_dim, act_dim, network
        self.hidden_size, self.lstm_hidden_size = hidden_size, lstm_hidden_size
        self.log_std_min, self.log_std_max = log_std_min, log_std_max
        feat = obs_dim
        if network != "linear":
            self.fc1 = nn.Linear(obs_dim, hidden_size)
            self.fc2 = nn.Linear(hidden_size, hidden_size)
            feat = hidden_size
        if network == "lstm":
            self.lstm = nn.LSTM(hidden_size, lstm_hidden_size, batch_first=True)
            feat = lstm_hidden_size
        self.mean_head = nn.Linear(feat, act_dim)
        self.log_std_head = nn.Linear(feat, act_dim)

    @property
    def recurrent(self) -> bool:
        return self.network == "lstm"

    def forward(self, obs: torch.Tensor, hidden=None):
        """obs (B, T, obs_dim) → mean (B, T, act_dim), log_std (B, T, act_dim), hidden (h, c) or None."""
        x = obs if self.network == "linear" else F.relu(self.fc2(F.relu(self.fc1(obs))))
        if self.recurrent:
            x, hidden = self.lstm(x, hidden)
        log_std = bound_log_std(self.log_std_head(x), self.log_std_min, self.log_std_max)
        return self.mean_head(x), log_std, hidden


class Critic(nn.Module):
    """Q network of Figure 1(b); ``forward(obs, act)`` returns (q (B, T), hidden)."""

    def __init__(
        self, obs_dim: int, act_dim: int, hidden_size: int = 256, lstm_hidden_size: int = 256, network: str = "lstm"
    ) -> None:
        super().__init__()
        _check_network(network)
        network = "mlp" if network == "linear" else network  # a linear actor keeps Figure 1(b)'s MLP critics
        self.network, self.hidden_size = network, hidden_size
        self.fc_state = nn.Linear(obs_dim, hidden_size)
        self.fc_action = nn.Linear(act_dim, hidden_size)
        self.fc = nn.Linear(2 * hidden_size, hidden_size)
        feat = hidden_size
        if network == "lstm":
            self.lstm = nn.LSTM(hidden_size, lstm_hidden_size, batch_first=True)
            feat = lstm_hidden_size
        self.out = nn.Linear(feat, 1)

    def forward(self, obs: torch.Tensor, act: torch.Tensor, hidden=None):
        # fc(ReLU(concat(s_feat, a_feat))) written as W[:, :H] ReLU(s_feat) + W[:, H:] ReLU(a_feat) + b:
        # the same function, but the actor-loss pass (critic frozen) back-propagates only through the
        # action half, and no concatenated copy is made
        h, w = self.hidden_size, self.fc.weight
        x = F.linear(F.relu(self.fc_state(obs)), w[:, :h], self.fc.bias) + F.linear(F.relu(self.fc_action(act)), w[:, h:])
        x = F.relu(x)
        if self.network == "lstm":
            x, hidden = self.lstm(x, hidden)
        return self.out(x).squeeze(-1), hidden


class TwinCritic(nn.Module):
    """The two critics Q_φ1, Q_φ2 of Eq (3.2); ``forward`` returns (q1, q2), each (B, T)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden_size: int, lstm_hidden_size: int, network: str) -> None:
        super().__init__()
        self.q1 = Critic(obs_dim, act_dim, hidden_size, lstm_hidden_size, network)
        self.q2 = Critic(obs_dim, act_dim, hidden_size, lstm_hidden_size, network)

    def forward(self, obs: torch.Tensor, act: torch.Tensor):
        return self.q1(obs, act)[0], self.q2(obs, act)[0]


# ---------------------------------------------------------------- flat parameter vectors (ES genome)


def get_flat_params(module: nn.Module) -> torch.Tensor:
    """All parameters of ``module`` in ``named_parameters`` order as one detached 1-D float32 CPU copy."""
    return torch.cat([p.detach().reshape(-1) for p in module.parameters()]).cpu()


def set_flat_params(module: nn.Module, flat: torch.Tensor) -> None:
    """Copy a flat vector (the layout of ``get_flat_params``) into ``module``'s parameters in place.

    ``flat`` may live on any device; it is moved to the parameters' device in one transfer.
    """
    device = next(module.parameters()).device
    flat = torch.as_tensor(flat, dtype=torch.float32, device=device)
    n = sum(p.numel() for p in module.parameters())
    if flat.ndim != 1 or flat.numel() != n:
        raise ValueError(f"flat must be a 1-D vector of {n} parameters, got shape {tuple(flat.shape)}")
    offset = 0
    with torch.no_grad():
        for p in module.parameters():
            p.copy_(flat[offset : offset + p.numel()].view_as(p))
            offset += p.numel()


def param_slices(module: nn.Module) -> dict[str, tuple[slice, torch.Size]]:
    """name → (slice into the flat vector, tensor shape) for every parameter of ``module``."""
    out, offset = {}, 0
    for name, p in module.named_parameters():
        out[name] = (slice(offset, offset + p.numel()), p.shape)
        offset += p.numel()
    return out


# ---------------------------------------------------------------- batched population actor


class PopulationActor:
    """N actors with different weights evaluated in one call, one control step at a time.

    Built from a template ``Actor`` (for the layout) and a ``(N, D)`` matrix of flat parameter
    vectors, moved in one transfer to ``device`` (default: the template's device), where the
    weights, the LSTM state and the outputs live; ``__call__`` wants ``obs`` on that device. FC layers use ``torch.baddbmm`` on stacked weights; the LSTM is a hand-written batched
    cell with PyTorch's gate order (i, f, g, o), so it equals ``nn.LSTM`` member by member.
    """

    def __init__(self, template: Actor, flat_params: torch.Tensor, device: torch.device | str | None = None) -> None:
        self.device = torch.device(device) if device is not None else next(template.parameters()).device
        flat_params = torch.as_tensor(flat_params, dtype=torch.float32, device=self.device)
        n_params = sum(p.numel() for p in template.parameters())
        if flat_params.ndim != 2 or flat_params.shape[1] != n_params:
            raise ValueError(f"flat_params must have shape (N, {n_params}), got {tuple(flat_params.shape)}")
        self.n = flat_params.shape[0]
        self.recurrent = template.recurrent
        self.hidden_layers = template.network != "linear"
        self.lstm_hidden_size = template.lstm_hidden_size
        self.log_std_min, self.log_std_max = template.log_std_min, template.log_std_max
        sl = param_slices(template)

        def get(name):
            s, shape = sl[name]
            return flat_params[:, s].reshape(self.n, *shape)

        def linear(prefix):  # weight transposed to (N, in, out), bias (N, 1, out)
            return get(prefix + ".weight").transpose(1, 2).contiguous(), get(prefix + ".bias").unsqueeze(1)

        if self.hidden_layers:
            self.fc1, self.fc2 = linear("fc1"), linear("fc2")
        # both heads in one matmul: (N, feat, 2·act)
        wm, bm = linear("mean_head")
        ws, bs = linear("log_std_head")
        self.heads = torch.cat([wm, ws], dim=2).contiguous(), torch.cat([bm, bs], dim=2)
        self.act_dim = wm.shape[2]
        if self.recurrent:
            w = torch.cat([get("lstm.weight_ih_l0"), get("lstm.weight_hh_l0")], dim=2)  # (N, 4Hl, in+Hl)
            self.lstm_w = w.transpose(1, 2).contiguous()
            self.lstm_b = (get("lstm.bias_ih_l0") + get("lstm.bias_hh_l0")).unsqueeze(1)

    def initial_state(self):
        """Zero LSTM state (h, c), each (N, 1, Hl); None for the mlp network."""
        if not self.recurrent:
            return None
        z = torch.zeros(self.n, 1, self.lstm_hidden_size, device=self.device)
        return z, z.clone()

    @torch.no_grad()
    def __call__(self, obs: torch.Tensor, state=None, log_std: bool = True):
        """obs (N, obs_dim) → mean (N, act_dim), log_std (N, act_dim; None with ``log_std=False``, for a
        population that only acts tanh(mean): the same mean, without the head's bounding), new state."""
        x = obs.unsqueeze(1)
        if self.hidden_layers:
            x = torch.relu(torch.baddbmm(self.fc1[1], x, self.fc1[0]))
            x = torch.relu(torch.baddbmm(self.fc2[1], x, self.fc2[0]))
        if self.recurrent:
            h, c = state
            gates = torch.baddbmm(self.lstm_b, torch.cat([x, h], dim=2), self.lstm_w)
            i, f, g, o = gates.chunk(4, dim=2)
            c = torch.sigmoid(f) * c + torch.sigmoid(i) * torch.tanh(g)
            h = torch.sigmoid(o) * torch.tanh(c)
            x, state = h, (h, c)
        out = torch.baddbmm(self.heads[1], x, self.heads[0]).squeeze(1)
        mean, raw = out[:, : self.act_dim], out[:, self.act_dim :]
        return mean, bound_log_std(raw, self.log_std_min, self.log_std_max) if log_std else None, state

    def reset_members(self, state, ids: torch.Tensor):
        """Zero the LSTM state of the members ``ids`` (new episodes); returns the state."""
        if state is not None and len(ids):
            state[0][ids] = 0.0
            state[1][ids] = 0.0
        return state
