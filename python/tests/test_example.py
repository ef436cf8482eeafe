"""examples/python/plot_envelope.py runs and writes its PNG (a coarse sweep, to stay quick)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO


def test_plot_envelope_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "envelope.png"
    p = subprocess.run(
        [sys.executable, str(REPO / "examples" / "python" / "plot_envelope.py"), "--step", "30",
         "--out", str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stderr
    assert "drops in" in p.stdout and ("PASS" in p.stdout or "FAIL" in p.stdout)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
