"""Diagnose the example data of fixtures/examples from Python, as the README's walk-through
does with the command line: a baseline from the five healthy tests, then each faulty set.

    python examples/python/diagnose.py          # one line per set
    python examples/python/diagnose.py --full   # each set's whole report, as `fdi diagnose`
                                                # prints it

It prints the diagnoses `fdi diagnose` gives:

    structural: diagnosis: structural
    sensor-2-damaged: diagnosis: sensor (sensor 2): damaged (gain 0.20)
    actuator-2-dead: diagnosis: actuator: actuator 2 dead (response 0.4 % of healthy)
"""

import sys
from pathlib import Path

import fdi

EXAMPLES = Path(__file__).resolve().parents[2] / "fixtures" / "examples"
SETS = ["structural", "sensor-2-damaged", "actuator-2-dead"]


def main(full: bool) -> None:
    # The same baseline as `fdi baseline --healthy fixtures/examples/healthy`.
    baseline = fdi.Baseline.from_tests(EXAMPLES / "healthy")
    for name in SETS:
        result = baseline.diagnose(EXAMPLES / name)
        if full:
            print(f"== {name}")
            print(result, end="")
        else:
            print(f"{name}: diagnosis: {result.diagnosis}")


if __name__ == "__main__":
    main(full="--full" in sys.argv[1:])
