"""armswing: a runnable reproduction of "Human-like arm swing strategies in ES-SAC humanoid gait".

Importing the package registers the Gymnasium environment ``armswing/Walker-v0``.
"""

from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

ENV_ID = "armswing/Walker-v0"

if ENV_ID not in registry:
    register(
        id=ENV_ID,
        entry_point="armswing.sim.env:WalkerEnv",
        # 60 s at the 0.025 s control step (MATLAB's humanoid example, Tf = 60 s); see DEVIATIONS.md.
        max_episode_steps=2400,
    )
