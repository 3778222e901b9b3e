"""Numbers where they enter (issue 23): finite, in range and representable by the C++ core.

Every number read from a file or a command line passes through :func:`real` or :func:`integer`
once, where it enters; what comes out is a Python ``float`` or ``int`` that the cores can hold.
The checks that break ``math.isfinite`` itself are here: a JSON or YAML integer of hundreds of
digits (``float()`` raises OverflowError), a value that parses but is subnormal (``1e-320``:
below every physical scale and not a C++ ``float``), a seed beyond the store's 64-bit integers.
"""
from __future__ import annotations

import math
from typing import Any, Optional

__all__ = ["real", "integer", "seed", "shown", "is_real", "MAX_SEED", "TINY", "HUGE"]

#: The smallest non-zero magnitude accepted (smaller: subnormal or meaningless at any scale the
#: simulation has -- a length of 1e-13 m, a speed of 1e-13 m/s).
TINY = 1e-12
#: The largest magnitude accepted before a field's own range (beyond: overflow in products).
HUGE = 1e15
#: Seeds: the results store keeps them as SQLite INTEGERs (signed 64 bit).
MAX_SEED = 2**63 - 1


def shown(value: Any) -> str:
    """``repr`` of a value for a message, short for integers of many digits."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"an integer of {len(str(abs(value)))} digits"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def is_real(value: Any) -> bool:
    """True for a number (not a bool) that is a finite float and 0 or at least :data:`TINY` in
    magnitude (no upper bound: fields check their own ranges, with their own message)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        number = float(value)
    except OverflowError:
        return False
    return math.isfinite(number) and (number == 0.0 or abs(number) >= TINY)


def real(value: Any, what: str, *, minimum: Optional[float] = None,
         maximum: Optional[float] = None, positive: bool = False) -> float:
    """``value`` as a finite float; ``ValueError`` naming ``what`` when it is not a number, not
    finite, beyond :data:`HUGE`, non-zero below :data:`TINY`, or outside [minimum, maximum]
    (``positive``: > 0)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{what} must be a number, got {shown(value)}")
    if isinstance(value, int) and abs(value) > HUGE:
        raise ValueError(f"{what} must be at most {HUGE:g} in magnitude, got {shown(value)}")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{what} must be a number, got {shown(value)}")
    if abs(number) > HUGE:
        raise ValueError(f"{what} must be at most {HUGE:g} in magnitude, got {number:g}")
    if number != 0.0 and abs(number) < TINY:
        raise ValueError(f"{what} must be 0 or at least {TINY:g} in magnitude, got {number:g}")
    if positive and number <= 0:
        raise ValueError(f"{what} must be positive, got {number:g}")
    if minimum is not None and number < minimum:
        raise ValueError(f"{what} must be >= {minimum:g}, got {number:g}")
    if maximum is not None and number > maximum:
        raise ValueError(f"{what} must be <= {maximum:g}, got {number:g}")
    return number


def integer(value: Any, what: str, *, minimum: Optional[int] = None,
            maximum: Optional[int] = None) -> int:
    """``value`` as an int (a float that is whole is accepted); ``ValueError`` naming ``what``
    when it is not one or outside [minimum, maximum]."""
    if isinstance(value, float) and math.isfinite(value) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{what} must be an integer, got {shown(value)}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{what} must be >= {minimum}, got {shown(value)}")
    if maximum is not None and value > maximum:
        raise ValueError(f"{what} must be <= {maximum}, got {shown(value)}")
    return value


def seed(value: Any, what: str = "seed") -> int:
    """A seed: an integer in 0 .. 2**63 - 1 (what the store and numpy's generators hold)."""
    return integer(value, what, minimum=0, maximum=MAX_SEED)
