"""What the tests share: the repository, the `contact` binary, sample CSV."""

from __future__ import annotations

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import contact_estimation as ce

ROOT = pathlib.Path(__file__).resolve().parents[3]
TASKS = ROOT / "data" / "tasks"
BLOCK_CORNER = TASKS / "block-corner.toml"


@pytest.fixture(scope="session")
def contact_bin() -> pathlib.Path:
    """The `contact` binary: $CONTACT_BIN (as .ci/run sets it), else built
    here with cargo (debug profile, in the workspace's target folder)."""
    given = os.environ.get("CONTACT_BIN")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"CONTACT_BIN={given} is not a file"
        return path
    subprocess.run(
        ["cargo", "build", "--quiet", "-p", "contact-cli"], cwd=ROOT, check=True
    )
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    return target / "debug" / "contact"


def run(contact_bin, *args, check=True) -> subprocess.CompletedProcess:
    """Run `contact ARGS` in the repository root; its output as text."""
    return subprocess.run(
        [str(contact_bin), *map(str, args)],
        cwd=ROOT,
        check=check,
        capture_output=True,
        text=True,
    )


def read_samples(path) -> dict[str, list[str]]:
    """A sample CSV as columns of text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [r[i] for r in body] for i, name in enumerate(header)}


def sensed(cols) -> np.ndarray:
    """The (n, 6) float64 sensed columns, parsed exactly (Python's float)."""
    return np.array(
        [[float(v) for v in cols[f]] for f in ce.FIELDS], dtype=np.float64
    ).T.copy()


def states(cols) -> np.ndarray:
    return np.array([int(v) for v in cols["state"]], dtype=np.int64)


def read_estimates(text: str, task) -> dict[str, np.ndarray]:
    """`contact estimate`'s output as arrays: decision (UNDECIDED where
    empty), candidate and config sets as (n, n_states) bool, errors."""
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == ["row", "state", "candidates", "config_candidates", "error"]
    body = rows[1:]
    n, k = len(body), task.n_states

    def sets(col):
        m = np.zeros((n, k), dtype=bool)
        for i, r in enumerate(body):
            for s in filter(None, r[col].split("|")):
                m[i, task.state_index(int(s))] = True
        return m

    return {
        "decision": np.array(
            [int(r[1]) if r[1] else ce.UNDECIDED for r in body], dtype=np.int64
        ),
        "candidates": sets(2),
        "config": sets(3),
        "error": [r[4] for r in body],
    }


@pytest.fixture(scope="session")
def task() -> ce.Task:
    return ce.Task.from_file(BLOCK_CORNER)


@pytest.fixture(scope="session")
def cli_sets(contact_bin, tmp_path_factory):
    """Training (40 per state, seed 11) and test (30 per state, seed 12)
    CSV files of block-corner written by `contact simulate --truth`."""
    d = tmp_path_factory.mktemp("cli")
    paths = {}
    for name, per_state, seed in (("train", 40, 11), ("val", 10, 13), ("test", 30, 12)):
        p = d / f"{name}.csv"
        run(
            contact_bin,
            "simulate", "--task", BLOCK_CORNER, "--per-state", per_state,
            "--seed", seed, "--out", p, "--truth",
        )
        paths[name] = p
    return paths
