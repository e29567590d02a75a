"""The package is typed (issue 32): the extension's stubs (``flotilla/_flotilla.pyi``) match
the built module (``stubtest``), and the package and the Python examples pass
``mypy --strict``."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _mypy(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True
    )


def test_the_stubs_match_the_built_extension():
    r = _mypy("mypy.stubtest", "flotilla._flotilla")
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_package_and_the_examples_pass_mypy_strict():
    r = _mypy("mypy", "--strict", "flotilla", os.path.join("..", "examples", "python"))
    assert r.returncode == 0, r.stdout + r.stderr
