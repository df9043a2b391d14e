"""Evaluation rollouts, gait metrics and statistics (layer: uses sim/ and agent/policy.py only)."""
