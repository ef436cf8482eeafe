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
    s = deck.size(margin={"g": 0.05})                       # s.verdict, s.zones, s.deck_text

Units are SI and stated in the column names ("t [s]", "force_top [N]", "crush primary [m]"),
as in the CLI's CSV files; peak decelerations are in g. Tables are pandas DataFrames when pandas
is installed, else :class:`Columns` (dicts of numpy arrays); see :func:`set_table_type`.
Errors are :class:`CaskdropError` subclasses carrying the library's message: a
:class:`DeckError` (a ``ValueError``) names the file, line, column and field path.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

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
    "SizingResult",
    "StrengthWindow",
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
Messages = Optional[Callable[[str], Any]]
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


# ---- the sizing's declaration as the library's strings (parsed, and checked, by the library)


def _zone_list(name: str, v: Union[str, Sequence[str]]) -> str:
    if isinstance(v, str):
        return v
    items = [str(z) for z in v]
    if any("," in z for z in items):
        raise InputError(f"{name} {v!r}: a zone name has no comma")
    return ",".join(items)


def _vary_text(v: Union[None, str, Sequence[str]]) -> Optional[str]:
    return None if v is None else _zone_list("vary", v)


def _pressure_text(x: Union[float, int, str]) -> str:
    """A pressure as the library reads it: a number is Pa; a text carries its unit."""
    if isinstance(x, str):
        return x.strip()
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"bounds: {x!r}: expected a pressure in Pa or a text with a unit")
    return f"{float(x)!r} Pa"


def _bounds_text(b: Union[None, str, Mapping[str, Any]]) -> Optional[str]:
    if b is None or isinstance(b, str):
        return b
    items = []
    for zone, r in b.items():
        if isinstance(r, str):
            rng = r.strip()
        else:
            try:
                lo, hi = r
            except (TypeError, ValueError):
                raise InputError(
                    f"bounds: zone {zone}: {r!r}: expected (lo, hi) in Pa or as texts with a "
                    "unit, or a text LO..HI with a unit (e.g. '1000..4000 psi')"
                ) from None
            rng = f"{_pressure_text(lo)}..{_pressure_text(hi)}"
        items.append(f"{zone}={rng}")
    return ",".join(items)


def _tie_text(t: Union[None, str, Sequence[str], Mapping[str, Any]]) -> Optional[str]:
    if t is None or isinstance(t, str):
        return t
    if not isinstance(t, Mapping):
        return _zone_list("tie", t)
    items = []
    for zone, to in t.items():
        if isinstance(to, str):
            items.append(f"{zone}={to}")
        else:
            try:
                ratio, other = to
            except (TypeError, ValueError):
                raise InputError(
                    f"tie: zone {zone}: {to!r}: expected another zone's name or (ratio, zone)"
                ) from None
            items.append(f"{zone}={float(ratio)!r}*{other}")
    return ",".join(items)


def _margin_text(m: Union[str, Mapping[str, Union[float, str]]]) -> str:
    if isinstance(m, str):
        return m
    return ",".join(
        f"{k}={v.strip() if isinstance(v, str) else repr(float(v))}" for k, v in m.items()
    )


def _call_text(what: str, args: List[Tuple[str, Any, Any]], deck: "Deck") -> str:
    """How the sized deck's header names the call: the arguments that are not the defaults."""
    given = ", ".join(f"{k}={v!r}" for k, v, default in args if v != default)
    return f"caskdrop {__version__} (Python) {what}({given}) on {deck.name}"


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
        ``A_ext Z [m^2]`` and ``A_int Z [m^2]``, ``energy [J]``, and beyond the CSV the force
        each zone carries at the crushing interface ``F_zone Z [N]`` (they add up to ``F``) and
        the external footprint's force centroid ``centroid_u [m]``; ``steps`` crush increments.
        ``.attrs`` holds the angle, the limiter, ``available [m]``, the strain measure the curve
        was computed with (``strain``: the deck's ``[crush] strain``, ``total``,
        ``per-interface`` or ``local``, and ``strain_definition``), the lock-up onset
        ``lockup_crush [m]`` (honeycomb at the crushing interface first reaches its lock-up
        strain) and the lock-up stiffening ``stiffening_crush [m]`` (the force first exceeds
        the plateau force of the same footprint by ``stiffening_surcharge [-]``, 10 %), each
        also over the available crush; both equal the available crush when never reached."""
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

    def size(
        self,
        vary: Union[None, str, Sequence[str]] = None,
        bounds: Union[None, str, Mapping[str, Any]] = None,
        tie: Union[None, str, Sequence[str], Mapping[str, Any]] = None,
        margin: Union[str, Mapping[str, Union[float, str]]] = "crush=0%,g=0%",
        objective: str = "max-margin",
        theta_step: float = 1.0,
        screen_step: float = 5.0,
        angles: Optional[Sequence[float]] = None,
        max_evaluations: int = 60,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
        window: Union[bool, Sequence[float]] = True,
        progress: Messages = None,
    ) -> "SizingResult":
        """Size the zone crush strengths (the CLI's ``size``): the strengths, within bounds and
        ties, for which every criterion of the deck's acceptance (its peak-g limit, no
        bottoming, every drop finished) passes over the whole design study with the margins
        asked for, optimising ``objective``; this deck is the starting point.

        ``vary``: the zones varied (``["E", "K"]`` or ``"zone.E,zone.K"``; default every zone).
        ``bounds``: per zone, ``{"E": (5e6, 3e7)}`` (Pa), ``{"E": ("1000 psi", "4000 psi")}``,
        ``{"E": "1000..4000 psi"}`` or the CLI's ``"E=1000..4000psi,K=10..30MPa"`` (default the
        deck's strength / 4 to x 4). ``tie``: ``{"K": "S"}`` (equal), ``{"K": (1.2, "S")}`` or
        ``"K=1.2*S"``. ``margin``: kept beyond the acceptance, fractions ``{"crush": 0.1, "g":
        0.05}`` or ``"crush=10%,g=5%"``: peak g <= (1 - g) x the deck's limit (the way to size for
        a lower deceleration than the deck's acceptance), crush <= (1 - crush) x the available
        crush. ``objective``: ``"max-margin"``, ``"min-g"`` or ``"max-crush-margin"``.
        ``theta_step``: the full study's sweep step (deg, dividing 90); ``screen_step``: the
        optimiser's working-set step; ``angles``: size on these sweep angles only (deg);
        ``max_evaluations``: working-set evaluations per round (4 to 10000). ``window``: the
        strength window at the answer (True: factors 0.5 to 2.0 by 0.15; a sequence: those
        factors; False: none). ``progress(message)`` is called as the run goes (from worker
        threads). The GIL is released while it runs (the built-in deck takes about a minute
        with the defaults).

        Raises :class:`InputError` naming the keyword for a bad declaration, and for a replica
        (a deck at a scale other than 1: size the full-size deck)."""
        call = _call_text("Deck.size", [
            ("vary", vary, None), ("bounds", bounds, None), ("tie", tie, None),
            ("margin", margin, "crush=0%,g=0%"), ("objective", objective, "max-margin"),
            ("theta_step", theta_step, 1.0), ("screen_step", screen_step, 5.0),
            ("angles", angles, None), ("max_evaluations", max_evaluations, 60),
            ("model", model, "planar"), ("friction", friction, "none"),
            ("paper_spin", paper_spin, False),
        ], self)
        factors = None if isinstance(window, bool) else [float(k) for k in window]
        raw = _native.size(
            self._native,
            _vary_text(vary),
            _bounds_text(bounds),
            _tie_text(tie),
            _margin_text(margin),
            str(objective),
            float(theta_step),
            float(screen_step),
            None if angles is None else [float(a) for a in angles],
            _count("max_evaluations", max_evaluations),
            model,
            friction,
            bool(paper_spin),
            window is not False,
            factors,
            progress,
            call,
        )
        return SizingResult(raw)

    def strength_window(
        self,
        factors: Optional[Sequence[float]] = None,
        theta_step: float = 1.0,
        step: Optional[float] = None,
        margin: Union[str, Mapping[str, Union[float, str]]] = "crush=0%,g=0%",
        angles: Optional[Sequence[float]] = None,
        model: str = "planar",
        friction: Friction = "none",
        paper_spin: bool = False,
    ) -> "StrengthWindow":
        """The strength window of this deck (the table ``caskdrop report`` writes as
        strength_window.csv): one common factor k on every zone's crush strength (default 0.5
        to 2.0 by 0.15) and, per factor, the envelope's highest CG peak g and deepest crush /
        available crush over the special angles and the sweep angles that are multiples of
        ``step`` (default 5 deg or ``theta_step``, whichever is larger, as the report), each
        distinct tolerance case once; the intervals of k where the g criterion, the crush
        criterion and both pass (with ``margin``, as :meth:`size`)."""
        raw = _native.strength_window(
            self._native,
            None if factors is None else [float(k) for k in factors],
            float(theta_step),
            None if step is None else float(step),
            _margin_text(margin),
            None if angles is None else [float(a) for a in angles],
            model,
            friction,
            bool(paper_spin),
        )
        return StrengthWindow(raw)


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


class StrengthWindow(_Result):
    """The strength window (:meth:`Deck.strength_window`, and :attr:`SizingResult.window` at
    the sized strengths): ``table`` with the columns of ``caskdrop report``'s
    strength_window.csv, SI (``k [-]``, ``p_c Z [Pa]`` and ``p_c Z [psi]`` per zone, ``max peak
    g CG [g]`` (the contact force over the weight at the CG) and its ``theta [deg]``, ``max
    crush / available [-]`` and its angle, ``least margin [m]``, ``bottoming drops``,
    ``unfinished drops``, the slacks and ``verdict`` pass/FAIL per factor); ``g_ok``,
    ``crush_ok`` and ``feasible``: the intervals (lo, hi) of k where the g criterion, the
    crush criterion and both pass (edges interpolated linearly between factors; empty: none);
    ``limit_g``, ``margin_g``, ``margin_crush``, ``drops_per_factor``, ``notes`` and ``text``
    (the CLI's table, SI)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.table = table(raw["table"])
        self.g_ok: List[Tuple[float, float]] = [tuple(v) for v in raw["g_ok"]]
        self.crush_ok: List[Tuple[float, float]] = [tuple(v) for v in raw["crush_ok"]]
        self.feasible: List[Tuple[float, float]] = [tuple(v) for v in raw["feasible"]]
        self.limit_g: float = raw["limit_g"]
        self.margin_g: float = raw["margin_g"]
        self.margin_crush: float = raw["margin_crush"]
        self.drops_per_factor: int = raw["drops_per_factor"]
        self.notes: List[str] = raw["notes"]
        self.text = raw["text"]

    def __repr__(self) -> str:
        w = ", ".join(f"{a:.3f}-{b:.3f}" for a, b in self.feasible) or "none"
        return f"<caskdrop.StrengthWindow {len(self.table)} factors, window {w}>"


class SizingResult(_Result):
    """A sizing (:meth:`Deck.size`, the CLI's ``size``).

    ``verdict``: ``"FEASIBLE"`` (every criterion passes with its margin on the full study at the
    sized strengths), ``"INFEASIBLE"`` (nothing within the bounds passes: the strengths are the
    least infeasible set found, and ``reasons`` say what binds where) or ``"DID NOT FINISH"``
    (drops of the full study at the answer did not finish: nothing is established);
    ``feasible`` is True only for the first. A result has no truth value (``if r:`` raises):
    ask ``r.feasible``.

    ``zones``: per varied zone ``deck [Pa]``, ``sized [Pa]``, ``deck [psi]``, ``sized [psi]``,
    ``change [%]``, the bounds in Pa and psi, ``tied to``, ``tie ratio [-]``, ``at a bound``;
    ``strengths_pa`` and ``strengths_psi``: {zone: sized strength}. ``envelope``: the full study
    before (``deck``) and after (``sized``): ``max peak g CG [g]`` (the contact force over the
    weight at the CG), ``g margin [-]``, ``max crush / available [-]``, ``crush margin [-]``,
    the governing angles and cases, ``bottoming drops``, ``unfinished drops``, ``drops``,
    ``design verdict`` (as ``caskdrop design``, without the margins); ``before`` and ``after``
    the same as dicts; ``peak_g`` and ``crush_ratio`` of the sized study. ``sensitivities``:
    d peak g and d crush / available per +1 % of each free zone's strength. ``evaluations``
    (working-set evaluations), ``full_envelopes``, ``rounds``, ``working_drops``, ``threads``;
    ``objective``, ``margin_g``, ``margin_crush``, ``limit_g``. ``deck_text``: the sized deck
    (the input's text with the sized strengths, comments kept, under a header), as ``caskdrop
    size --out`` writes it; None when not feasible (the CLI writes none then). ``window``: the
    :class:`StrengthWindow` at the sized strengths (None if not asked). ``text``: what ``caskdrop
    --units si size`` prints (the strengths, the envelope before and after, the sensitivities,
    the verdict and, when not feasible, why)."""

    def __init__(self, raw: Dict[str, Any]):
        self.raw = raw
        self.verdict: str = raw["verdict"]
        self.feasible: bool = raw["feasible"]
        self.zones = table(raw["zones"])
        self.envelope = table(raw["envelope"])
        self.sensitivities = table(raw["sensitivities"])
        self.before: Dict[str, Any] = raw["before"]
        self.after: Dict[str, Any] = raw["after"]
        self.bindings: List[Dict[str, Any]] = raw["bindings"]
        self.reasons: List[str] = raw["reasons"]
        self.objective: str = raw["objective"]
        self.margin_g: float = raw["margin_g"]
        self.margin_crush: float = raw["margin_crush"]
        self.limit_g: float = raw["limit_g"]
        self.evaluations: int = raw["evaluations"]
        self.full_envelopes: int = raw["full_envelopes"]
        self.rounds: int = raw["rounds"]
        self.working_drops: int = raw["working_drops"]
        self.threads: int = raw["threads"]
        self.model: str = raw["model"]
        self.deck_text: Optional[str] = raw["deck_text"]
        self.window: Optional[StrengthWindow] = (
            None if raw["window"] is None else StrengthWindow(raw["window"])
        )
        names = [str(z) for z in self.zones["zone"]]
        self.strengths_pa: Dict[str, float] = dict(zip(names, map(float, self.zones["sized [Pa]"])))
        self.strengths_psi: Dict[str, float] = dict(
            zip(names, map(float, self.zones["sized [psi]"]))
        )
        # the CLI's printed tables and verdict (SI); the library's verdict line says DID NOT
        # FINISH for a run whose drops did not finish
        self.text = raw["text"]

    @property
    def peak_g(self) -> float:
        """The highest CG peak g of the full study at the sized strengths (g)."""
        return self.after["peak_g"]

    @property
    def crush_ratio(self) -> float:
        """The deepest crush / available crush of the full study at the sized strengths."""
        return self.after["crush_ratio"]

    def __bool__(self) -> bool:
        raise TypeError(
            "a SizingResult has no truth value: ask r.feasible (True only for FEASIBLE) or "
            "r.verdict"
        )

    def deck(self) -> "Deck":
        """The sized deck, read (raises :class:`InputError` when the sizing is not feasible)."""
        if self.deck_text is None:
            raise InputError(f"no sized deck: the sizing is {self.verdict}")
        return load_deck(self.deck_text, name="<sized deck>")

    def write_deck(self, path: Union[str, os.PathLike]) -> None:
        """Write the sized deck to ``path`` atomically (a temporary file in the same folder,
        then renamed); raises :class:`InputError` when the sizing is not feasible or ``path``
        exists (never over an input: remove it first)."""
        if self.deck_text is None:
            raise InputError(f"no sized deck written: the sizing is {self.verdict}")
        path = os.fspath(path)
        if os.path.exists(path):
            raise InputError(f"{path}: exists; the sized deck is never written over a file")
        tmp = f"{path}.tmp-{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(self.deck_text)
        os.replace(tmp, path)

    def __repr__(self) -> str:
        z = ", ".join(f"{k} {v / 1e6:.3f} MPa" for k, v in self.strengths_pa.items())
        return (
            f"<caskdrop.SizingResult {self.verdict}: {z}; peak g {self.peak_g:.2f}, crush / "
            f"available {self.crush_ratio:.3f}; {self.evaluations} evaluations>"
        )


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
