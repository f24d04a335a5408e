"""The studies of a :class:`~drivetrain_cli.api.Driveline` (clutch sweep, Campbell, orders,
checks, gears, sweeps, sensitivity, tolerance, compare, simulate).

Each method uses only the Driveline's ``name``, ``loaded``, ``config``, ``settings``,
``network``, ``system``, ``damping``, ``frequencies()``, ``modes()`` and ``variant(...)``.
"""

from __future__ import annotations


class StudiesMixin:
    """Study methods of :class:`~drivetrain_cli.api.Driveline`; each returns a results object."""
