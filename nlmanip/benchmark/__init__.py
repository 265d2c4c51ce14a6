"""`nlmanip bench` without the command line: stage timings and the planner comparison.

    >>> from nlmanip.benchmark import BenchOptions, run_bench
    >>> report = run_bench(BenchOptions(layouts=2, stages=("language",)))  # doctest: +SKIP
    >>> report.to_json()["medians"]["language_ms"]  # doctest: +SKIP

Nothing here asserts on time: the numbers are measurements, reported as they come out.
"""
