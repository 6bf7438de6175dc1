"""The examples of examples/python print what the command line prints."""

import subprocess
import sys

from conftest import EXAMPLES, FAULTY_SETS, REPO

SCRIPTS = REPO / "examples" / "python"


def run_example(*args):
    done = subprocess.run(
        [sys.executable, str(SCRIPTS / "diagnose.py"), *args],
        capture_output=True, text=True, check=True,
    )
    return done.stdout


def test_the_example_prints_the_clis_diagnoses(cli, cli_baseline):
    lines = run_example().splitlines()
    expected = []
    for name in FAULTY_SETS:
        out = cli("diagnose", "--baseline", cli_baseline, "--current", EXAMPLES / name, "--quiet")
        expected.append(f"{name}: {out.stdout.splitlines()[0]}")
    assert lines == expected


def test_the_full_example_prints_the_clis_reports(cli, cli_baseline):
    blocks = run_example("--full").split("== ")[1:]
    assert len(blocks) == len(FAULTY_SETS)
    for name, block in zip(FAULTY_SETS, blocks):
        header, report = block.split("\n", 1)
        assert header == name
        out = cli("diagnose", "--baseline", cli_baseline, "--current", EXAMPLES / name, "--quiet")
        assert report == out.stdout


def test_a_process_pool_gives_the_serial_reports():
    import fdi

    # The workers import the example's module again: its folder stays on the path meanwhile.
    sys.path.insert(0, str(SCRIPTS))
    try:
        import parallel

        reports = parallel.main(workers=2)
    finally:
        sys.path.remove(str(SCRIPTS))
    assert list(reports) == FAULTY_SETS
    baseline = fdi.Baseline.from_tests(EXAMPLES / "healthy")
    for name in FAULTY_SETS:
        assert reports[name] == baseline.diagnose(EXAMPLES / name).to_dict()
