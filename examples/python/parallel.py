"""Diagnose many structures at once with a process pool (docs/python.md).

Each job is one structure: its healthy tests and its current tests, here the example sets of
fixtures/examples standing for three structures. Each worker process builds the baseline and
diagnoses on its own, with one thread (fdi already runs each call in parallel over the tests;
with one job per core, the jobs are the parallelism), and sends back plain data.

    python examples/python/parallel.py [WORKERS]
"""

import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, Dict, Tuple

EXAMPLES = Path(__file__).resolve().parents[2] / "fixtures" / "examples"


def one_thread() -> None:
    # Read when fdi first runs in the process, so it must be set before.
    os.environ["RAYON_NUM_THREADS"] = "1"


def diagnose(job: Tuple[str, Path, Path]) -> Tuple[str, Dict[str, Any]]:
    """Builds the baseline of one structure and diagnoses its current tests; returns the
    JSON report as a dict (fdi's objects stay in the worker)."""
    import fdi

    name, healthy, current = job
    baseline = fdi.Baseline.from_tests(healthy)
    return name, baseline.diagnose(current).to_dict()


def main(workers: int) -> Dict[str, Dict[str, Any]]:
    jobs = [
        (name, EXAMPLES / "healthy", EXAMPLES / name)
        for name in ["structural", "sensor-2-damaged", "actuator-2-dead"]
    ]
    # Fresh processes: a forked one would inherit a parent's fdi thread pool without its threads.
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=spawn, initializer=one_thread) as pool:
        return dict(pool.map(diagnose, jobs))


if __name__ == "__main__":
    reports = main(int(sys.argv[1]) if len(sys.argv) > 1 else os.cpu_count() or 1)
    for name, report in reports.items():
        d = report["diagnosis"]
        print(f"{name}: {d['class']} sensor={d['sensor']} actuator={d['actuator']}")
