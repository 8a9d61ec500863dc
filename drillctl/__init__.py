"""drillctl: adaptive LQR vs LQG control of stick-slip in a drill string (Wasilewski et al. 2019)."""
__version__ = "0.1.0"
