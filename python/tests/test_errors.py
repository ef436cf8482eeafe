"""Errors are Python exceptions with the library's message: a bad deck names its file, line,
column and field path, as the CLI does."""

from __future__ import annotations

import pickle

import pytest

import caskdrop
from conftest import REPO

GOOD = (REPO / "examples" / "histar100.toml").read_text()
BAD_STRENGTH = GOOD.replace(
    'crush_strength = "2500 psi"        # not published: starting value\nregions',
    'crush_strength = "-5 psi"\nregions',
)
BAD_MASS = GOOD.replace('mass = "282000 lb" ', 'mass = "282000 psi" ', 1)


@pytest.mark.parametrize(
    "text, field, line",
    [(BAD_STRENGTH, "limiters.top.zones[1].crush_strength", 68), (BAD_MASS, "package.mass", 17)],
)
def test_a_bad_deck_raises_with_the_field_path_as_the_cli_says_it(cli, tmp_path, text, field,
                                                                    line):
    assert text != GOOD
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(caskdrop.DeckError) as e:
        caskdrop.load_deck(path)
    err = e.value
    assert isinstance(err, ValueError) and isinstance(err, caskdrop.CaskdropError)
    assert err.field == field and err.line == line and err.column > 0
    assert err.file == str(path)
    assert f"{path}:{line}:{err.column}: {field}" in str(err)
    # the CLI's message is the same text
    p = cli("check", path, ok=(2,))
    assert p.stderr.strip() == f"error: {err}"
    # a deck given as text: the same error, named as asked
    with pytest.raises(caskdrop.DeckError) as e2:
        caskdrop.load_deck(text, name="mine.toml")
    assert str(e2.value) == str(err).replace(str(path), "mine.toml")
    # errors travel between processes (Dask workers)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is caskdrop.DeckError and str(back) == str(err) and back.field == field


def test_a_missing_deck_file():
    with pytest.raises(caskdrop.DeckError) as e:
        caskdrop.load_deck("no/such/deck.toml")
    assert e.value.line == 0 and e.value.field == "deck"
    assert "cannot read the file" in str(e.value)


def test_bad_arguments_are_input_errors():
    d = caskdrop.example_deck()
    cases = [
        (lambda: d.fd(91.0), "outside [0, 90] deg"),
        (lambda: d.fd(45.0, limiter="middle"), "expected 'top' or 'bottom'"),
        (lambda: d.fd(45.0, steps=1), "from 2 to"),
        (lambda: d.drop(15.0, model="fem"), "expected 'planar'"),
        (lambda: d.drop(15.0, friction="mu=9"), "coefficient in [0, 5]"),
        (lambda: d.drop(15.0, model="paper", friction="stick"), "model='planar' only"),
        (lambda: d.drop(15.0, paper_spin=True), "model='paper' only"),
        (lambda: d.study(theta_step=7.0), "not a whole number of steps"),
        (lambda: d.scaled(0.0), "scale 0"),
        (lambda: caskdrop.accel("x.csv", "cfc7"), "not understood"),
        (lambda: caskdrop.validate(accel_at="top"), "expected 'cg'"),
        (lambda: d.monte_carlo(0), "samples 0"),
        (lambda: d.monte_carlo(5, seed=-1), "seed -1"),
        (lambda: d.monte_carlo(2.5), "samples 2.5"),
    ]
    for f, msg in cases:
        with pytest.raises(caskdrop.InputError) as e:
            f()
        assert isinstance(e.value, ValueError)
        assert msg in str(e.value), str(e.value)


def test_a_bad_record_is_an_accel_error(tmp_path):
    rec = tmp_path / "rec.csv"
    rec.write_text("time [s],A1 [g]\n0,1\n0.001,x\n")
    with pytest.raises(caskdrop.AccelError) as e:
        caskdrop.accel(rec)
    assert f"{rec}:3: column 2 (A1): 'x' is not a number" in str(e.value)
