"""deck.size() returns the numbers `caskdrop size` prints and the deck it writes, for the same
inputs; deck.strength_window() the table `caskdrop report` writes as strength_window.csv.

The sizing runs on the calibrated example at the cheapest configuration the options allow (the
sweep step 90 deg, sized on the end drop only, a small evaluation budget): a few seconds each
in a release build, where the default study takes about a minute. The CLI prints its tables in
the unit system asked for (SI here: MPa, mm) at its own precision, and Python's full-precision
numbers are compared with them as the CLI rounds them (helpers.assert_printed)."""

from __future__ import annotations

import re
import threading
import time

import numpy as np
import pytest

import caskdrop
from conftest import REPO
from helpers import assert_printed, read_csv

DECK = REPO / "examples" / "histar100-calibrated.toml"
# the cheapest study: 0 and 90 deg and the special angles, sized on the end drop only
CHEAP = ["--theta-step", 90, "--angles", 90]
CHEAP_KW = dict(theta_step=90.0, angles=[90.0])


@pytest.fixture(scope="module")
def deck():
    return caskdrop.load_deck(DECK)


def table_rows(stdout: str, title: str) -> list:
    """The rows of the CLI's printed table with this title, as lists of cells, cut at the
    columns its dashed rule marks; the notes under it (text running over the first column's
    width) end it."""
    lines = stdout.splitlines()
    i = next(k for k, l in enumerate(lines) if l.startswith(title))
    spans = [m.span() for m in re.finditer(r"-+", lines[i + 2])]
    rows = []
    for l in lines[i + 3:]:
        if not l.strip() or l[spans[0][1]:spans[0][1] + 1] not in ("", " "):
            break
        rows.append([l[a:].strip() if k + 1 == len(spans) else l[a:spans[k + 1][0]].strip()
                     for k, (a, b) in enumerate(spans)])
    return rows


def summary_counts(stdout: str):
    m = re.search(
        r"^SIZING: (\w+) \(.*?(\d+) working-set evaluations, (\d+) full-study envelopes, "
        r"(\d+) rounds\)",
        stdout,
        re.M,
    )
    assert m, stdout
    return m.group(1), int(m.group(2)), int(m.group(3)), int(m.group(4))


def untimed(text: str) -> str:
    """The printed sizing without its wall times (the SIZING line's parenthesis)."""
    return re.sub(r"^(SIZING: [A-Z ]+) \(.*\)$", r"\1", text.strip(), flags=re.M)


def check_strengths_and_envelope(r, stdout: str):
    """The strengths, envelope and sensitivity tables of the CLI against the result."""
    z = table_rows(stdout, "caskdrop size: zone crush strengths")
    assert [row[0] for row in z] == list(r.zones["zone"])
    mpa = lambda k: np.asarray(r.zones[k], dtype=float) / 1e6  # noqa: E731
    col = lambda rows, j: [row[j] for row in rows]  # noqa: E731
    assert_printed(mpa("deck [Pa]"), col(z, 1), 3, "deck strength")
    assert_printed(mpa("sized [Pa]"), col(z, 2), 3, "sized strength")
    assert_printed(r.zones["change [%]"], col(z, 3), 1, "change")
    assert_printed(mpa("lower bound [Pa]"), col(z, 4), 3, "lower bound")
    assert_printed(mpa("upper bound [Pa]"), col(z, 5), 3, "upper bound")
    # psi is the same strength in the other unit
    psi = 6894.757293168361
    assert np.allclose(r.zones["sized [psi]"] * psi, r.zones["sized [Pa]"], rtol=1e-12)
    e = table_rows(stdout, "caskdrop size: the envelope before and after")
    assert [row[0] for row in e] == ["deck", "sized"] == list(r.envelope["strengths"])
    env = r.envelope
    assert_printed(env["max peak g CG [g]"], col(e, 1), 2, "peak g")
    assert_printed(100 * np.asarray(env["g margin [-]"]), col(e, 2), 1, "g margin")
    assert_printed(env["max crush / available [-]"], col(e, 4), 3, "crush ratio")
    assert_printed(100 * np.asarray(env["crush margin [-]"]), col(e, 5), 1, "crush margin")
    assert_printed(1e3 * np.asarray(env["crush at it [m]"]), col(e, 6), 1, "crush")
    assert_printed(1e3 * np.asarray(env["available there [m]"]), col(e, 7), 1, "available")
    for j, k in [(9, "bottoming drops"), (10, "unfinished drops"), (11, "drops")]:
        assert [int(v) for v in col(e, j)] == list(env[k]), k
    assert col(e, 12) == list(env["design verdict"])
    s = table_rows(stdout, "caskdrop size: sensitivities at the answer")
    assert col(s, 0) == list(r.sensitivities["zone"])
    assert_printed(r.sensitivities["d peak g per +1% [g]"], col(s, 1), 3, "d peak g")
    assert_printed(r.sensitivities["d crush / available per +1% [-]"], col(s, 2), 4, "d crush")


def test_a_feasible_sizing_matches_the_cli_and_its_sized_deck(cli, tmp_path, deck):
    out = tmp_path / "sized.toml"
    p = cli("--units", "si", "size", DECK, *CHEAP, "--max-evaluations", 12, "--out", out)
    ks = [0.8, 1.0, 1.25]  # the window at three factors (11 by default)
    r = deck.size(max_evaluations=12, window=ks, **CHEAP_KW)
    verdict, evaluations, envelopes, rounds = summary_counts(p.stdout)
    assert p.returncode == 0 and verdict == "FEASIBLE"
    assert r.feasible and r.verdict == "FEASIBLE"
    assert (r.evaluations, r.full_envelopes, r.rounds) == (evaluations, envelopes, rounds)
    check_strengths_and_envelope(r, p.stdout)
    # and the whole printed answer is the CLI's, but for the wall times
    assert untimed(r.text) == untimed(p.stdout)
    # the sizing passes the acceptance on the full study at the sized strengths
    assert r.peak_g <= r.limit_g and r.after["bottoming"] == 0 and r.after["unfinished"] == 0
    # the sized deck: the CLI's file and Python's text are the same, header included, but for
    # its first line, which names the call
    mine, theirs = r.deck_text.splitlines(), out.read_text().splitlines()
    assert mine[1:] == theirs[1:]
    assert mine[0].startswith("# Sized by: caskdrop ") and "(Python) Deck.size(" in mine[0]
    assert theirs[0].startswith("# Sized by: caskdrop --units si size ")
    back = caskdrop.load_deck(out)
    assert back.text == out.read_text()
    # the strength window at the answer: k times the sized strengths (k = 1: the answer)
    w = r.window
    assert list(w.table["k [-]"]) == ks
    for z, pa in r.strengths_pa.items():
        assert np.array_equal(w.table[f"p_c {z} [Pa]"], w.table["k [-]"] * pa)
        assert w.table[f"p_c {z} [Pa]"][1] == pa
    # and it is the window of the sized deck as written (read back, on the same angles). The
    # deck rounds each strength to 0.001 psi (< 1e-6 of it), yet the drops answer that with
    # more than its linear effect: up to 2e-5 of a peak g and 1.5e-4 of a crush ratio, seen
    # over the 11 default factors of this deck (not traced; the adaptive integration's step
    # choice and event times are the likely cause). So rtol 1e-3: within the printed precision.
    again = r.deck().strength_window(factors=ks, **CHEAP_KW)
    for k in ("max peak g CG [g]", "max crush / available [-]", "least margin [m]"):
        assert np.allclose(w.table[k], again.table[k], rtol=1e-3, atol=1e-4), k
    for k in ("bottoming drops", "unfinished drops", "verdict", "theta of max peak g [deg]"):
        assert list(w.table[k]) == list(again.table[k]), k
    for z, pa in r.strengths_pa.items():
        assert again.table[f"p_c {z} [psi]"][1] == pytest.approx(r.strengths_psi[z], abs=5e-4)
    assert w.feasible and all(lo <= hi for lo, hi in w.feasible)


def test_an_infeasible_sizing_says_so_plainly_as_the_cli(cli, tmp_path, deck):
    out = tmp_path / "sized.toml"
    p = cli("--units", "si", "size", DECK, *CHEAP, "--vary", "zone.E,zone.K",
            "--max-evaluations", 4, "--out", out)
    verdict, evaluations, envelopes, rounds = summary_counts(p.stdout)
    assert p.returncode == 1 and verdict == "INFEASIBLE" and not out.exists()
    # run in a thread: this one ticks meanwhile (the GIL is released during the sizing)
    box, done, seen = {}, threading.Event(), []

    def run():
        box["r"] = deck.size(vary=["E", "zone.K"], max_evaluations=4, window=False,
                             progress=seen.append, **CHEAP_KW)
        done.set()

    th = threading.Thread(target=run)
    th.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    th.join()
    r = box["r"]
    assert ticks >= 5
    # the progress messages are the CLI's status lines (without its "size: " prefix)
    status = [l[len("size: "):] for l in p.stderr.splitlines() if l.startswith("size: ")]
    assert seen == status and seen[0] == "full study at the deck's strengths"
    assert not r.feasible and r.verdict == "INFEASIBLE" and r.deck_text is None
    assert r.window is None
    with pytest.raises(TypeError, match="no truth value"):
        bool(r)
    with pytest.raises(caskdrop.InputError, match="INFEASIBLE"):
        r.deck()
    assert (r.evaluations, r.full_envelopes, r.rounds) == (evaluations, envelopes, rounds)
    check_strengths_and_envelope(r, p.stdout)
    assert untimed(r.text) == untimed(p.stdout)
    # the CLI's reasons, word for word (SI)
    lines = p.stdout.splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("INFEASIBLE:"))
    theirs = [l.strip() for l in lines[k + 1:] if l.startswith("  ") and "bounds reached" not in l]
    assert r.reasons == theirs and r.reasons
    assert "INFEASIBLE" in r.text and "FEASIBLE (" not in r.text.replace("INFEASIBLE", "")


def test_the_strength_window_matches_the_report_csv(cli, tmp_path, deck):
    out = tmp_path / "report"
    cli("--units", "si", "report", DECK, "--theta-step", 90, "--out", out)
    c = read_csv(out / "strength_window.csv")
    w = deck.strength_window(theta_step=90.0)
    t = w.table
    assert len(t) == len(c["k [-]"]) == 11
    assert_printed(t["k [-]"], c["k [-]"], 3, "k")
    for z in ("E", "K", "S"):
        assert_printed(np.asarray(t[f"p_c {z} [Pa]"]) / 1e6, c[f"p_c {z} [MPa]"], 3, z)
    for k in ("max peak g CG [g]", "theta of max peak g [deg]", "max crush / available [-]",
              "theta of max crush / available [deg]"):
        assert_printed(t[k], c[k], 3, k)
    assert_printed(1e3 * np.asarray(t["least margin [m]"]), c["least margin [mm]"], 1, "margin")
    for k in ("bottoming drops", "unfinished drops"):
        assert list(t[k]) == [int(v) for v in c[k]], k
    assert list(t["verdict"]) == c["verdict"]
    # the notes (criteria, the intervals of k, the WINDOW) are the CSV's comment lines
    notes = [l[2:] for l in (out / "strength_window.csv").read_text().splitlines()
             if l.startswith("# ")][2:]
    assert w.notes == notes


def test_the_declaration_is_checked_and_errors_name_the_keyword(deck):
    with pytest.raises(caskdrop.InputError, match=r"^bounds: .*lower end .* is not below"):
        deck.size(bounds={"E": "5..3 MPa"}, **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^tie: .*tied to itself"):
        deck.size(tie={"K": "K"}, **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^margin: .*below 100 %"):
        deck.size(margin={"g": 1.5}, **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^objective: .*max-margin, min-g"):
        deck.size(objective="fastest", **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match="max_evaluations 2"):
        deck.size(max_evaluations=2, **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^screen_step: "):
        deck.size(screen_step=7.0, **CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^angles: "):
        deck.size(theta_step=90.0, angles=[45.5])
    with pytest.raises(caskdrop.InputError, match=r"replica at scale 0.25"):
        deck.scaled(0.25).size(**CHEAP_KW)
    with pytest.raises(caskdrop.InputError, match=r"^vary: .*E, K, S"):
        deck.size(vary=["Q"], **CHEAP_KW)
    # the Python forms are written as the library's strings
    assert caskdrop._bounds_text({"E": (5e6, "30 MPa"), "K": "1000..4000 psi"}) == (
        "E=5000000.0 Pa..30 MPa,K=1000..4000 psi"
    )
    assert caskdrop._tie_text({"K": "S", "E": (1.2, "S")}) == "K=S,E=1.2*S"
    assert caskdrop._margin_text({"crush": 0.1, "g": "5%"}) == "crush=0.1,g=5%"
