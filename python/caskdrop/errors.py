"""The exceptions caskdrop raises. Each carries the Rust library's own message: for a deck, the
file, line, column, field path, value and what is wrong, e.g.

    deck.toml:12:18: limiters.top.zones[1].crush_strength = "-5 psi": must be positive

This module imports nothing from the native module, which raises these classes.
"""

from __future__ import annotations

from typing import Optional

__all__ = ["CaskdropError", "DeckError", "InputError", "ComputeError", "AccelError"]


class CaskdropError(Exception):
    """Base class of every error caskdrop raises."""


class DeckError(CaskdropError, ValueError):
    """A deck that cannot be read or is wrong.

    Attributes: ``file`` (the deck file, or the name given to a deck text), ``line`` and
    ``column`` (1-based; 0 when the file could not be read), ``field`` (the dotted path of the
    field, e.g. ``limiters.top.zones[1].crush_strength``), ``value`` (as written, or None) and
    ``reason`` (what is wrong and what was expected). ``str(e)`` is the whole message.
    """

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        line: int = 0,
        column: int = 0,
        field: Optional[str] = None,
        value: Optional[str] = None,
        reason: Optional[str] = None,
    ):
        super().__init__(message, file, line, column, field, value, reason)
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.field = field
        self.value = value
        self.reason = reason if reason is not None else message

    def __str__(self) -> str:
        return self.message


class InputError(CaskdropError, ValueError):
    """An argument or option out of range (an angle outside [0, 90] deg, a sweep step that does
    not divide 90 deg, an unknown model or filter, a tests file that does not fit the deck)."""


class ComputeError(CaskdropError, RuntimeError):
    """A computation that failed on valid inputs (the integrator, the energy balance, a model
    that does not apply to the case)."""


class AccelError(CaskdropError, ValueError):
    """An accelerogram that cannot be read or analysed (the message names the file, line and
    column)."""
