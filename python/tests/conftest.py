# Shared fixtures of the dqmotion Python tests: the data folders and the CLI (set by CTest:
# DQM_CLI, DQM_DATA_DIR, DQM_SHARED_DIR; else found from this file's place in the repo).
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("DQM_DATA_DIR") or REPO / "data")
SHARED = pathlib.Path(os.environ.get("DQM_SHARED_DIR") or REPO)
TABLES = SHARED / "data" / "paper_tables"
if not TABLES.is_dir():
    TABLES = DATA / "paper_tables"
ARM_RAISE = DATA / "landmarks" / "arm_raise.jsonl"
VTEST = pathlib.Path("/usr/share/doc/opencv-doc/examples/data/vtest.avi")


@pytest.fixture
def cli():
    """Runs the dqmotion CLI: cli(args...) -> CompletedProcess; skips when it is not built."""
    exe = os.environ.get("DQM_CLI", "")
    if not exe or not os.path.exists(exe):
        pytest.skip("the dqmotion CLI is not built (DQM_CLI)")

    def run(*args, check=True):
        env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0:abort_on_error=1")
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, env=env)
        if check and p.returncode != 0:
            raise AssertionError(f"dqmotion {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


def same_poses(a, b):
    """Largest coordinate difference between pose rows a and b (N, 8) taken up to sign."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    s = np.sign(np.sum(a * b, axis=-1, keepdims=True))
    s[s == 0] = 1
    return float(np.max(np.abs(a - s * b))) if a.size else 0.0
