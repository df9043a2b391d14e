"""``armswing train``: the ES–SAC generation loop (§3.1–3.2, §4), resumable and seeded.

One generation (``agent.algorithm: es_sac``, ``es.update_scheme: injection``, ``es.population_update:
antithetic``, the defaults):
1. The population is θ_c plus N−1 mirrored perturbations θ_c ± ε_i (Eq 3.1), all acting deterministically
   with their mean actions; under ``injection`` member 0 is the SAC actor, refined from the last θ_c
   (deterministic too with ``es.sac_member_deterministic``, the default, D-walk-26; sampled otherwise).
2. All N members play ``es.evaluations_per_individual`` episodes each, in lockstep through one
   ``BatchWalker`` (one batched actor call per control step), under the generation's pushes and dynamics
   draws (``armswing.agent.perturb``); every transition enters the replay.
3. ES step: fitness = mean episode return (Table 3's reward) less ``train.phase_penalty`` (D-walk-33, off by
   default); the antithetic finite-difference step over the ``es.top_directions`` best pairs gives the new
   θ_c, which the SAC actor replaces only by beating every member (``injection``, D-agent-9). Under
   ``update_scheme: matlab`` the elites' weighted mix becomes θ_c and is written into the SAC actor (§3.2).
4. SAC phase: ``es.train_epochs`` mini-batches, each used for ``agent.epochs_per_update`` gradient steps
   (Table 4's "2 epochs per update"): 10 × 2 = 20 gradient steps per generation at the defaults. They refine
   the SAC actor after the ES step (§3.2: "refine the actor parameters after the ES step").

The learning curve logs the population's Table 3 returns (``pop_return_*``, ``sac_return``) and, apart,
the fitness ES ranks (``pop_fitness_mean``); the walk probe reads the best Table 3 return.

``agent.algorithm: sac``: N stochastic copies of the SAC actor per generation (same episodes and
env steps as the population), SAC phase, no ES step. ``es``: member 0 = θ_c deterministic, no
gradient updates (the critics stay untrained; q0, α and losses are NaN).

Observation normalisation (``running``): mean/variance over every observation collected so far
(warm start included), frozen for a whole generation (rollouts and updates) and refreshed at the
start of the next; stored with the policy. A shared-legs continuation (``parent``, D-walk-33) starts them
from its parent's (``armswing.agent.shared_legs``).

Device (``train.device``): ``armswing.agent.device``.

The returned policy: ``armswing.agent.selection``; the run with restarts, provenance and the CLI:
``armswing.agent.run``.
"""

from __future__ import annotations

import copy
import logging
import time

import numpy as np
import torch

from armswing import gait
from armswing.agent import es, perturb, selection, shared_legs
from armswing.agent.device import resolve_device, to_cpu
from armswing.agent.networks import (
    Actor,
    PopulationActor,
    TwinCritic,
    get_flat_params,
    set_flat_params,
)
from armswing.agent.policy import Policy, normalize_obs
from armswing.agent.population import EnvFactory, Rollout, reset_env, rollout
from armswing.agent.replay import ReplayBuffer
from armswing.agent.sac import SACLearner, reseed_from_state
from armswing.agent.schedules import arm_guide_factor_at, arm_reward_scale_at, episode_cap_at
from armswing.config import arm_phase_guide_gain, checkpoint_settings, phase_penalty, probe_min_arm_phase_corr
from armswing.modes import MODE_NAMES, arm_mode, mode_phase_correlation

MODES = MODE_NAMES
ALGORITHMS = ("es_sac", "sac", "es")
UPDATE_SCHEMES = ("matlab", "injection")
CURVE_COLUMNS = (
    "generation", "env_steps", "wall_s", "pop_return_mean", "pop_return_max", "elite_return_mean",
    "sac_return", "q0", "alpha", "critic_loss", "actor_loss", "sigma", "mean_episode_steps",
    "probe_vy_mps", "probe_distance_m", "probe_walks", "sac_injected", "pop_fitness_mean",
)
STREAMS = ("torch_init", "env", "es_noise", "replay", "rollout_torch", "learner_torch", "perturb")

log = logging.getLogger("armswing.train")

def _seed_int(seq: np.random.SeedSequence) -> int:
    return int(seq.generate_state(1, np.uint64)[0] % (2**63 - 1))


class Trainer:
    """State of one training run (mode × seed); ``run_generation`` advances it by one generation."""

    def __init__(self, config: dict, mode: str, seed: int, env_factory: EnvFactory, parent: dict | None = None) -> None:
        arm_mode(mode)  # ValueError naming the allowed modes
        agent, es_cfg, train = config["agent"], config["es"], config["train"]
        if agent["algorithm"] not in ALGORITHMS:
            raise ValueError(f"agent.algorithm must be one of {ALGORITHMS}, got {agent['algorithm']!r}")
        if es_cfg["update_scheme"] not in UPDATE_SCHEMES:
            raise ValueError(f"es.update_scheme must be one of {UPDATE_SCHEMES}, got {es_cfg['update_scheme']!r}")
        if es_cfg["population_update"] not in es.POPULATION_UPDATES:
            raise ValueError(f"es.population_update must be one of {es.POPULATION_UPDATES}, "
                             f"got {es_cfg['population_update']!r}")
        self.config, self.mode, self.seed = config, mode, int(seed)
        self.agent_cfg, self.es_cfg, self.train_cfg = agent, es_cfg, train
        self.algorithm = agent["algorithm"]
        # injection: θ_c is a vector of its own, the SAC actor only a candidate member (es_sac only)
        self.injection = es_cfg["update_scheme"] == "injection" and self.algorithm == "es_sac"
        self.n_members = es_cfg["population_size"]
        self.evals = es_cfg["evaluations_per_individual"]
        self.max_steps = train["max_episode_steps"]
        self.episode_steps = self.max_steps  # this generation's cap (train.late_episode_steps, D-walk-21)
        self.generations = train["generations"]
        self.device = resolve_device(train["device"])

        streams = dict(zip(STREAMS, np.random.SeedSequence(self.seed).spawn(len(STREAMS)), strict=True))
        self.env_rng = np.random.default_rng(streams["env"])
        self.es_rng = np.random.default_rng(streams["es_noise"])
        self.replay_rng = np.random.default_rng(streams["replay"])
        self.perturb_rng = np.random.default_rng(streams["perturb"])  # pushes (armswing.agent.perturb)
        self.rollout_gen = torch.Generator(device=self.device).manual_seed(_seed_int(streams["rollout_torch"]))
        learner_gen = torch.Generator(device=self.device).manual_seed(_seed_int(streams["learner_torch"]))

        self.env_factory = env_factory
        self.env = env_factory(self.n_members * self.evals, _seed_int(streams["env"]))
        obs0 = reset_env(self.env, 0)
        self.obs_dim = obs0.shape[1]
        self.act_dim = int(self.env.act_dim)

        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(_seed_int(streams["torch_init"]))
            self.actor = self.new_actor()
            critic = TwinCritic(self.obs_dim, self.act_dim, agent["hidden_size"], agent["lstm_hidden_size"],
                                agent["network"])
        self.scale = es.parameter_scale([p.detach().numpy() for p in self.actor.parameters()],
                                        es_cfg["sigma_scale"])
        # Shrink the mean head after the ES noise scale is fixed (so ES still explores the head at the
        # default init's scale): the initial mean action is then ~0, i.e. hold the set-point centre.
        with torch.no_grad():
            self.actor.mean_head.weight.mul_(agent["actor_output_init_scale"])
            self.actor.mean_head.bias.mul_(agent["actor_output_init_scale"])
        # the shoulders' action dims (none in fixed mode): the arm-phase guide acts on them
        self.arm_dims = [j for j, name in enumerate(getattr(self.env, "joint_names", [])) if name.endswith("shoulder")]
        # shared legs (D-walk-33): the continuation's start from its fixed parent, written into the actor
        self.fresh_dims = np.zeros(0, np.int64)  # observation entries the parent lacks: reseated from data
        prior = None
        if parent is not None:
            names = list(self.env.observation_names)
            omap = shared_legs.observation_map(names, shared_legs.parent_observation_names(parent))
            samples = train["shared_legs"]["obs_prior_samples"]
            mean, m2 = shared_legs.prior_stats(parent, omap, samples)
            shared_legs.init_from_parent(self.actor, parent, mode, list(self.env.joint_names), names,
                                         train["shared_legs"]["arm_gain"], mean, m2 / samples)
            self.fresh_dims = np.flatnonzero(omap < 0)
            prior = (samples, mean, m2)
        self._fresh_moments = np.zeros((3, self.fresh_dims.size))  # count, sum, sum of squares
        # θ_c under injection (``es_centre``); the other schemes read θ_c from the SAC actor
        self.centre = get_flat_params(self.actor).numpy().copy()
        self.actor.to(self.device)  # initialised on the CPU: the same weights on every device
        critic.to(self.device)
        self.learner = None
        if self.algorithm != "es":
            self.learner = SACLearner(
                self.actor, critic, gamma=agent["gamma"], polyak_tau=agent["polyak_tau"],
                actor_lr=agent["actor_lr"], critic_lr=agent["critic_lr"], alpha_lr=agent["alpha_lr"],
                grad_clip_norm=agent["grad_clip_norm"], weight_decay=agent["weight_decay"],
                initial_alpha=agent["initial_alpha"],
                target_entropy=agent["target_entropy_per_action"] * self.act_dim, generator=learner_gen,
            )
        # es needs no transitions, only observation statistics
        capacity = (agent["replay_size"] if self.learner is not None
                    else max(self.max_steps, train["late_episode_steps"]))
        self.replay = ReplayBuffer(capacity, self.obs_dim, self.act_dim)
        if prior is not None:
            self.replay.stats_count, self.replay.stats_mean, self.replay.stats_m2 = prior
        #: θ_c as the run started (under shared legs the written law): the returned policy's distance from it
        self.initial_centre = self.centre.copy()
        self.recurrent = agent["network"] == "lstm"
        self.seq_len = agent["sequence_length"] if self.recurrent else 1
        self.burn_in = agent["burn_in"] if self.recurrent else 0
        self.next_generation = 0
        self.env_steps = 0
        self.wall_s = 0.0
        self.curve: list[dict] = []
        self.hall_of_fame: list[dict] = []
        self.probe_archive: list[dict] = []  # walk-probed members: extra candidates for select.method walk
        self.warm_started = False
        self.time_to_walk: dict | None = None  # first generation whose walk probe met the flat criterion
        self.centre_history: list[dict] = []  # θ_c at every checkpoint (armswing.agent.run.snapshot_centre)
        self.segments: list[dict] = []  # the machines and code that trained the run (checkpoint.note_segment)

    def new_actor(self) -> Actor:
        """A fresh actor on the CPU (the trainer moves its own SAC actor to ``train.device``)."""
        a = self.agent_cfg
        return Actor(self.obs_dim, self.act_dim, a["hidden_size"], a["lstm_hidden_size"], a["network"],
                     a["log_std_min"], a["log_std_max"])

    # ------------------------------------------------------------------ pieces
    def obs_stats(self) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The frozen normalisation for the coming generation (None, None when disabled)."""
        if self.agent_cfg["obs_normalization"] == "none":
            return None, None
        return self.replay.obs_mean, self.replay.obs_var

    def _store(self, roll: Rollout) -> None:
        for j in range(roll.lengths.size):
            ep = roll.episode(j)
            if self.fresh_dims.size and self.next_generation == 0:  # the data the fresh entries start from
                x = np.asarray(ep[0], np.float64)[:, self.fresh_dims]
                self._fresh_moments += np.stack([np.full(x.shape[1], x.shape[0]), x.sum(0), (x * x).sum(0)])
            if self.learner is not None:
                self.replay.add_episode(*ep)
            else:
                self.replay.update_obs_stats(ep[0])
        self.env_steps += int(roll.lengths.sum())

    def warm_start(self) -> None:
        """``agent.warm_start_steps`` uniform random-action steps into the replay (Table 4), rewarded
        as the first generation is (the arm-reward curriculum's generation-0 weights)."""
        self._apply_arm_reward_scale(self.next_generation)
        collected = 0
        while collected < self.agent_cfg["warm_start_steps"]:
            roll = rollout(self.env, int(self.env_rng.integers(2**31)), self.max_steps, self.act_dim, None,
                           None, None, random_rng=self.env_rng)
            self._store(roll)
            collected += int(roll.lengths.sum())
        self.warm_started = True
        self._reseat_fresh_stats()

    def _reseat_fresh_stats(self) -> None:
        """Under shared legs: the observation entries the parent lacks take the moments of the continuation's
        own data so far (the warm start, then generation 0 too), not the parent's prior (D-walk-33)."""
        if not self.fresh_dims.size or not self._fresh_moments[0].any():
            return
        n, total, squares = self._fresh_moments
        mean = total / n
        var = np.maximum(squares / n - mean * mean, 0.0)
        self.replay.stats_mean[self.fresh_dims] = mean
        self.replay.stats_m2[self.fresh_dims] = var * self.replay.stats_count

    def _batch(self, obs_mean, obs_var) -> dict[str, torch.Tensor]:
        """A replay mini-batch (sampled with numpy on the CPU) as tensors on ``train.device``."""
        b = self.replay.sample(self.agent_cfg["batch_size"], self.replay_rng, self.seq_len, self.burn_in)
        b["obs_seq"] = normalize_obs(b["obs_seq"], obs_mean, obs_var)
        return {k: torch.from_numpy(b[k]).to(self.device)
                for k in ("obs_seq", "actions", "rewards", "terminated", "mask")}

    def sac_phase(self, obs_mean, obs_var) -> list[dict]:
        """``es.train_epochs`` mini-batches × ``agent.epochs_per_update`` gradient steps each."""
        if self.learner is None or len(self.replay) < self.agent_cfg["batch_size"]:
            return []
        stats = []
        for _ in range(self.es_cfg["train_epochs"]):
            batch = self._batch(obs_mean, obs_var)
            for _ in range(self.agent_cfg["epochs_per_update"]):
                stats.append(self.learner.update(batch))
        return stats

    def sigma(self, generation: int) -> float:
        e = self.es_cfg
        return es.sigma_at(generation, self.generations, e["sigma_init"], e["sigma_final"], e["sigma_schedule"])

    def evaluate(self, params: np.ndarray, stochastic: np.ndarray, obs_mean, obs_var) -> tuple[Rollout, np.ndarray]:
        """Roll out every member (rows of ``params``) ``evaluations_per_individual`` times, under this
        generation's pushes and (``train.common_random_numbers``) shared start states; fitness (N,)."""
        rep, t = self.evals, self.train_cfg
        pop = PopulationActor(self.actor, torch.from_numpy(np.repeat(params, rep, axis=0)))
        reset_seed = int(self.env_rng.integers(2**31))
        pushes = perturb.draw_push_plan(self.perturb_rng, len(params), rep, self.episode_steps,
                                        self.config["env"]["control_dt_s"], t["push_interval_s"],
                                        t["push_max_impulse_ns"])
        dyn = perturb.draw_dynamics(self.perturb_rng, self.env.model.nbody, self.episode_steps, self.obs_dim,
                                    t["randomize_friction"], t["randomize_mass"], t["randomize_actuator_gain"],
                                    t["obs_noise_std"]) if hasattr(self.env, "set_dynamics") else None
        if dyn is not None:
            self.env.set_dynamics(dyn.friction_scale, dyn.mass_scale, dyn.gain_scale)
        noise = perturb.draw_noise_plan(self.perturb_rng, rep, self.episode_steps, self.config["env"]["control_dt_s"],
                                        t["process_noise_torso_n"], t["process_noise_foot_n"],
                                        t["touchdown_impulse_ns"]) if hasattr(self.env, "apply_forces") else None
        roll = rollout(self.env, reset_seed, self.episode_steps, self.act_dim, pop, obs_mean, obs_var,
                       np.repeat(stochastic, rep), self.rollout_gen, pushes=pushes,
                       shared_slots=rep if t["common_random_numbers"] else 0,
                       obs_noise=None if dyn is None else dyn.obs_noise, disturbances=noise)
        if dyn is not None:
            self.env.set_dynamics()  # the nominal model again
        return roll, roll.returns.reshape(-1, rep).mean(1)

    def phase_penalties(self, roll: Rollout) -> np.ndarray | None:
        """Each member's phase penalty (``train.phase_penalty``, D-walk-33), the mean over its episodes of
        weight × max(0, bar − c), c = :func:`armswing.modes.mode_phase_correlation` of its own rollout (an
        undefined c, e.g. an early fall or still shoulders, counts as −1); None when off or in fixed mode."""
        weight, bar = phase_penalty(self.train_cfg, self.mode)
        n_rows = roll.lengths.size
        if not weight or not self.arm_dims:
            return None
        joints = list(self.env.joint_names)
        names = list(self.env.observation_names)
        cols = [names.index(f"angle_{j}") for j in joints]
        pen = np.empty(n_rows)
        for j in range(n_rows):
            c = mode_phase_correlation(roll.obs[: roll.lengths[j], j][:, cols], joints, self.mode)
            pen[j] = shared_legs.phase_penalty_value(c, weight, bar)
        return pen.reshape(-1, self.evals).mean(1)

    # ------------------------------------------------------------------ one generation
    def arm_reward_scale(self, generation: int) -> float:
        """This generation's factor on the arm reward weights (always 1 in fixed mode: no arm terms)."""
        if not arm_mode(self.mode).shoulders_actuated:
            return 1.0
        t = self.train_cfg
        return arm_reward_scale_at(generation, t["arm_reward_warmup_generations"], t["arm_reward_ramp_generations"])

    def _apply_arm_reward_scale(self, generation: int) -> float:
        """Set this generation's arm reward weights (scale × Table 2's w_a1, w_a2) on the population's env."""
        scale = self.arm_reward_scale(generation)
        scale_arms = getattr(self.env, "scale_arm_reward", None)  # the test stub has no arm reward
        if scale_arms is not None:
            scale_arms(scale)
        return scale

    def arm_guide_gain(self, generation: int) -> float:
        """This generation's arm-phase guide gain (D-walk-22): this mode's ``train.arm_phase_guide_gain``
        × :func:`arm_guide_factor_at`; 0 in fixed mode and when the mode's gain is 0."""
        t = self.train_cfg
        gain = arm_phase_guide_gain(t, self.mode) if self.arm_dims else 0.0
        if not gain:
            return 0.0
        return gain * arm_guide_factor_at(generation, t["arm_reward_warmup_generations"],
                                          t["arm_phase_guide_fade_generations"])

    def _apply_arm_guide(self, generation: int) -> float:
        """Set this generation's arm-phase guide on the population's env (``BatchWalker.guide_arms``)."""
        gain = self.arm_guide_gain(generation)
        guide = getattr(self.env, "guide_arms", None)
        if guide is not None:
            guide(gain)
        return gain

    def candidate_policy(self, params: np.ndarray, obs_mean, obs_var) -> Policy:
        """A deterministic Policy of one parameter vector and its observation statistics (the walk
        probe's, select.method walk's); the global torch stream does not move."""
        with torch.random.fork_rng(devices=[]):  # a fresh actor's init must not move the global stream
            actor = self.new_actor()
        set_flat_params(actor, torch.from_numpy(params))
        return Policy(actor, obs_mean, obs_var, {"arm_mode": self.mode})

    def walk_probe(self, params: np.ndarray, obs_mean, obs_var) -> dict:
        """Issue 4's flat criterion on one parameter vector: a deterministic rollout of
        ``walk_check.flat_horizon_s`` on flat ground (the same rollout ``armswing walk-check`` does);
        with ``train.walk_probe_min_arm_phase_corr`` > 0 for this mode a walk counts only with both
        shoulders' phase correlation at that bar too (pilot P10)."""
        crit = self.config["walk_check"]
        policy = self.candidate_policy(params, obs_mean, obs_var)
        r, _ = gait.rollout_policy(policy, self.mode, 0, "flat", 0,
                              self.config["env"], crit["flat_horizon_s"],
                              contact_debounce_s=self.config["metrics"]["contact_debounce_s"])
        return {"probe_vy_mps": r.mean_vy_mps, "probe_distance_m": r.distance_m,
                "probe_walks": float(gait.flat_passes(r, crit, probe_min_arm_phase_corr(self.train_cfg, self.mode)))}

    def es_centre(self) -> np.ndarray:
        """θ_c: the SAC actor's parameters, except under ``update_scheme: injection`` (es_sac), where
        θ_c is kept apart and the SAC actor is a candidate that replaces it only by beating every member."""
        if self.injection:
            return self.centre.copy()
        return get_flat_params(self.actor).numpy()

    def budget_spent(self) -> bool:
        """True once ``train.max_env_steps`` (0 = no limit) environment steps have been collected."""
        cap = self.train_cfg["max_env_steps"]
        return bool(cap) and self.env_steps >= cap

    def episode_cap(self, generation: int) -> int:
        """Generation ``generation``'s training episode cap: ``train.late_episode_steps`` from
        ``train.late_episode_from_generation`` on, when set, else ``train.max_episode_steps``."""
        t = self.train_cfg
        return episode_cap_at(generation, self.max_steps, t["late_episode_steps"], t["late_episode_from_generation"])

    def _apply_episode_cap(self, generation: int) -> None:
        self.episode_steps = self.episode_cap(generation)
        self.env.max_episode_steps = self.episode_steps

    def run_generation(self) -> dict:
        g = self.next_generation
        t0 = time.perf_counter()
        self._apply_episode_cap(g)
        arm_scale = self._apply_arm_reward_scale(g)
        guided = self._apply_arm_guide(g)
        noise_scale = self.scale
        obs_mean, obs_var = self.obs_stats()
        n = self.n_members
        centre = self.es_centre()
        sigma = self.sigma(g) if self.algorithm != "sac" else float("nan")
        stochastic = np.zeros(n, bool)
        updates: list[dict] = []
        antithetic = self.es_cfg["population_update"] == "antithetic"
        injected = 0.0 if self.injection and antithetic else float("nan")  # weighted mixing has no gate

        if self.algorithm == "sac":
            params = np.repeat(centre[None], n, axis=0)
            stochastic[:] = True
        else:
            if antithetic:  # mirrored pairs around θ_c; member 0 stays θ_c (the SAC actor for es_sac)
                members, eps = es.sample_antithetic(centre, sigma, noise_scale, n - 1, self.es_rng)
            else:
                members = es.sample_population(centre, sigma, noise_scale, n - 1, self.es_rng)
            params = np.concatenate([centre[None], members])
            if self.algorithm == "es_sac":
                stochastic[0] = not self.es_cfg["sac_member_deterministic"]
                if self.injection:  # member 0: the SAC actor, refined from the last θ_c
                    params[0] = get_flat_params(self.actor).numpy()

        roll, returns = self.evaluate(params, stochastic, obs_mean, obs_var)
        penalty = self.phase_penalties(roll)
        fitness = returns if penalty is None else returns - penalty  # what ES ranks; returns: Table 3's
        self._store(roll)
        if g == 0:
            self._reseat_fresh_stats()

        elite_idx = es.elite_indices(fitness, self.es_cfg["elite_fraction"])
        if self.algorithm != "sac":
            if antithetic:  # ES step: a mirrored finite-difference step
                new_centre = es.antithetic_step(centre, eps, fitness[1:], noise_scale, self.es_cfg["step_size"],
                                                self.es_cfg["top_directions"])
                if self.injection and fitness[0] > fitness[1:].max():  # the SAC actor beat every ES member
                    new_centre = params[0].copy()
                    injected = 1.0
            else:  # ES step: the elites' weighted mix becomes θ_c
                new_centre = es.weighted_mixing(params, fitness, self.es_cfg["elite_fraction"],
                                                self.es_cfg["elite_weighting"])
            set_flat_params(self.actor, torch.from_numpy(new_centre))  # the SAC actor restarts from θ_c
            if self.injection:
                self.centre = np.asarray(new_centre, np.float32).copy()
        if self.algorithm in ("sac", "es_sac"):
            updates += self.sac_phase(obs_mean, obs_var)

        if arm_scale == 1.0 and not guided:  # reshaped or guided: not the paper's task
            selection.update_hall_of_fame(self.hall_of_fame, params, fitness, g, obs_mean, obs_var)
        sac_return = float("nan")
        if self.algorithm == "sac":
            sac_return = float(returns.mean())
        elif self.algorithm == "es_sac":
            sac_return = float(returns[0])
        q0 = float("nan")
        if self.learner is not None and updates:
            obs0 = roll.obs[0, :: self.evals][:1]  # member 0's first episode start
            q0 = self.learner.q0(torch.from_numpy(normalize_obs(obs0, obs_mean, obs_var)))

        def mean_of(key):
            return float(np.mean([u[key] for u in updates])) if updates else float("nan")

        probe = {"probe_vy_mps": float("nan"), "probe_distance_m": float("nan"), "probe_walks": float("nan")}
        every = self.train_cfg["walk_probe_every"]
        if every and (g + 1) % every == 0:  # the generation's best member by Table 3's return
            best = int(np.argmax(returns))
            probe = self.walk_probe(params[best], obs_mean, obs_var)
            if arm_scale == 1.0 and not guided:
                selection.update_probe_archive(self.probe_archive, self.config["select"]["probe_candidates"],
                                               params[best], fitness[best], g, best, probe, obs_mean, obs_var)
        self.wall_s += time.perf_counter() - t0
        if probe["probe_walks"] == 1.0 and self.time_to_walk is None:
            self.time_to_walk = {"generation": g, "wall_s": self.wall_s, "env_steps": self.env_steps,
                                 "vy_mps": probe["probe_vy_mps"]}
            log.info(f"walks: generation {g + 1}'s best member met the flat criterion after {self.wall_s:.0f} s "
                     f"({self.env_steps} env steps, V_y {probe['probe_vy_mps']:.2f} m/s)")
        row = {
            "generation": g, "env_steps": self.env_steps, "wall_s": self.wall_s,
            "pop_return_mean": float(returns.mean()), "pop_return_max": float(returns.max()),
            "elite_return_mean": float(returns[elite_idx].mean()), "sac_return": sac_return, "q0": q0,
            "alpha": self.learner.alpha if self.learner is not None else float("nan"),
            "critic_loss": mean_of("critic_loss"), "actor_loss": mean_of("actor_loss"), "sigma": sigma,
            "mean_episode_steps": float(roll.lengths.mean()), **probe,
            "sac_injected": injected, "pop_fitness_mean": float(fitness.mean()),
        }
        self.curve.append(row)
        self.next_generation = g + 1
        return row

    def selection_run(self) -> selection.Run:
        """What the returned policy's choice reads of this run (``armswing.agent.selection.Run``)."""
        obs_mean, obs_var = self.obs_stats()
        final = {"fitness": float("nan"), "generation": self.next_generation - 1, "member": -1,
                 "params": self.es_centre(), "obs_mean": obs_mean, "obs_var": obs_var}
        return selection.Run(
            config=self.config, mode=self.mode, obs_dim=self.obs_dim, act_dim=self.act_dim,
            n_members=self.n_members, max_steps=self.max_steps, hall_of_fame=self.hall_of_fame,
            probe_archive=self.probe_archive, final=final, new_actor=self.new_actor, template=self.actor,
            env_factory=self.env_factory, env_rng=self.env_rng, perturb_rng=self.perturb_rng)

    def select_returned_policy(self) -> tuple[Actor, dict]:
        """The returned policy (``armswing.agent.selection``); sets ``returned_obs_stats`` to its statistics."""
        actor, info, self.returned_obs_stats = selection.select_returned_policy(self.selection_run())
        return actor, info

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Everything the next generation depends on, every tensor on the CPU (``armswing.agent.checkpoint``
        writes it)."""
        return to_cpu({
            "config": self.config, "mode": self.mode, "seed": self.seed,
            "next_generation": self.next_generation, "env_steps": self.env_steps, "wall_s": self.wall_s,
            "curve": copy.deepcopy(self.curve), "hall_of_fame": copy.deepcopy(self.hall_of_fame),
            "probe_archive": copy.deepcopy(self.probe_archive),
            "warm_started": self.warm_started, "time_to_walk": copy.deepcopy(self.time_to_walk),
            "segments": copy.deepcopy(self.segments),
            "centre_history": copy.deepcopy(self.centre_history),
            "actor": self.actor.state_dict(),
            "learner": self.learner.state_dict() if self.learner is not None else None,
            "es": {"scale": self.scale.copy(), "centre": self.centre.copy()},
            "replay": self.replay.state_dict(),
            "rng": {
                "env": self.env_rng.bit_generator.state, "es_noise": self.es_rng.bit_generator.state,
                "replay": self.replay_rng.bit_generator.state, "perturb": self.perturb_rng.bit_generator.state,
                "rollout_torch": self.rollout_gen.get_state(),
                "rollout_torch_device": self.rollout_gen.device.type, "torch_global": torch.get_rng_state(),
            },
        })

    def load_state_dict(self, state: dict) -> None:
        """Resume from ``state``; its config must match the run's on :func:`armswing.config.checkpoint_settings`,
        its generations must not exceed ``train.generations``."""
        for key, mine, theirs in (("config", checkpoint_settings(self.config, self.mode),
                                   checkpoint_settings(state["config"], self.mode)),
                                  ("mode", self.mode, state["mode"]), ("seed", self.seed, state["seed"])):
            if theirs != mine:
                raise ValueError(f"the checkpoint was written with a different {key}; delete the checkpoint "
                                 "folder or pass another --checkpoint-dir")
        if state["next_generation"] > self.generations:
            raise ValueError(f"train.generations is {self.generations} but the checkpoint has already run "
                             f"{state['next_generation']} generations; a run can be extended, not shortened: raise "
                             "train.generations or pass another --checkpoint-dir")
        self.next_generation, self.env_steps, self.wall_s = state["next_generation"], state["env_steps"], state["wall_s"]
        self.curve, self.hall_of_fame = copy.deepcopy(state["curve"]), copy.deepcopy(state["hall_of_fame"])
        self.probe_archive = copy.deepcopy(state.get("probe_archive", []))
        self.warm_started = state["warm_started"]
        self.time_to_walk = copy.deepcopy(state.get("time_to_walk"))
        self.centre_history = copy.deepcopy(state.get("centre_history", []))
        self.segments = copy.deepcopy(state.get("segments", []))
        self.actor.load_state_dict(state["actor"])
        if self.learner is not None:
            self.learner.load_state_dict(state["learner"])
        self.scale = state["es"]["scale"].copy()
        self.centre = state["es"]["centre"].copy()
        self.replay.load_state_dict(state["replay"])
        rng = state["rng"]
        self.env_rng.bit_generator.state = rng["env"]
        self.es_rng.bit_generator.state = rng["es_noise"]
        self.replay_rng.bit_generator.state = rng["replay"]
        self.perturb_rng.bit_generator.state = rng["perturb"]
        saved_device = rng.get("rollout_torch_device", "cpu")
        if saved_device == self.rollout_gen.device.type:
            self.rollout_gen.set_state(rng["rollout_torch"])
        else:  # CPU and CUDA Generator states differ: continue on a stream derived from the saved one
            self.rollout_gen.manual_seed(reseed_from_state(rng["rollout_torch"]))
            log.warning(f"checkpoint written on {saved_device}, resuming on {self.device}: torch noise streams "
                        "re-seeded, so the run continues but not bit-identically to an uninterrupted one")
        torch.set_rng_state(rng["torch_global"])
