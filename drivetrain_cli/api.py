"""The Python API: a driveline, its variants and its analyses, each returning a results object.

>>> import drivetrain_cli as dt
>>> d = dt.load("configs/rwd_propshaft.yaml")           # doctest: +SKIP
>>> d.variant(engaged=2).modes().table()                 # doctest: +SKIP

A :class:`Driveline` is a loaded config (or a network built in code) and one choice of variant
(:class:`Variant`: engaged gear, DMF, reduced model). Variants made by :meth:`Driveline.variant`
share one cache, so each variant's network, system and modes are computed once. Every analysis
uses the config's own damping (``damping:``), frequency grid (``frf:``) and engine unless an
argument overrides it. The CLI runs its commands through this class, so the two cannot disagree.

This module does no I/O beyond reading the config; it never imports the CLI.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .api_studies import StudiesMixin
from .config import LoadedConfig, loaded_from_data
from .config import load as load_config
from .config.loader import locate_model_error
from .config.schema import FrfSpec
from .errors import ConfigError, ModelError
from .model import Network, System, assemble

if TYPE_CHECKING:
    from .analysis import Damping, FrequencyResponse, ModalResult
    from .analysis.compare import DmfComparison, ReductionComparison
    from .analysis.reduction import Reduction


@dataclass(frozen=True)
class Variant:
    """One model variant of a driveline.

    engaged : the engaged gear ('1'.., 'R', 'N'), None for the config's own. dmf : the config's
    dual-mass flywheel replaces the flywheel. reduced : the default reduction (paper Eqs 20-28)
    to the DOFs the roles name.
    """

    engaged: str | None = None
    dmf: bool = False
    reduced: bool = False


class _Keep:
    """The default of :meth:`Driveline.variant`'s arguments: keep this setting as it is."""

    def __repr__(self) -> str:
        return "KEEP"


KEEP: Any = _Keep()


def _gear(engaged: object) -> str | None:
    """``engaged`` as the config writes it: 2 and '2' are one gear; None is the config's."""
    if isinstance(engaged, bool) or not isinstance(engaged, str | int | None):
        raise ConfigError(f"engaged must be a gear number, 'R' or 'N', got {engaged!r}")
    return None if engaged is None else str(engaged)


class _Cache:
    """Networks, systems, modes and reductions of the variants of one driveline."""

    def __init__(self) -> None:
        self.networks: dict[tuple[str | None, bool], Network] = {}
        self.systems: dict[Variant, System] = {}
        self.modes: dict[tuple[Variant, int | None], ModalResult] = {}
        self.reductions: dict[tuple, Reduction] = {}


def config_damping(loaded: LoadedConfig) -> Damping:
    """The damping model of the config's ``damping:`` section (paper Eq 29: 5 % modal)."""
    from .analysis import ModalDamping, RayleighDamping

    spec = loaded.config.damping
    if spec.rayleigh is not None:
        return RayleighDamping(spec.rayleigh.alpha, spec.rayleigh.beta)
    if isinstance(spec.modal, list):
        return ModalDamping(tuple(spec.modal))
    return ModalDamping((spec.modal if spec.modal is not None else 0.0,))


def modal_damping(zeta: float | Damping) -> Damping:
    """A damping model from one modal ratio ζ [-] in [0, 1), or the model given."""
    from .analysis import ModalDamping

    if not isinstance(zeta, int | float):
        return zeta
    if not 0.0 <= zeta < 1.0:
        raise ModelError(f"damping must be a modal damping ratio in [0, 1), got {zeta:g}")
    return ModalDamping((float(zeta),))


def assemble_at(loaded: LoadedConfig | None, network: Network) -> System:
    """:func:`~drivetrain_cli.model.assemble`, a model error pointing at the config's field."""
    try:
        return assemble(network)
    except ModelError as exc:
        if loaded is None:
            raise
        raise locate_model_error(loaded, exc) from None


def reduction_error(loaded: LoadedConfig | None, network: Network, exc: ModelError) -> Exception:
    """Why the default reduction of ``network`` (the DOFs its roles name) cannot be made."""
    from .analysis.reduction import KEEP_ROLES, default_keep

    keep = default_keep(network)
    named = ", ".join(keep) or "none"
    why = "at least two are needed" if len(keep) < 2 else f"reducing to them fails ({exc})"
    message = (
        f"--reduced keeps the DOFs named by the roles ({', '.join(KEEP_ROLES)}); this "
        f"model's roles name {named}, and {why}. --reduced has no --keep or --method: "
        "name the DOFs to keep in the roles, or use `drivetrain reduce --keep A --keep B "
        "--method guyan` (Driveline.reduce(keep=..., method=...))"
    )
    if loaded is None:
        return ModelError(message)
    field = "network.roles" if loaded.config.network is not None else None
    return loaded.locate(ConfigError(message, field=field))


def solve_network(loaded: LoadedConfig | None, network: Network, reduced: bool) -> System:
    """Network → System: its assembly, or for ``reduced`` its default reduction (paper
    Eqs 20-28); errors point at the config's fields."""
    from .analysis.reduction import reduce_network

    system = assemble_at(loaded, network)
    if not reduced:
        return system
    try:
        return reduce_network(network).reduced
    except ModelError as exc:
        raise reduction_error(loaded, network, exc) from None


def system_frf(
    system: System,
    modal: ModalResult,
    spec: FrfSpec,
    damping: Damping,
    grid: np.ndarray,
    excite: str | None = None,
    responses: Sequence[str] | None = None,
    resonances: bool = False,
) -> FrequencyResponse:
    """The FRF the ``frf:`` section ``spec`` asks for, names given here overriding it
    (:meth:`Driveline.frf`); ``modal`` holds every mode of ``system``."""
    from .analysis import frequency_response

    default = spec.excite or system.roles.get("engine") or system.dofs[0]
    # the config's names were written for the base driveline: they follow a variant (the
    # flywheel f is fa with a DMF); names given here are taken as they are
    exc = system.resolve(default) if excite is None else excite
    names = list(responses or ()) or [system.resolve(r) for r in spec.responses or system.dofs]
    for r in [exc, *names]:
        system.index(r)
    if resonances:
        f_n = modal.frequencies_hz[modal.n_rigid :]
        grid = np.union1d(grid, f_n[(f_n > grid[0]) & (f_n < grid[-1])])
    return frequency_response(modal, grid, exc, damping, responses=names)


def kept_responses(spec: FrfSpec, reduced: System) -> list[str]:
    """The ``frf:`` responses a reduced model keeps (names resolved through the variant), else
    its first three DOFs: the mobilities the reduction figure draws."""
    kept = reduced.dofs
    wanted = [reduced.resolve(r) for r in spec.responses or kept[:3]]
    return [r for r in wanted if r in kept] or list(kept[:3])


class Driveline(StudiesMixin):
    """A driveline and one of its variants, with the analyses the CLI runs.

    Make one with :meth:`from_yaml`, :meth:`from_dict` or :meth:`from_network` (or
    :func:`drivetrain_cli.load`); ``Driveline(loaded)`` wraps a :class:`LoadedConfig`.
    """

    def __init__(
        self,
        loaded: LoadedConfig | None = None,
        settings: Variant = Variant(),
        *,
        network: Network | None = None,
        damping: float | Damping = 0.05,
        _cache: _Cache | None = None,
    ) -> None:
        if (loaded is None) == (network is None):
            raise ModelError("a Driveline needs exactly one of a loaded config and a network")
        self._loaded = loaded
        self._base_network = network
        self._damping = None if loaded is not None else modal_damping(damping)
        self._settings = settings
        self._cache = _cache or _Cache()

    # --- construction ------------------------------------------------------------------------

    @classmethod
    def from_yaml(cls, path: str | Path) -> Driveline:
        """Read and validate a config file (errors name file, line and field)."""
        return cls(load_config(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], name: str = "config") -> Driveline:
        """Validate plain data exactly as a file would be; errors name ``name`` and the field."""
        return cls(loaded_from_data(data, name))

    @classmethod
    def from_network(cls, network: Network, damping: float | Damping = 0.05) -> Driveline:
        """A network built in code; ``damping`` is a modal ratio [-] for every mode, or a model.

        It has no config: the grid is the schema's default ``frf:`` band, and there is no gear
        to engage nor DMF to fit. Its model and DOF names must be ones a config may hold
        (:mod:`drivetrain_cli.model.names`), else a :class:`ModelError` names the first.
        """
        from .model.names import check_names

        check_names(network)
        return cls(network=network, damping=damping)

    def variant(
        self, engaged: str | int | None = KEEP, dmf: bool = KEEP, reduced: bool = KEEP
    ) -> Driveline:
        """This driveline with some settings changed (the others kept), sharing the cache.

        engaged : gear as 2 or '2', 'R', 'N'; None for the config's own gear.
        """
        s = self._settings
        settings = Variant(
            s.engaged if engaged is KEEP else _gear(engaged),
            s.dmf if dmf is KEEP else bool(dmf),
            s.reduced if reduced is KEEP else bool(reduced),
        )
        other = Driveline(self._loaded, settings, network=self._base_network, _cache=self._cache)
        other._damping = self._damping
        other.network  # noqa: B018 -- a gear or DMF the config lacks fails here, not later
        return other

    # --- what it is --------------------------------------------------------------------------

    @property
    def name(self) -> str:
        """The config's (or the network's) name."""
        return self._loaded.name if self._loaded is not None else self._base_network.name  # type: ignore[union-attr]

    @property
    def loaded(self) -> LoadedConfig | None:
        """The validated config with its file and lines; None for a network built in code."""
        return self._loaded

    @property
    def config(self) -> Any:
        """The validated config (:class:`~drivetrain_cli.config.DrivetrainConfig`), or None."""
        return None if self._loaded is None else self._loaded.config

    @property
    def settings(self) -> Variant:
        """Which variant this is: engaged gear, DMF, reduced."""
        return self._settings

    @property
    def network(self) -> Network:
        """The variant's network (before any reduction)."""
        key = (self._settings.engaged, self._settings.dmf)
        cache = self._cache.networks
        if key not in cache:
            if self._loaded is not None:
                cache[key] = self._loaded.network(dmf=key[1], engaged=key[0])
            elif key != (None, False):
                raise ModelError(
                    f"{self.name}: a network built in code has no gear to engage nor DMF to "
                    "fit; build the variant's network and use Driveline.from_network"
                )
            else:
                cache[key] = self._base_network  # type: ignore[assignment]
        return cache[key]

    @property
    def system(self) -> System:
        """The variant's assembled system, or its default reduction when ``reduced``."""
        key = self._settings
        if key not in self._cache.systems:
            self._cache.systems[key] = self._reduced() if key.reduced else self._assembled()
        return self._cache.systems[key]

    @property
    def damping(self) -> Damping:
        """The config's damping model (``damping:``), or the one given to :meth:`from_network`."""
        if self._loaded is None:
            return self._damping  # type: ignore[return-value]
        return config_damping(self._loaded)

    def frequencies(self, frequencies_hz: Sequence[float] | np.ndarray | None = None) -> np.ndarray:
        """(f,) the grid [Hz]: ``frequencies_hz`` as given, else the config's ``frf:`` band."""
        from .analysis import frequency_grid

        if frequencies_hz is not None:
            grid = np.asarray(frequencies_hz, dtype=float)
            if grid.ndim != 1 or grid.size < 1 or not np.all(np.isfinite(grid)):
                raise ModelError("frequencies_hz must be a 1-D array of finite frequencies [Hz]")
            return grid
        spec = self._frf_spec
        return frequency_grid(spec.fmin, spec.fmax, spec.points, spec.log)

    def reduction(self, keep: Sequence[str] | None = None, method: str = "lumped") -> Reduction:
        """:func:`~drivetrain_cli.analysis.reduction.reduce_network` of the variant's network
        to ``keep`` (default: the DOFs the roles name) by ``method`` (paper Eqs 20-28)."""
        from .analysis.reduction import reduce_network

        s = self._settings
        key = (s.engaged, s.dmf, None if keep is None else tuple(keep), method)
        if key not in self._cache.reductions:
            self._cache.reductions[key] = reduce_network(self.network, key[2], method)
        return self._cache.reductions[key]

    def _assembled(self) -> System:
        return assemble_at(self._loaded, self.network)

    def _reduced(self) -> System:
        """The default reduction, or why it cannot be made, in terms of the roles."""
        self.variant(reduced=False).system  # noqa: B018 -- assembly errors at their field
        try:
            return self.reduction().reduced
        except ModelError as exc:
            raise reduction_error(self._loaded, self.network, exc) from None

    @property
    def _frf_spec(self) -> FrfSpec:
        return self.config.frf if self._loaded is not None else FrfSpec()

    # --- analyses ----------------------------------------------------------------------------

    def modes(self, n_modes: int | None = None, refer_to: str | None = None) -> ModalResult:
        """Natural frequencies and mode shapes (paper Eqs 1-19); the lowest ``n_modes`` only
        if given; tables and JSON show shapes referred to ``refer_to``'s shaft if given."""
        from .analysis import solve_modes

        system = self.system
        if n_modes is not None and n_modes >= system.size:
            n_modes = None  # every mode: the cached full solution
        key = (self._settings, n_modes)
        if key not in self._cache.modes:
            try:
                self._cache.modes[key] = solve_modes(system, n_modes)
            except ModelError as exc:  # a badly scaled model: point at the stiffness
                if self._loaded is None:
                    raise
                raise locate_model_error(self._loaded, exc) from None
        modal = self._cache.modes[key]
        if refer_to is not None:
            system.index(refer_to)
            modal = replace(modal, refer_to=refer_to)
        return modal

    def frf(
        self,
        frequencies_hz: Sequence[float] | np.ndarray | None = None,
        excite: str | None = None,
        responses: Sequence[str] | None = None,
        damping: float | Damping | None = None,
        resonances: bool = False,
    ) -> FrequencyResponse:
        """Response to a unit harmonic torque at ``excite`` (paper Eqs 29-32).

        Defaults: the config's ``frf:`` grid, excitation (else the engine role) and responses
        (else every DOF), the config's damping. Names from the config follow the variant (the
        flywheel becomes the DMF primary); names given here are taken as they are.
        ``resonances`` adds the elastic natural frequencies inside the band to the grid, so a
        lightly damped peak is not under-read between two samples.
        """
        model = self.damping if damping is None else modal_damping(damping)
        grid = self.frequencies(frequencies_hz)
        return system_frf(
            self.system, self.modes(), self._frf_spec, model, grid, excite, responses, resonances
        )

    def reduce(
        self,
        keep: Sequence[str] | None = None,
        method: str = "lumped",
        frequencies_hz: Sequence[float] | np.ndarray | None = None,
    ) -> ReductionComparison:
        """The variant's full model against its reduction to ``keep`` by ``method``
        (paper Eqs 20-28, Table 4, Figs 4-5), on the config's grid and damping."""
        from .analysis.compare import compare_reduction

        reduction = self.reduction(keep, method)
        grid = self.frequencies(frequencies_hz)
        shown = kept_responses(self._frf_spec, reduction.reduced)
        return compare_reduction(reduction, grid, self.damping, responses=shown)

    def dmf(
        self,
        at_hz: float | None = None,
        frequencies_hz: Sequence[float] | np.ndarray | None = None,
    ) -> DmfComparison:
        """Single- against dual-mass flywheel of this variant's gear and model (paper Sec 3.3,
        Table 5, Figs 7-8); ``at_hz`` defaults to the firing frequency at the config's first
        operating speed."""
        from .analysis.compare import compare_dmf, dmf_split

        at = self._firing_hz() if at_hz is None else float(at_hz)
        smf, dmf_ = self.variant(dmf=False), self.variant(dmf=True)
        return compare_dmf(
            smf.modes(),
            dmf_.modes(),
            self.frequencies(frequencies_hz),
            at,
            damping=self.damping,
            reduced=self._settings.reduced,
            split=dmf_split(smf.network, dmf_.network),
        )

    def _firing_hz(self) -> float:
        """Firing frequency [Hz] at the config's first operating speed (paper Sec 3.1)."""
        from .analysis.orders import firing_order, order_frequency

        engine = self.config.engine if self._loaded is not None else None
        if engine is None or not engine.operating_rpm:
            raise ConfigError(
                "no 'engine:' section with operating_rpm to take the firing frequency from; "
                "give at_hz",
                file=None if self._loaded is None else self._loaded.path,
                field="engine",
            )
        order = firing_order(engine.cylinders, engine.strokes)
        return float(order_frequency(order, engine.operating_rpm[0]))

    def __repr__(self) -> str:
        s = self._settings
        tags = [f"gear {s.engaged}" if s.engaged else "", "DMF" if s.dmf else ""]
        tags.append("reduced" if s.reduced else "")
        shown = ", ".join(t for t in tags if t)
        return f"<Driveline {self.name!r}{f' ({shown})' if shown else ''}>"


def load(path: str | Path) -> Driveline:
    """:meth:`Driveline.from_yaml`: read and validate a config file."""
    return Driveline.from_yaml(path)


__all__ = [
    "KEEP",
    "Driveline",
    "Variant",
    "assemble_at",
    "config_damping",
    "kept_responses",
    "load",
    "solve_network",
    "system_frf",
]
