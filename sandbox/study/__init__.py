"""Studies on the side impact and the spring program: the report's Table III-3, sweeps,
Monte Carlo and calibration."""
