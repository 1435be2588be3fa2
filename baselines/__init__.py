"""Classical baselines: the paper's automatic control system as a policy."""
