"""A tiny training config for the lever tests: the real walker, 4 ES members, a few short generations."""

from armswing.config import validate_config


def tiny_config(train: dict, generations: int = 4, max_episode_steps: int = 10) -> dict:
    """The default config with tiny networks, replay and population, and ``train`` merged into its
    ``train`` section (``generations`` and ``max_episode_steps`` unless ``train`` names them)."""
    return validate_config({
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32,
                  "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": generations, "max_episode_steps": max_episode_steps, **train},
    })
