"""Analysis: signal tools (spectra, RMS) that import nothing of the simulator."""
