"""Benchmarks: declarative suites, isolated and resumable runs, cross-checked reports.

``suite`` reads a YAML grid of generated instances, ``experiment`` runs every
(planner, encoding, instance) once and appends each result to ``runs.jsonl``,
``analysis`` scores and cross-checks them, ``report`` and ``plots`` write the report,
``executors`` runs locally or on Dask; ``episodes`` is the Monte Carlo evaluation of the
executive (``tamp evaluate``). The commands are in ``tamp.cli``.
"""
