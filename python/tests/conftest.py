# Shared fixtures of the stiffrt Python tests. ctest sets PYTHONPATH to the
# built module, STIFFRT_ANALYZE to the CLI and STIFFRT_SOURCE_DIR to the tree.
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("STIFFRT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CONFIG_DIR = SOURCE_DIR / "config"


@pytest.fixture(scope="session")
def analyze():
    """Runs stiffrt-analyze and returns (returncode, stdout, stderr)."""
    exe = os.environ.get("STIFFRT_ANALYZE")
    if not exe:
        pytest.skip("STIFFRT_ANALYZE is not set (run through ctest)")

    def run(*args):
        p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def analyze_json(analyze):
    def run(*args):
        rc, out, err = analyze(*args, "--json")
        assert rc == 0, err
        return json.loads(out)

    return run
