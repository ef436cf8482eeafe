"""Shared fixtures: the repository and the release CLI binary built in it."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Sequence

import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_path() -> Path:
    if os.environ.get("CASKDROP_CLI"):
        return Path(os.environ["CASKDROP_CLI"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "caskdrop"


@pytest.fixture(scope="session")
def cli():
    """Run the release CLI (``cargo build --release -p caskdrop-cli``, or $CASKDROP_CLI):
    ``cli(*args, ok=(0, 1))`` returns the CompletedProcess (text)."""
    exe = _cli_path()
    if not exe.is_file():
        msg = (
            f"the CLI binary {exe} is missing: build it with `cargo build --release -p "
            "caskdrop-cli` (or set CASKDROP_CLI)"
        )
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)

    def run(*args: str, ok: Sequence[int] = (0, 1)) -> subprocess.CompletedProcess:
        p = subprocess.run(
            [str(exe), *map(str, args)], capture_output=True, text=True, timeout=600
        )
        assert p.returncode in ok, f"caskdrop {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return p

    return run
