"""The ES–SAC agent (layer: uses sim/): networks, SAC, ES, replay, trainer, checkpoints, policy loader."""
