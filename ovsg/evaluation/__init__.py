"""Benchmarks behind ``ovsg eval``: one module per benchmark, each with ``add_arguments`` and ``run``."""
