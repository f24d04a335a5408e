"""What `validate` prints and the report's model section shows about a driveline, as data:
its DOFs, what each rigidly carries, its couplings described with units, its notes and roles."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..model.elements import Damper, GearMesh, LinearMesh, Linkage, Shaft, Tyre, Weld

if TYPE_CHECKING:
    from ..analysis.validation import Validation
    from ..config import LoadedConfig
    from ..model import Network, System
    from .model_report import ModelFacts


def model_facts(loaded: LoadedConfig, network: Network, system: System) -> ModelFacts:
    """What `validate` prints about ``network`` (assembled as ``system``), as data."""
    from .model_report import ModelFacts

    engine = system.roles.get("engine")  # no role: no reference, never the first DOF
    labels = {i.name: i.label for i in network.inertias}
    ratios = ratio_column(system, engine) if engine else np.full(system.size, np.nan)
    engine = engine or "(no engine role: network.roles.engine)"
    members, held = _carried_nodes(system)  # held: at rest by the constraints (braked)
    dofs = tuple(
        (
            d,
            labels.get(d, ""),
            float(system.M[k, k]),
            float(ratios[k]),
            ", ".join(m for m in members[d] if m != d),
        )
        for k, d in enumerate(system.dofs)
    )
    notes = tuple(network.notes)
    if held:
        notes += (f"held at rest by the constraints (braked): {', '.join(held)}",)
    if not any(n.startswith("power path") for n in notes):  # a network: the schematic's row
        from .plots.gearset_glyphs import display_network, gear_sets
        from .plots.schematic import power_path

        sets = gear_sets(network)  # the schematic draws each gear set as one glyph
        shown = {s.node: f"[{s.kind} {s.label}]".replace(" ]", "]") for s in sets}
        row = power_path(display_network(network, sets) if sets else network)
        notes += (f"power path (the schematic's row): {' – '.join(shown.get(n, n) for n in row)}",)
    spec = loaded.config.engine
    return ModelFacts(
        name=loaded.name,
        description=loaded.config.description or "",
        config=str(loaded.path),
        engaged=None,
        reference=engine,
        parts=len(system.components()),
        dofs=dofs,
        couplings=tuple(coupling_rows(network)),
        notes=notes,
        roles=dict(network.roles),
        warnings=tuple(str(w) for w in loaded.warnings),
        engine={"idle_rpm": spec.idle_rpm, "max_rpm": spec.max_rpm} if spec else {},
    )


def _carried_nodes(system: System) -> tuple[dict[str, list[str]], list[str]]:
    """The nodes each DOF carries (a node goes to the first DOF of its row of T), and the nodes
    that move with no DOF (clamped to ground, or held at rest by the constraints)."""
    members: dict[str, list[str]] = {d: [] for d in system.dofs}
    still: list[str] = []
    for node, row in zip(system.nodes, system.T, strict=True):
        moving = np.flatnonzero(row)
        if moving.size:
            members[system.dofs[int(moving[0])]].append(node)
        else:
            still.append(node)
    return members, still


def coupling_row(c: Any) -> tuple[str, str, str, str, str, str]:
    """(name, type, end a, end b, value with units, group) of one coupling: what `validate` and
    the report's model section print about it."""
    damping = getattr(c, "damping", 0.0)
    if isinstance(c, Damper):
        kind, value = "damper", f"c = {c.damping:g} N·m·s/rad"
    elif isinstance(c, Tyre):
        kind, value = (
            "tyre",
            (
                f"k = {c.stiffness:g} N·m/rad in series with c = C_x·r²/v = "
                f"{c.slip_stiffness:g}·{c.radius:g}²/{c.speed:g} = {c.slip_damping:g} N·m·s/rad"
            ),
        )
    elif isinstance(c, Shaft):
        kind, value = "shaft", f"k = {c.stiffness:g} N·m/rad"
        if c.inertia > 0.0:
            kind = "shaft element"
            value += f", own inertia {c.inertia:g} kg·m² ({c.mass} mass)"
        elif c.curve is not None:
            kind = "staged"
            value += f" (tangent; {c.curve.size} stages)"
        if damping:
            value += f", c = {damping:g} N·m·s/rad"
    elif isinstance(c, GearMesh):
        kind = "mesh (co-rotating)" if c.internal else "mesh"  # internal, or stated co_rotating
        stiff = "rigid" if c.rigid else f"k = {c.stiffness:g} N/m"
        value = f"R = {c.radius_a * 1e3:g}/{c.radius_b * 1e3:g} mm, {stiff}"
        if damping:
            value += f", c = {damping:g} N·s/m"
    elif isinstance(c, Weld):
        kind, value = "weld", "rigid"
    elif isinstance(c, Linkage | LinearMesh):  # a gear set's mesh on three nodes: Σ aᵢ·θᵢ
        terms = " ".join(f"{v:+.6g}·θ_{n}" for n, v in zip(c.nodes, c.coefficients, strict=True))
        rigid = isinstance(c, Linkage)
        kind = "constraint" if rigid else "planet mesh"
        value = f"{terms} = 0" if rigid else f"k = {c.stiffness:g} N/m on δ = {terms}"
        return c.name, kind, c.a, " - ".join(c.nodes[1:]), value, c.group
    else:  # an element this report does not know yet: named, not described
        kind, value = type(c).__name__.lower(), "-"
    return c.name, kind, c.a, c.b, value, getattr(c, "group", "")


def coupling_rows(network: Network) -> list[tuple[str, str, str, str, str, str]]:
    """:func:`coupling_row` of every coupling, each gear set's meshes in one row (its members
    by role, its planets or spiders, its mesh stiffnesses): a planetary reads as a planetary,
    not as 2N constraints."""
    from .plots.gearset_glyphs import gear_sets

    sets = gear_sets(network)
    owner = {name: s for s in sets for name in s.couplings}
    by_name = {c.name: c for c in network.couplings}
    rows, done = [], set()
    for c in network.couplings:
        view = owner.get(c.name)
        if view is None:
            rows.append(coupling_row(c))
            continue
        if view.node in done:
            continue
        done.add(view.node)
        meshes = [by_name[n] for n in view.couplings]
        what = "planets" if view.kind == "planetary" else "spiders"
        value = f"{len(view.inner)} {what} ({view.inner[0]} … {view.inner[-1]}), "
        if view.rigid:
            value += f"{len(meshes)} rigid mesh constraints"
        else:
            ks = ", ".join(f"{k:g}" for k in dict.fromkeys(m.stiffness for m in meshes))
            value += f"{len(meshes)} meshes, k = {ks} N/m"
            lash = sorted({m.backlash for m in meshes if m.backlash > 0.0})
            if lash:
                value += f", backlash {', '.join(f'{b * 1e3:g}' for b in lash)} mm"
        members = ", ".join(f"{role}: {member}" for role, member in view.members)
        kind = f"{view.kind} ({'rigid' if view.rigid else 'flexible'})"
        rows.append((view.label or view.kind, kind, members, "", value, view.label))
    return rows


def ratio_column(system: System, reference: str) -> np.ndarray:
    """Speed ratios to ``reference`` for the validate table: :func:`kinematic_ratios`, and in a
    part with several rigid-body motions (a power split) its first motion as printed below the
    table, the DOFs at rest in it at 0 (kinematic_ratios keeps 1 there, for referred shapes)."""
    from ..analysis import kinematic_ratios
    from ..analysis.modal import motion_basis

    ratios = kinematic_ratios(system, reference)
    basis = motion_basis(system, reference)
    if basis.shape[1] > 1:
        part = np.any(np.abs(basis) > 1e-12, axis=1)
        ratios = np.where(part, basis[:, 0], ratios)
    return ratios


def mass_header(network: Network, system: System) -> str:
    """The validate table's mass column: 'inertia' for a diagonal M; otherwise M_ii with what
    couples it, the consistent mass of distributed shafts (Friswell et al. 2010, §5.2) and/or
    the inertia the kinematic constraints tie to each DOF (TᵀMT of the gear sets)."""
    if system.diagonal_mass:
        return "inertia [kg·m²]"
    why = []
    if any(
        isinstance(c, Shaft) and c.inertia > 0.0 and c.mass == "consistent"
        for c in network.couplings
    ):
        why.append("consistent mass")
    if any(isinstance(c, Linkage) for c in network.couplings):
        why.append("gear-set constraints: TᵀMT")
    return f"M_ii [kg·m²] ({', '.join(why) or 'coupled mass'})"


def validation(loaded: LoadedConfig, network: Network, system: System) -> Validation:
    """What `validate` prints about ``network`` (assembled as ``system``), as data: the nodes
    each DOF carries rigidly (a node that moves with none is clamped to ground), speed ratios
    to the engine DOF, the couplings described, and the notes on ground, damping to ground,
    the rigid-body motions of a power split (:func:`~..analysis.modal.motion_basis`) and roles."""
    from ..analysis.modal import motion_basis
    from ..analysis.validation import Validation
    from ..model.loops import what_holds

    members, clamped = _carried_nodes(system)
    labels = {i.name: i.label for i in network.inertias}
    engine = system.roles.get("engine")  # no role: no speed ratios, never the first DOF
    parts = len(system.components())
    rigid = system.rigid_modes.shape[1]
    rows = coupling_rows(network)
    notes = list(network.notes)
    if clamped:
        notes.append(f"clamped to ground: {', '.join(clamped)}")
    drag = [f"{i.name}: c = {i.damping:g} N·m·s/rad" for i in network.inertias if i.damping]
    if drag:
        notes.append(f"absolute damping (to ground): {'; '.join(drag)}")
    basis = motion_basis(system, engine) if engine else np.zeros((system.size, 0))
    if not engine:
        notes.append(
            "speed ratios: the model has no 'engine' role; set network.roles.engine to the DOF "
            "the engine (or motor) torque acts on"
        )
    if basis.shape[1] > 1:  # a power split: the ratio column shows motion 1
        notes.append(f"{basis.shape[1]} rigid-body motions of {engine}'s part, speed ratios:")
        for j, col in enumerate(basis.T, start=1):
            ratios = ", ".join(f"{d} {v:.6g}" for d, v in zip(system.dofs, col, strict=True))
            notes.append(f"  motion {j}: {ratios}")
    notes.append(f"roles: {', '.join(f'{k} = {v}' for k, v in network.roles.items() if v)}")
    return Validation(
        source=str(loaded.path),
        warnings=len(loaded.warnings),
        dofs=tuple(system.dofs),
        labels=tuple(labels[d] for d in system.dofs),
        inertia=np.diag(system.M),
        diagonal_mass=bool(system.diagonal_mass),
        reference=engine or "(no engine role)",
        ratios=np.asarray(ratio_column(system, engine)) if engine else np.full(system.size, np.nan),
        carries=tuple(", ".join(m for m in members[d] if m != d) or "-" for d in system.dofs),
        parts=parts,
        rigid=rigid,
        held=what_holds(network) if rigid < parts else "",
        couplings=tuple((r[0], r[1], f"{r[2]} - {r[3]}" if r[3] else r[2], r[4]) for r in rows),
        notes=tuple(notes),
        mass_label=mass_header(network, system),
        motions=int(basis.shape[1]),
    )
