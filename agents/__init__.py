"""Training and benchmarking of learned controllers."""
