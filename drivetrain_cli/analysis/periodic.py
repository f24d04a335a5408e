"""The common period of a set of orders: the base order b [per rev] of which every order is a
whole multiple, o_i = k_i·b. A forcing of those orders repeats every 1/b revolutions, the
period a harmonic balance expands in and a steady time run measures over."""

from __future__ import annotations

from collections.abc import Sequence

from ..errors import ModelError

MAX_MULTIPLE = 60
"""The largest multiple k = o_max/b [-] a base may need (the harmonic balance's limit on H)."""


def common_base(orders: Sequence[float], limit: int = MAX_MULTIPLE, what: str = "orders") -> float:
    """The largest b [per rev] with every order a whole multiple of it and max(order)/b <=
    ``limit``: b = min(order)/m for the smallest m = 1, 2, … that divides every order to 1e-9
    of a multiple. None exists (orders of irrational or fine ratio, such as a source behind a
    gear ratio of 3.4177) → a ModelError naming the orders (``what``) and the limit."""
    values = sorted({float(o) for o in orders})
    if not values or values[0] <= 0.0:
        raise ModelError(f"no positive {what} to take a common period from, got {list(orders)}")
    low, high = values[0], values[-1]
    for m in range(1, limit + 1):
        base = low / m
        if high / base > limit + 1e-9:
            break
        if all(abs(o / base - round(o / base)) <= 1e-9 * (o / base) for o in values):
            return base
    raise ModelError(
        f"the {what} {', '.join(f'{o:.6g}' for o in values)} have no common base order b with "
        f"every one a whole multiple k·b, k <= {limit}: a periodic steady state needs one "
        "(give orders with a common divisor, or fewer of them)"
    )


def response_harmonic(base: float, preferred: float) -> int:
    """The harmonic k of ``base`` whose amplitude a result reports: ``preferred`` [per rev]
    (the firing order, or the sources' strongest order) if it is a whole multiple of the base,
    else the base itself (k = 1)."""
    k = round(preferred / base)
    return k if k >= 1 and abs(preferred / base - k) <= 1e-9 * k else 1
