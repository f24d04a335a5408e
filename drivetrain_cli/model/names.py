"""The rules for names, one definition for a config file and a network built in code.

A name is shown in tables, file names, CSV cells, UFF ID lines and reports: it must be one
printable line that no spreadsheet reads as a formula. The loader applies these patterns to a
config's ``name:`` and DOF names; :func:`check_names` applies them to a :class:`Network` built
in code (``Driveline.from_network``). Free texts (labels, groups, descriptions) are not held to
a pattern: every writer escapes them for its format (``report/text.py``).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from ..errors import ModelError

if TYPE_CHECKING:
    from .network import Network

MODEL_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_ .+-]{0,79}$"
"""A model name: starts with a letter, digit or underscore, at most 80 characters."""

DOF_NAME = r"^[A-Za-z_][A-Za-z0-9_.-]*$"
"""A DOF name: an identifier that may hold dots and hyphens (``shaft.3``, ``hub-2``)."""

_TAG = re.compile(r" \([A-Za-z0-9 ,]+\)$")
"""A variant's tag after the name (``paper (DMF, reduced)``, model/network.py ``tagged``)."""


def check_names(network: Network) -> None:
    """A :class:`ModelError` naming the first model or DOF name the loader would refuse."""
    base = _TAG.sub("", network.name)
    if not re.match(MODEL_NAME, base):
        raise ModelError(
            f"network name {_shown(network.name)} is not allowed: it must match {MODEL_NAME} "
            "(a letter, digit or underscore first; letters, digits, spaces and _ . + - after; at "
            "most 80 characters)"
        )
    for inertia in network.inertias:
        if not re.match(DOF_NAME, inertia.name):
            raise ModelError(
                f"DOF name {_shown(inertia.name)} is not allowed: it must match {DOF_NAME} "
                "(a letter or underscore first; letters, digits and _ . - after)"
            )


def _shown(name: str, limit: int = 60) -> str:
    """``name`` quoted for a message, cut to ``limit`` characters."""
    return repr(name if len(name) <= limit else name[:limit] + "…")
