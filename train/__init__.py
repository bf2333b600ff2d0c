"""Training entry points, run as ``python train/<task>.py`` or ``python -m train.<task>``; never installed."""
