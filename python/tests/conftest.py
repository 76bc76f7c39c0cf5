"""The pytest suite of the Python module (issue 16), run by meson test as one
program.  Each test's outcome is also printed as a TAP line ("ok N - name",
"not ok N - name", "ok N - name # SKIP reason") so that scripts/count_tests.py
counts the individual tests in the quick start's final line."""
import os
import subprocess

import pytest

ROOT = os.environ.get("SWINGOPT_SOURCE_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("SWINGOPT_EXE", os.path.join(ROOT, "build", "src", "cli", "swingopt"))
TRIAL = os.path.join(ROOT, "data", "opensim-gait10dof")

_count = [0]
_reporter = []


def pytest_configure(config):
    _reporter.append(config)


def pytest_runtest_logreport(report):
    # one line per test: its call, or the setup/teardown that failed or skipped it
    if not (report.when == "call" or (report.when == "setup" and not report.passed)
            or (report.when == "teardown" and report.failed)):
        return
    _count[0] += 1
    name = report.nodeid.split("::", 1)[-1]
    if report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else "skipped"
        line = "ok %d - %s # SKIP %s" % (_count[0], name, reason)
    elif report.passed:
        line = "ok %d - %s" % (_count[0], name)
    else:
        line = "not ok %d - %s" % (_count[0], name)
    _reporter[0].pluginmanager.get_plugin("terminalreporter").write("\n" + line + "\n")


def cli(*args, cwd=None):
    """Run the command line; returns (exit status, stdout, stderr)."""
    p = subprocess.run([EXE] + [str(a) for a in args], cwd=cwd, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="session")
def leg():
    import swingopt
    return swingopt.load_model()


@pytest.fixture(scope="session")
def swing(leg):
    import swingopt
    return swingopt.read_motion(leg)
