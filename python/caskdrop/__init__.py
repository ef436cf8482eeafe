"""caskdrop: impact-limiter crush and 9 m drop prediction for radioactive-material transport
packages (the interpenetration F-d model of Singh, Soler and Bullard), from Python.

A thin layer over the Rust library (the native module ``caskdrop._native``): every number comes
from the library, computed without the GIL; this layer only turns columns into tables.

    import caskdrop
    deck = caskdrop.load_deck("examples/histar100.toml")   # a path, the TOML text, or None
    deck.check()["radius_of_gyration [m]"]
    fd = deck.fd(67.5)                                      # DataFrame: "d [m]", "F [N]", ...
    r = deck.drop(15.0, model="planar", friction="none")    # r.history, r.impacts, r.energy
    d = deck.design(theta_step=1.0)                         # d.points, d.passed, d.failures

Units are SI and stated in the column names ("t [s]", "force_top [N]", "crush primary [m]"),
as in the CLI's CSV files; peak decelerations are in g. Tables are pandas DataFrames when pandas
is installed, else :class:`Columns` (dicts of numpy arrays); see :func:`set_table_type`.
Errors are :class:`CaskdropError` subclasses carrying the library's message: a
:class:`DeckError` (a ``ValueError``) names the file, line, column and field path.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Optional, Union

from . import _native
from ._tables import Columns, set_table_type, table, table_type, to_native
from .errors import AccelError, CaskdropError, ComputeError, DeckError, InputError

__version__: str = _native.__version__

__all__ = [
    "load_deck",
    "example_deck",
    "Deck",
    "Study",
    "DropResult",
    "DesignResult",
    "MonteCarloResult",
    "AccelResult",
    "ValidationResult",
    "accel",
    "validate",
    "Columns",
    "set_table_type",
    "table_type",
    "CaskdropError",
    "DeckError",
    "InputError",
    "ComputeError",
    "AccelError",
]

Progress = Optional[Callable[[int], Any]]
Friction = Union[None, str, float]


def _looks_like_text(s: str) -> bool:
    return "\n" in s or ("=" in s and not os.path.exists(s))


def load_deck(
    source: Union[None, str, os.PathLike, bytes, "Deck"] = None,
    *,
    scale: Optional[float] = None,
    name: Optional[str] = None,
    base_dir: Union[None, str, os.PathLike] = None,
) -> "Deck":
    """Read a deck: a path to a TOML file, the TOML text itself (a string with a newline or an
    ``=`` that is not an existing file's name; ``bytes`` are decoded as UTF-8), or None for the
    built-in HI-STAR 100-like example (geometry inferred).

    ``scale`` builds the replica at that scale (lengths s, masses s^3, inertia s^5), as the CLI's
    ``--scale`` (default 1; a :class:`Deck` given is returned as it is unless a scale is given). For a text, ``name`` names it in error messages (default ``<text>``) and
    ``base_dir`` resolves the relative paths in it (coupon CSVs; default: the current folder).
    Raises :class:`DeckError` with the file, line, column and field of the first error."""
    if isinstance(source, Deck):
        return source if scale is None or scale == source.scale else source.scaled(scale)
    if scale is None:
        scale = 1.0
    if source is None:
        return Deck(_native.Deck.builtin(scale))
    if isinstance(source, bytes):
        source = source.decode("utf-8")
    if isinstance(source, str) and _looks_like_text(source):
        bd = None if base_dir is None else os.fspath(base_dir)
        return Deck(_native.Deck.from_text(source, name or "<text>", bd, scale))
    return Deck(_native.Deck.from_file(os.fspath(source), scale))


def example_deck(scale: float = 1.0) -> "Deck":
    """The built-in HI-STAR 100-like example deck (geometry inferred from the paper's figures)."""
    return load_deck(None, scale=scale)


def _count(name: str, v: Any, lo: int = 0) -> int:
    """A whole number >= lo (seeds and sample indices are unsigned 64-bit in the library)."""
    try:
        n = int(v)
    except (TypeError, ValueError):
        raise InputError(f"{name} {v!r}: expected a whole number") from None
    if n != v or n < lo or n >= 2**64:
        raise InputError(f"{name} {v!r}: expected a whole number from {lo} to 2^64 - 1")
    return n


def _deck_from_state(text: str, name: str, base_dir: Optional[str], scale: float) -> "Deck":
    return Deck(_native.Deck.from_text(text, name, base_dir, scale))


class Deck:
    """A checked deck: the package (at its replica scale) and its ``[design]`` table.

    A Deck pickles as its text (and name, folder and scale) and is read again where it is
    unpickled, so it can be sent to other processes (Dask workers); a deck that names coupon
    CSVs needs them at the same path there."""

    __slots__ = ("_native",)

    def __init__(self, native: "_native.Deck"):
        self._native = native

    # ---- identity

    @property
    def name(self) -> str:
        """The deck's file (or the name given to its text, or the built-in example's name)."""
        return self._native.name

    @property
    def package_name(self) -> str:
        """The package's name, as the deck gives it."""
        return self._native.package_name

    @property
    def text(self) -> str:
        """The deck's TOML text."""
        return self._native.text

    @property
    def scale(self) -> float:
        """The replica scale (1 = as written)."""
        return self._native.scale

    def _state(self):
        bd = self._native.base_dir
        return (self.text, self.name, None if bd is None else os.fspath(bd), self.scale)

    def __reduce__(self):
        return (_deck_from_state, self._state())

    def __repr__(self) -> str:
        s = "" if self.scale == 1.0 else f", scale {self.scale}"
        return f"<caskdrop.Deck {self.package_name!r} from {self.name}{s}>"

    def scaled(self, scale: float) -> "Deck":
        """The same deck at another replica scale (e.g. 0.25 for the quarter-scale tests)."""
        return Deck(self._native.scaled(scale))

    # ---- commands

    def check(self) -> Dict[str, Any]:
        """Derived quantities (the CLI's ``check``), SI: mass, inertia, radius of gyration,
        overall length, L/k, drop height, impact speed, the peak-g limit, and per limiter
        (``"top"``, ``"bottom"``) the CG-over-corner angle, the range of angles with the CG over
        the contact, and the available crush at 0, 15, the CG-over-corner angle and 90 deg
        (``d["top"]["available_crush [m]"][15.0]``)."""
        return self._native.check()

    def fd(self, theta: float, limiter: str = "top", steps: int = 400):
        """The static force-crush curve of a limiter (``"top"`` or ``"bottom"``) at drop angle
        ``theta`` deg (the CLI's ``fd --csv``, every point, SI): ``d [m]``, ``F [N]``,
        ``F/Mg [g]``, ``d_ext [m]``, ``d_int [m]``, ``crushing``, the areas per zone
        ``A_ext Z [m^2]`` and ``A_int Z [m^2]``, ``energy [J]``; ``steps`` crush increments.
        ``.attrs`` holds the angle, the limiter, the available crush and the lock-up crush."""
        cols, attrs = self._native.fd(float(theta), limiter, int(steps))
        return table(cols, attrs)

    def drop(
        self,
        theta: float,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
    ) -> "DropResult":
        """One 9 m drop at ``theta`` deg (0 side, 90 end; the top limiter strikes first), the
        CLI's ``drop``: ``model`` ``"planar"`` (3-DOF rigid body, run to rest) or ``"paper"``
        (the three-step model of section 6); ``friction`` at the target for the planar model:
        ``"none"``, ``"stick"``, ``"mu=0.3"`` or a number; ``paper_spin`` for the paper model.
        The GIL is released while it runs."""
        return DropResult(self._native.drop(float(theta), model, friction, bool(paper_spin)))

    def study(
        self,
        theta_step: float = 1.0,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
    ) -> "Study":
        """A design study of this deck (its ``[design]`` table) at a sweep step: the tolerance
        cases and the F-d curves are computed once here, then :meth:`Study.envelope` and
        :meth:`Study.monte_carlo` reuse them."""
        return Study(self, theta_step, model, friction, paper_spin)

    def design(
        self,
        theta_step: float = 1.0,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
        samples: Optional[int] = None,
        seed: int = 1,
        progress: Progress = None,
    ) -> "DesignResult":
        """The design envelope (the CLI's ``design``): every tolerance case at 0..90 deg in steps
        of ``theta_step`` (dividing 90) and the package's special angles, the governing cases
        and the verdict; with ``samples`` also the Monte Carlo study (``.monte_carlo``) of that
        many drops under ``seed``. ``progress(n)`` is called as n drops complete (from worker
        threads)."""
        st = self.study(theta_step, model, friction, paper_spin)
        res = st.envelope(progress=progress)
        if samples is not None:
            res.monte_carlo = st.monte_carlo(samples, seed, progress=progress)
        return res

    def monte_carlo(
        self,
        samples: int,
        seed: int = 1,
        theta_step: float = 1.0,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
        progress: Progress = None,
    ) -> "MonteCarloResult":
        """The Monte Carlo study alone (the CLI's ``design --samples N --seed S``): crush
        strength, weight and drop angle drawn from the deck's ``[design.monte_carlo]``
        distributions, sample i from its own counter-based stream (seed, i). The same seed gives
        the same result on any number of threads, and split over Dask workers
        (:func:`caskdrop.dask.monte_carlo`)."""
        return self.study(theta_step, model, friction, paper_spin).monte_carlo(
            samples, seed, progress=progress
        )


class Study:
    """A design study: a deck, a sweep step and a model, with the tolerance cases and the F-d
    curves computed once (see :meth:`Deck.study`)."""

    def __init__(
        self,
        deck: Deck,
        theta_step: float = 1.0,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
    ):
        self.deck = deck
        self.args = (float(theta_step), model, friction, bool(paper_spin))
        self._native = _native.Study(deck._native, *self.args)

    def __reduce__(self):
        return (Study, (self.deck,) + self.args)

    def __repr__(self) -> str:
        return (
            f"<caskdrop.Study {self.deck.package_name!r}, step {self.theta_step} deg, "
            f"{self._native.model}>"
        )

    @property
    def theta_step(self) -> float:
        """The sweep step (deg)."""
        return self._native.theta_step

    @property
    def model(self) -> str:
        """The model with its options, in words."""
        return self._native.model

    def cases(self):
        """The tolerance cases: label, strength set, crush and zone factors, weight factor,
        temperature [K]."""
        return table(self._native.cases())

    def angles(self):
        """The sweep angles (deg) with their labels (side, slapdown test, CG over corner, end)."""
        return table(self._native.angles())

    def planned_drops(self) -> int:
        """The most drops :meth:`envelope` runs (for a progress bar)."""
        return self._native.planned_drops()

    def envelope(self, progress: Progress = None) -> "DesignResult":
        """Run the envelope on all cores (the GIL released); see :meth:`Deck.design`. An
        interrupt (Ctrl-C) takes effect when the run is over."""
        return DesignResult(self._native.envelope(progress))

    def monte_carlo(
        self, samples: int, seed: int = 1, progress: Progress = None
    ) -> "MonteCarloResult":
        """Run the whole Monte Carlo study on all cores (the GIL released)."""
        n, sd = _count("samples", samples, 1), _count("seed", seed)
        return MonteCarloResult(self._native.monte_carlo(n, sd, progress))

    def sample_range(self, seed: int, start: int, stop: int, parallel: bool = True):
        """Samples ``start..stop`` of the Monte Carlo study under ``seed`` as a table (each a pure
        function of its index and the seed); on all cores when ``parallel``."""
        sd, a, b = _count("seed", seed), _count("start", start), _count("stop", stop)
        return table(self._native.sample_range(sd, a, b, bool(parallel)))

    def merge(self, seed: int, samples) -> "MonteCarloResult":
        """The Monte Carlo result of samples 0..n (a table with the columns of
        :meth:`sample_range`, in index order, e.g. chunks concatenated): bit for bit what
        :meth:`monte_carlo` gives for the same seed and n."""
        sd = _count("seed", seed)
        return MonteCarloResult(self._native.merge_monte_carlo(sd, to_native(samples)))


class _Result:
    """Common base: the native dict kept as ``raw``; ``text`` is the CLI's table."""

    text: str

    def __str__(self) -> str:
        return self.text


class DropResult(_Result):
    """One drop: ``history`` (the CLI's history.csv: ``t [s]``, ``x [m]``, ..., ``force_top
    [N]``, ``force_bottom [N]``), ``impacts`` (one row per impact, SI; ``peak_g [g]`` is the CG
    accelerometer reading), ``events`` (``t [s]``, ``kind``, ``limiter``), ``energy`` (J: initial
    = plastic + elastic + damping + kinetic + potential_change + friction + transition +
    residual), ``outcome`` (``rest``, ``away``, ``impact_over``, ``bottomed``,
    ``did_not_finish``; ``outcome_reason`` for the last), ``warnings``, ``passed`` (no bottoming,
    every peak within the deck's limit, finished), ``summary`` (the CLI's summary.json as a dict)
    and ``text`` (the CLI's printed table, SI)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.history = table(raw["history"])
        self.impacts = table(raw["impacts"])
        self.events = table(raw["events"])
        self.energy: Dict[str, float] = raw["energy"]
        self.outcome: str = raw["outcome"]
        self.outcome_reason: Optional[str] = raw["outcome_reason"]
        self.warnings: List[Any] = raw["warnings"]
        self.summary: Dict[str, Any] = raw["summary"]
        self.passed: bool = raw["passed"]
        self.limit_g: float = raw["limit_g"]
        self.model: str = raw["model"]
        self.text = raw["text"]

    def __repr__(self) -> str:
        peaks = ", ".join(f"{g:.2f}" for g in self.impacts["peak_g [g]"])
        return (
            f"<caskdrop.DropResult {self.model}: {len(self.impacts)} impacts, peak g {peaks}, "
            f"outcome {self.outcome}, {'pass' if self.passed else 'FAIL'}>"
        )


class DesignResult(_Result):
    """A design envelope: ``points`` (every drop: case, ``theta [deg]``, kind, ``peak g``,
    ``crush / available``, ``least margin [m]``, per impact ``peak g primary``, ``crush primary
    [m]``, ``available primary [m]``, ``margin primary [m]``, ``duration primary [s]`` and the
    same for the secondary, ``bottoming``, ``pass``, ``verdict`` as the CLI's points.csv),
    ``governing`` (the governing point per criterion), ``cases`` (the tolerance cases),
    ``passed`` and ``failures`` (the verdict), ``limit_g``, ``slapdown_critical_deg``,
    ``envelope`` (the CLI's envelope.json as a dict), ``monte_carlo`` (when samples were asked)
    and ``text`` (the CLI's governing and tolerance tables, SI)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.points = table(raw["points"])
        self.governing = table(raw["governing"])
        self.cases = table(raw["cases"])
        self.passed: bool = raw["passed"]
        self.failures: List[str] = raw["failures"]
        self.limit_g: float = raw["limit_g"]
        self.slapdown_critical_deg: Optional[float] = raw["slapdown_critical_deg"]
        self.envelope: Dict[str, Any] = raw["envelope"]
        self.text = raw["text"]
        self.monte_carlo: Optional[MonteCarloResult] = None

    @property
    def verdict(self) -> str:
        """``"PASS"`` or ``"FAIL"``."""
        return "PASS" if self.passed else "FAIL"

    def __repr__(self) -> str:
        return (
            f"<caskdrop.DesignResult {self.verdict}: {len(self.points)} points, "
            f"{len(self.failures)} failures>"
        )


class MonteCarloResult(_Result):
    """A Monte Carlo study: ``samples`` (``index``, ``crush_factor``, ``weight_factor``,
    ``theta [deg]``, ``peak g``, ``crush [m]``, ``crush / available``, ``bottoming``,
    ``error``), ``stats`` (n, mean, sd, min, percentiles, max of peak g, crush and crush ratio),
    ``exceedance`` (count, n, p and the Wilson 95 % interval ``lo``..``hi`` of exceeding the g
    limit and of bottoming), ``seed`` and ``text`` (the CLI's tables, SI)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.seed: int = raw["seed"]
        self.samples = table(raw["samples"])
        self.stats = table(raw["stats"])
        self.exceedance = table(raw["exceedance"])
        self.text = raw["text"]

    def __repr__(self) -> str:
        return f"<caskdrop.MonteCarloResult {len(self.samples)} samples, seed {self.seed}>"


class AccelResult:
    """An accelerogram analysed (the CLI's ``accel``): ``as_tested`` and ``full_size`` (one row
    per channel and the CG fit: ``peak [m/s^2]``, ``peak [g]``, ``duration [s]``, ``delta_v
    [m/s]``, ``max_crush [m]``, ...; the velocity check in ``as_tested``), ``filtered`` (``t
    [s]`` and every channel filtered, m/s^2, as tested), ``warnings`` and ``report`` (the CLI's
    ``--json`` report as a dict)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.as_tested = table(raw["as_tested"])
        self.full_size = table(raw["full_size"])
        self.filtered = table(raw["filtered"])
        self.warnings: List[str] = raw["warnings"]
        self.report: Dict[str, Any] = raw["report"]

    def __repr__(self) -> str:
        return f"<caskdrop.AccelResult {self.report['source']}: {len(self.as_tested)} channels>"


class ValidationResult(_Result):
    """Table 1 of the paper against a deck (the CLI's ``validate``): ``table`` (one row per case,
    quantity and measured reading: ``caskdrop``, ``paper``, ``measured`` in the quantity's unit
    (g, in, ms; full size), and both errors in %), ``summary`` (mean absolute errors), ``report``
    (the CLI's validation.json as a dict) and ``text`` (the CLI's table)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.table = table(raw["table"])
        self.summary = table(raw["summary"])
        self.report: Dict[str, Any] = raw["report"]
        self.text = raw["text"]

    def __repr__(self) -> str:
        return f"<caskdrop.ValidationResult {len(self.report['cases'])} cases>"


def accel(
    path: Union[str, os.PathLike],
    filter: str = "none",
    *,
    scale: float = 1.0,
    height: Union[None, float, str] = None,
    time_unit: Optional[str] = None,
    accel_unit: Optional[str] = None,
    positions: Optional[Dict[str, Union[float, str]]] = None,
    subtract_g: bool = False,
) -> AccelResult:
    """Read, filter and analyse a drop-test accelerogram CSV (the CLI's ``accel``): ``filter``
    ``"cfc60"``, ``"cfc180"``, ``"cfc600"``, ``"cfc1000"``, ``"butter:ORDER:CUTOFF_HZ"`` or
    ``"none"`` (the CLI's default); ``scale`` of the test article (model / full size);
    ``height`` of the drop (m, or a text with a unit such as ``"9 m"``) for the velocity check;
    ``positions`` of the sensors from the CG (m or text, e.g. ``{"A1": "+60 in"}``) for the CG
    fit; ``subtract_g`` for sensors along the vertical. Raises :class:`AccelError` naming the
    file, line and column of a bad record."""
    return AccelResult(
        _native.accel(
            os.fspath(path),
            filter,
            float(scale),
            height,
            time_unit,
            accel_unit,
            positions,
            bool(subtract_g),
        )
    )


def validate(
    deck: Union[None, str, os.PathLike, Deck] = None,
    model: str = "planar",
    friction: Friction = "none",
    paper_spin: bool = False,
    accel_at: str = "cg",
    tests: Union[None, str, os.PathLike] = None,
) -> ValidationResult:
    """Run the paper's quarter-scale drop tests (Table 1: cases A, B, C, D1, D2) on the deck's
    replica, scaled to full size, beside the paper's predictions and the measurements (the
    CLI's ``validate``); the built-in example deck and the built-in Table 1 by default.
    ``accel_at``: ``"cg"`` or ``"impact-end"``."""
    d = None if deck is None else load_deck(deck)._native
    t = None if tests is None else os.fspath(tests)
    return ValidationResult(_native.validate(d, model, friction, bool(paper_spin), accel_at, t))
