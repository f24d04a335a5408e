"""The solver of a study's variants: assembly, or the default reduction."""

from __future__ import annotations

from collections.abc import Callable

from ..api import solve_network
from ..config import LoadedConfig
from ..model import Network, System


def solver(loaded: LoadedConfig, reduced: bool) -> Callable[[Network], System]:
    """Network → System: assembly, or the default reduction (paper Eqs 20-28) for ``--reduced``;
    a model error becomes a ConfigError at the config's field (:func:`~..api.solve_network`)."""
    return lambda network: solve_network(loaded, network, reduced)
