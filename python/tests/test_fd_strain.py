"""deck.fd()'s newer curve fields against `caskdrop fd --csv`: the strain measure the curve was
computed with (the deck's ``[crush] strain``), the lock-up onset and the lock-up stiffening
crush (the CSV states them in its notes, to the printed precision), for each strain measure."""

from __future__ import annotations

import re

import numpy as np
import pytest

import caskdrop
from conftest import REPO
from helpers import assert_printed, read_csv

START = REPO / "examples" / "histar100.toml"  # no [crush] table: the total strain
CALIBRATED = REPO / "examples" / "histar100-calibrated.toml"  # strain = "per-interface"


def local_deck(tmp_path):
    """The calibrated deck with the local strain measure (its text edited, nothing else)."""
    text = CALIBRATED.read_text()
    line = '\nstrain = "per-interface"\n'  # the [crush] table's line (the header quotes it too)
    assert text.count(line) == 1
    p = tmp_path / "local.toml"
    p.write_text(text.replace(line, '\nstrain = "local"\n'))
    return p


NOTE = re.compile(
    r"lock-up onset .* at total crush ([\d.]+) mm \(([\d.]+) of the available crush\); lock-up "
    r"carries (\d+) % of the force over the plateau force from total crush ([\d.]+) mm "
    r"\(([\d.]+) of it\); (.*)$"
)


@pytest.mark.parametrize("which, strain", [("start", "total"), ("calibrated", "per-interface"),
                                           ("local", "local")])
def test_fd_strain_and_lockup_match_the_cli_csv(cli, tmp_path, which, strain):
    path = {"start": START, "calibrated": CALIBRATED}.get(which) or local_deck(tmp_path)
    out = tmp_path / "fd.csv"
    cli("--units", "si", "fd", path, "--theta", 67.5, "--csv", out)
    notes = [l[2:] for l in out.read_text().splitlines() if l.startswith("# ")]
    m = next(NOTE.match(n) for n in notes if NOTE.match(n))
    t = caskdrop.load_deck(path).fd(67.5)
    a = t.attrs
    assert a["strain"] == strain
    assert a["strain_definition"] == m.group(6)
    assert_printed([1e3 * a["lockup_crush [m]"]], [m.group(1)], 1, "lock-up onset")
    assert_printed([a["lockup_crush / available [-]"]], [m.group(2)], 3, "onset / available")
    assert_printed([100 * a["stiffening_surcharge [-]"]], [m.group(3)], 0, "surcharge")
    assert_printed([1e3 * a["stiffening_crush [m]"]], [m.group(4)], 1, "stiffening crush")
    assert_printed([a["stiffening_crush / available [-]"]], [m.group(5)], 3, "stiffening / T")
    # lock-up first reaches the interface, then stiffens the force: onset <= stiffening <= T
    assert a["lockup_crush [m]"] <= a["stiffening_crush [m]"] <= a["available [m]"]
    # the curve's columns are the CSV's (the CSV has no zone forces: those are Python's own)
    c = read_csv(out)
    assert_printed(np.asarray(t["F [N]"]) / 1e3, c["F [kN]"], 1, "F")
    # the zone forces at the crushing interface add up to the force
    zones = [k for k in t.keys() if k.startswith("F_zone ")]
    assert [k.split()[1] for k in zones] == ["E", "K", "S"]
    total = np.sum([np.asarray(t[k]) for k in zones], axis=0)
    assert np.allclose(total, t["F [N]"], rtol=1e-12, atol=1e-6)


def test_the_strain_measures_differ_where_lockup_is_reached():
    """The three measures are three curves: on the starting deck at 67.5 deg the total strain
    reaches lock-up inside the available crush (0.65 of it, the deck's lock-up strain), where
    per-interface and local strains, smaller at each interface, reach it later or never."""
    text = START.read_text()
    onset = {}
    for s in ("total", "per-interface", "local"):
        d = caskdrop.load_deck(text + f'\n[crush]\nstrain = "{s}"\n', base_dir=REPO / "examples")
        a = d.fd(67.5).attrs
        assert a["strain"] == s
        onset[s] = a["lockup_crush / available [-]"]
    assert onset["total"] == pytest.approx(0.65, abs=1.0 / 400)  # within one crush increment
    assert onset["per-interface"] > onset["total"] and onset["local"] > onset["total"]
