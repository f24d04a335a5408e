"""Config -> :class:`Network`. The manual-transmission template compiles into the general network.

Reading of the paper (Yoon & Lee 2013, Fig 1, Eqs 2-19): each gear pair has a wheel fixed to one
shaft and a loose wheel on the other; the engaged gear's synchronizer welds its loose wheel to its
shaft, and every other loose wheel is a DOF of its own, driven only through its mesh. Fixed
wheels are lumped into their shafts (Table 2 gives no inertia for them). The tire inertia is
lumped with the vehicle, I_v + I_t (Eq 3), and each axle is differential -k_j- CV joint -k_v-
vehicle (Eqs 11-12, 18-19).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Protocol

from ..errors import Arg, ConfigError, Message, ModelError
from ..model import GearMesh, Inertia, Network, Shaft, Weld
from ..model.absorbers import tuned_absorber, tuned_frequency_hz
from ..model.contact import with_contact_dampers
from ..model.elements import GROUND, Coupling, Damper, LinearMesh, ends_of
from ..model.loops import contradictory_loop
from ..model.variants import DmfPlan, clutch_of, flywheel_of, plan_dmf, split_flywheel
from .gearset_build import gearset_elements
from .network_elements import NetVehicle, road_load_coupling, vehicle_model
from .network_staged import NEUTRAL_GEARS, stage_curve, staged_note
from .schema import DMF, DrivetrainConfig, NetworkSpec, Transmission
from .schema_rwd import RwdTransmission
from .simulate import Simulate
from .switches import set_switches, split_engaged, switch_couplings
from .template_rwd import crank_part, rwd_network

NEUTRAL = {"N", "n", "neutral"}
REVERSE = {"R", "r", "reverse"}
SURGING = "axles / vehicle"


class DrivelineSections(Protocol):
    """The sections of a config that describe its driveline (a config, or its valid sections)."""

    @property
    def transmission(self) -> Transmission | RwdTransmission | None: ...
    @property
    def network(self) -> NetworkSpec | None: ...
    @property
    def dmf(self) -> DMF | None: ...


def build_network(config: DrivelineSections, name: str, *, dmf: bool = False) -> Network:
    """The network a config describes; ``dmf`` swaps in the dual-mass flywheel of ``dmf:``.

    Raises ConfigError with the field path (no file or line; the loader adds them).
    """
    if config.transmission is not None:
        network = transmission_network(config.transmission, name)
    else:
        assert config.network is not None
        network = general_network(config.network, name)
    return finish_network(config, network, dmf=dmf)


def finish_network(config: DrivelineSections, network: Network, *, dmf: bool = False) -> Network:
    """``network``, as compiled from the config's driveline section, with the DMF of ``dmf:``
    swapped in if ``dmf`` and the notes of its backlash."""
    spec = config.dmf
    if spec is not None:  # resolved on every build, so that load() checks the section
        plan = _dmf_plan(network, spec)
        if dmf:
            base = network.inertia(plan.replaced).inertia
            primary = spec.primary_inertia or base * (spec.primary_fraction or 0.0)
            secondary = spec.secondary_inertia or base * (spec.secondary_fraction or 0.0)
            curve = None if spec.stages is None else stage_curve(spec.stages, spec.preload)
            stiffness = spec.stiffness or curve.tangent_at(spec.operating_torque)  # type: ignore[union-attr]
            network = split_flywheel(
                network,
                plan,
                primary,
                secondary,
                stiffness,
                spec.clutch_stiffness,
                spec.damping,
                curve=curve,
            )
            if curve is not None:
                note = staged_note("dmf spring", curve, spec.operating_torque)
                network = replace(network, notes=(*network.notes, note))
    elif dmf:
        raise ConfigError(Message(Arg("dmf"), " needs a 'dmf:' section in the config"), field="dmf")
    lash = [
        c.name
        for c in network.couplings
        if isinstance(c, GearMesh | LinearMesh) and c.backlash > 0.0
    ]
    if lash:
        note = f"backlash on {', '.join(lash)}: the linear analyses ignore it (simulate uses it)"
        network = replace(network, notes=(*network.notes, note))
        network = _contact_dampers(network, getattr(config, "simulate", None))
    return network


def _contact_dampers(network: Network, simulate: Simulate | None) -> Network:
    """``network`` with the contact damper of ``simulate.contact_damping`` on each backlash
    mesh without damping of its own (:func:`~drivetrain_cli.model.contact.with_contact_dampers`),
    and a note that says so: every analysis, linear or in time, has the same mesh damping."""
    ratio = (simulate or Simulate()).contact_damping
    damped = with_contact_dampers(network, ratio)
    given = [
        f"{b.name} {b.damping:.4g} N·s/m"
        for a, b in zip(network.couplings, damped.couplings, strict=True)
        if isinstance(b, GearMesh) and a != b
    ]
    if not given:
        return damped
    note = (
        f"contact dampers 2·{ratio:g}·√(k·m_e) (simulate.contact_damping) on {', '.join(given)}: "
        "in every analysis, the mesh taken in contact"
    )
    return replace(damped, notes=(*damped.notes, note))


def _dmf_plan(network: Network, spec: DMF) -> DmfPlan:
    """Where the ``dmf:`` section puts the DMF, with the field to blame on a ConfigError."""
    try:
        replaced = flywheel_of(network, spec.replaces)
    except ModelError as exc:
        raise ConfigError(str(exc), field="dmf.replaces" if spec.replaces else "dmf") from None
    try:
        clutch_of(network, spec.clutch)
    except ModelError as exc:
        raise ConfigError(str(exc), field="dmf.clutch" if spec.clutch else "dmf") from None
    try:
        return plan_dmf(network, replaced, spec.clutch)
    except ModelError as exc:
        raise ConfigError(str(exc), field="dmf") from None


def gear_label(gear: str) -> str:
    """How a variant is named in messages: 'gear 2', 'reverse' or 'neutral'; with switches
    (``'2,lock=on'``) 'gear 2, lock=on'."""
    if "=" in gear:
        first, _, rest = gear.partition(",")
        if "=" in first:
            return gear.replace(",", ", ")
        return f"{gear_label(first)}, {rest.replace(',', ', ')}"
    if gear in NEUTRAL:
        return "neutral"
    return "reverse" if gear in REVERSE else f"gear {gear}"


def with_engaged(config: DrivetrainConfig, engaged: str) -> DrivetrainConfig:
    """``config`` in the engaged variant ``engaged`` (``GEAR,SWITCH=POSITION,...``, either part
    optional; :mod:`~drivetrain_cli.config.switches`): the gear and the switch positions set.
    ConfigError (no field) for a switch or position the network does not declare, or switches
    on a config without them."""
    gear, settings = split_engaged(engaged)
    if gear is not None:
        if config.transmission is not None:
            tm = config.transmission.model_copy(update={"engaged": gear})
            config = config.model_copy(update={"transmission": tm})
        elif config.network is not None and config.network.gears:
            net = config.network.model_copy(update={"engaged": gear})
            config = config.model_copy(update={"network": net})
        else:
            raise ConfigError(
                Message(
                    Arg("engaged"),
                    " needs a 'transmission:' config or a network with 'gears:' to engage gear ",
                    repr(gear),
                )
            )
    if settings:
        if config.network is None or not config.network.switches:
            raise ConfigError(
                f"engaged {engaged!r} sets switches, but the config declares no 'network.switches'"
            )
        switches = set_switches(config.network.switches, settings)
        net = config.network.model_copy(update={"switches": switches})
        config = config.model_copy(update={"network": net})
    return config


def engaged_gear(tm: Transmission | RwdTransmission, engaged: str | None = None) -> str:
    """Normalised engaged gear: a key of ``gears``, ``'R'`` or ``'N'``."""
    gear = tm.engaged if engaged is None else engaged
    if gear in NEUTRAL:
        return "N"
    if gear in REVERSE:
        if tm.reverse is None:
            raise ConfigError(
                "reverse is engaged but the transmission has no 'reverse' gear",
                field="transmission.engaged",
            )
        return "R"
    if gear not in tm.gears:
        allowed = ", ".join([*tm.gears, *(["R"] if tm.reverse else []), "N"])
        raise ConfigError(
            f"gear {gear!r} is not defined; allowed: {allowed}", field="transmission.engaged"
        )
    return gear


def transmission_network(
    tm: Transmission | RwdTransmission, name: str, engaged: str | None = None
) -> Network:
    """Compile the manual-transmission template (paper Fig 1) into a network; ``layout: rwd``
    compiles in :mod:`~drivetrain_cli.config.template_rwd`.

    DOF order for third gear follows paper Eq 2: f, h, i, o, loose wheels on the output shaft,
    reverse idler and wheel, loose wheels on the input shaft, d, jl, jr, v (after the crank
    ``e``, if given).
    """
    gear = engaged_gear(tm, engaged)
    if isinstance(tm, RwdTransmission):
        return rwd_network(tm, name, gear)
    shaft_node = {"input": "i", "output": "o"}
    inertias, crank, engine = crank_part(tm.crank)
    inertias += [
        Inertia("f", tm.flywheel.inertia, "flywheel"),
        Inertia("h", tm.clutch.hub_inertia, "clutch hub"),
        Inertia("i", tm.input_shaft.inertia, "input shaft"),
        Inertia("o", tm.output_shaft.inertia, "output shaft"),
    ]
    couplings: list[Coupling] = [
        *crank,
        Shaft("clutch", "f", "h", tm.clutch.stiffness, tm.clutch.damping, "clutch spring"),
        Shaft(
            "input shaft", "h", "i", tm.input_shaft.stiffness, tm.input_shaft.damping, "input shaft"
        ),
    ]
    fixed: list[Inertia] = []
    loose_by_shaft: dict[str, list[Inertia]] = {"output": [], "input": []}
    meshes: list[Coupling] = []
    loose_names: list[str] = []
    for key, pair in tm.gears.items():
        side = pair.loose_on
        other = "input" if side == "output" else "output"
        inertia = {"input": pair.input_inertia, "output": pair.output_inertia}
        loose = f"{shaft_node[side]}{key}"
        held = f"{shaft_node[other]}{key}"
        loose_inertia = Inertia(loose, inertia[side], f"gear {key} loose wheel")
        fixed.append(Inertia(held, inertia[other], f"gear {key} fixed wheel"))
        if key == gear:
            fixed.append(loose_inertia)
            couplings.append(Weld(f"synchro {key}", shaft_node[side], loose))
        else:
            loose_by_shaft[side].append(loose_inertia)
            loose_names.append(loose)
        couplings.append(Weld(f"fixed {key}", shaft_node[other], held))
        kg = pair.mesh_stiffness or tm.mesh_stiffness
        meshes.append(
            GearMesh(
                f"mesh {key}",
                f"i{key}",
                f"o{key}",
                *pair.radii,
                kg,
                group=f"mesh: {loose if key != gear else f'gear {key}'}",
                backlash=pair.backlash or 0.0,
            )
        )
    reverse_nodes: list[Inertia] = []
    if tm.reverse is not None:
        rv = tm.reverse
        side = rv.loose_on
        other = "input" if side == "output" else "output"
        inertia = {"input": rv.input_inertia, "output": rv.output_inertia}
        loose = f"{shaft_node[side]}r"
        held = f"{shaft_node[other]}r"
        loose_inertia = Inertia(loose, inertia[side], "reverse loose wheel")
        reverse_nodes.append(Inertia("ri", rv.idler_inertia, "reverse idler"))
        fixed.append(Inertia(held, inertia[other], "reverse fixed wheel"))
        if gear == "R":
            fixed.append(loose_inertia)
            couplings.append(Weld("synchro R", shaft_node[side], loose))
        else:
            reverse_nodes.append(loose_inertia)
            loose_names.append(loose)
        couplings.append(Weld("fixed R", shaft_node[other], held))
        kg = rv.mesh_stiffness or tm.mesh_stiffness
        meshes.append(
            GearMesh(
                "mesh R1",
                "ir",
                "ri",
                rv.input_radius,
                rv.idler_radius,
                kg,
                group="mesh: ri",
                backlash=rv.backlash or 0.0,
            )
        )
        meshes.append(
            GearMesh(
                "mesh R2",
                "ri",
                "or",
                rv.idler_radius,
                rv.output_radius,
                kg,
                group="mesh: ri" if gear == "R" else f"mesh: {loose}",
                backlash=rv.backlash or 0.0,
            )
        )
        if gear != "R":  # in reverse the idler carries the power
            loose_names.append("ri")
    inertias += loose_by_shaft["output"] + reverse_nodes + loose_by_shaft["input"]
    fd, left, right = tm.final_drive, tm.axles.left, tm.axles.right
    inertias += [
        Inertia("d", tm.differential.inertia, "differential"),
        Inertia("jl", left.joint_inertia, "left CV joint"),
        Inertia("jr", right.joint_inertia, "right CV joint"),
        Inertia("v", tm.vehicle.inertia, "vehicle"),
    ]
    fixed.append(Inertia("t", tm.vehicle.tire_inertia, "tires and rotors"))
    fixed.append(Inertia("od", 0.0, "final drive pinion"))
    couplings += meshes
    tyres = tm.vehicle.tyres  # flexible tyres: the drive shafts end at the wheels t
    if tyres is not None and not tm.vehicle.tire_inertia > 0.0:
        raise ConfigError(
            "flexible tyres need the wheels' inertia (tires and rotors) > 0 kg·m²",
            field="transmission.vehicle.tire_inertia",
        )
    wheel = "v" if tyres is None else "t"
    couplings += [
        Weld("tires", "v", "t") if tyres is None else tyres.model("t", "v"),
        Weld("pinion", "o", "od"),
        GearMesh(
            "final drive",
            "od",
            "d",
            fd.pinion_radius,
            fd.ring_radius,
            fd.mesh_stiffness,
            group="final drive",
        ),
        Shaft("left joint", "d", "jl", left.joint_stiffness, group=SURGING),
        Shaft("right joint", "d", "jr", right.joint_stiffness, group=SURGING),
        Shaft("left drive shaft", "jl", wheel, left.shaft_stiffness, group=SURGING),
        Shaft("right drive shaft", "jr", wheel, right.shaft_stiffness, group=SURGING),
    ]
    watch = []
    for key in tm.watch:
        if key not in tm.gears:
            raise ConfigError(f"watched gear {key!r} is not defined", field="transmission.watch")
        pair = tm.gears[key]
        if key != gear:
            watch.append(f"{shaft_node[pair.loose_on]}{key}")
    start = "e -crankshaft- f" if crank else "f"
    path = (
        "neutral: no gear carries power; input and output shafts turn freely"
        if gear == "N"
        else f"power path: {start} -clutch- h -k_i- i -gear {gear}- o -final drive- d -axles- v"
    )
    notes = (
        f"engaged: {gear}",
        path,
        "loose (unloaded) wheels: " + (", ".join(loose_names) or "none"),
    )
    roles = {
        "engine": engine,
        "flywheel": "f",
        "clutch": "clutch",
        "hub": "h",
        "gearbox": "i",
        "output": "o",
        "vehicle": "v",
        "watch": ",".join(watch),
    }
    return Network(name, tuple(inertias + fixed), tuple(couplings), roles, notes)


def coupling_field(origin: dict[str, int], names: tuple[str, ...]) -> str:
    """The field of the last of ``names`` that ``origin`` (coupling name -> index in
    ``network.couplings``) knows; ``network.couplings`` if none."""
    known = [origin[n] for n in names if n in origin]
    return f"network.couplings.{known[-1]}" if known else "network.couplings"


def network_gear(spec: NetworkSpec) -> str | None:
    """The engaged gear of a network with ``gears:``: a key of ``gears`` or ``'N'``; None
    without gears. Never a guess: gears without ``engaged`` are refused, naming them."""
    gear = spec.engaged
    if not spec.gears:
        if gear is not None:
            raise ConfigError(
                f"engaged {gear!r} needs 'gears:' in the network", field="network.engaged"
            )
        return None
    allowed = ", ".join([*spec.gears, "N"])
    if gear is None:
        raise ConfigError(
            f"the network declares gears; say which is engaged: one of {allowed}",
            field="network.gears",
        )
    if gear in NEUTRAL_GEARS:
        return "N"
    if gear not in spec.gears:
        raise ConfigError(
            f"gear {gear!r} is not defined; allowed: {allowed}", field="network.engaged"
        )
    return gear


def _gear_couplings(spec: NetworkSpec, names: list[str]) -> tuple[set[str], list[str]]:
    """Coupling names absent in the engaged gear, and the notes that say which gear it is."""
    gear = network_gear(spec)
    if gear is None:
        return set(), []
    for key, g in spec.gears.items():
        for j, cname in enumerate(g.couplings):
            if cname not in names:
                raise ConfigError(
                    f"gear {key!r} names coupling {cname!r}, which is not in network.couplings; "
                    f"couplings: {', '.join(names)}",
                    field=f"network.gears.{key}.couplings.{j}",
                )
    present = set(spec.gears[gear].couplings) if gear != "N" else set()
    absent = {c for g in spec.gears.values() for c in g.couplings} - present
    path = (
        "neutral: no gear coupling"
        if gear == "N"
        else f"gear couplings: {', '.join(sorted(present))}"
    )
    return absent, [f"engaged: {gear}", path]


def general_network(spec: NetworkSpec, name: str) -> Network:
    """The ``network:`` section as a network, with field paths on reference errors."""
    names = [i.name for i in spec.inertias]
    seen: set[str] = set()
    for k, item in enumerate(spec.inertias):
        if item.name in seen or item.name == GROUND:
            what = "is reserved for the fixed frame" if item.name == GROUND else "is a duplicate"
            raise ConfigError(f"DOF name {item.name!r} {what}", field=f"network.inertias.{k}.name")
        seen.add(item.name)
    inertias: list[Inertia] = []
    couplings: list[Coupling] = []
    notes: list[str] = []
    for k, item in enumerate(spec.inertias):
        if isinstance(item, NetVehicle):
            inertias += vehicle_model(item, spec.vehicle_speed, f"network.inertias.{k}")
            road = road_load_coupling(item, spec.vehicle_speed)
            couplings += [road] if road is not None else []
        else:
            inertias.append(Inertia(item.name, item.inertia, item.label, item.damping))
    used: set[str] = set()
    origin: dict[str, int] = {}  # coupling name -> its index in network.couplings
    for k, c in enumerate(spec.couplings):
        start = len(couplings)
        for end, node in enumerate(c.between):
            if node not in seen and node != GROUND:
                raise ConfigError(
                    f"unknown DOF {node!r}; known DOFs: {', '.join(names)}",
                    field=f"network.couplings.{k}.between.{end}",
                )
        a, b = c.between
        if a == b:
            raise ConfigError(
                f"coupling joins {a!r} to itself", field=f"network.couplings.{k}.between"
            )
        label = c.name or f"{c.type} {a}-{b}"
        if label in used:
            raise ConfigError(
                f"duplicate coupling name {label!r}", field=f"network.couplings.{k}.name"
            )
        used.add(label)
        if c.type == "shaft":
            nodes, shafts = c.model(label, a, b)
            inertias += nodes
            couplings += shafts
        elif c.type == "staged":
            curve = c.curve
            k_tan = curve.tangent_at(c.operating_torque)
            couplings.append(Shaft(label, a, b, k_tan, c.damping, c.group or label, curve=curve))
            notes.append(staged_note(label, curve, c.operating_torque))
        elif c.type == "damper":
            couplings.append(Damper(label, a, b, c.damping, c.group or label))
        elif c.type == "tyre":
            if spec.vehicle_speed is None:
                raise ConfigError(
                    "a tyre's slip damping C_x·r²/v needs network.vehicle_speed, e.g. '50 km/h'",
                    field=f"network.couplings.{k}",
                )
            couplings.append(c.model(label, a, b, spec.vehicle_speed))
        elif c.type == "mesh":
            couplings.append(
                GearMesh(
                    label,
                    a,
                    b,
                    c.radii[0],
                    c.radii[1],
                    c.stiffness,
                    c.damping,
                    c.group or label,
                    backlash=c.backlash or 0.0,
                    internal=c.internal or c.co_rotating,
                )
            )
        else:
            couplings.append(Weld(label, a, b))
        origin.update({x.name: k for x in couplings[start:]})
    inertias, couplings, set_notes = gearset_elements(spec, inertias, couplings, used)
    notes += set_notes
    absent, gear_notes = _gear_couplings(spec, [c.name for c in couplings])
    off, switch_notes = switch_couplings(spec.switches, [c.name for c in couplings])
    absent |= off
    gear_notes += switch_notes
    gear = network_gear(spec)
    variant = "" if gear is None else f"{gear_label(gear)}: "
    written = {n for c in couplings for n in ends_of(c)}  # every gear's couplings
    couplings = [c for c in couplings if c.name not in absent]
    joined = {n for c in couplings for n in ends_of(c)}
    isolated = tuple(n for n in names if n in written and n not in joined)
    own = {i.name: i.inertia for i in inertias}
    for n in isolated:
        k = names.index(n)
        if not own[n] > 0.0:
            raise ConfigError(
                f"{variant}DOF {n!r} turns on its own in this gear (its only couplings are "
                "those of other gears) and has no inertia, so "
                "nothing sets its motion; give it an inertia, or a coupling that stays in "
                "every gear",
                field=f"network.inertias.{k}.inertia",
            )
    if isolated:
        gear_notes.append(
            f"{', '.join(isolated)} turn(s) on their own in this gear: their only couplings "
            "are those of other gears (a rigid-body mode each)"
        )
    notes = gear_notes + notes
    for k, ab in enumerate(spec.absorbers):
        if ab.host not in seen:
            raise ConfigError(
                f"unknown DOF {ab.host!r}; known DOFs: {', '.join(names)}",
                field=f"network.absorbers.{k}.host",
            )
        if ab.type == "tuned":
            if ab.name in seen:
                raise ConfigError(
                    f"the absorber's DOF {ab.name!r} exists already",
                    field=f"network.absorbers.{k}.name",
                )
            seen.add(ab.name)
            disk, spring = tuned_absorber(ab.name, ab.host, ab.inertia, ab.stiffness, ab.damping)
            inertias.append(disk)
            couplings.append(spring)
            f_a = tuned_frequency_hz(ab.inertia, ab.stiffness)
            notes.append(f"tuned absorber {ab.name!r} on {ab.host!r}: tuned to {f_a:.4g} Hz")
        else:
            n_t = math.sqrt(ab.pivot_radius / ab.pendulum_length)
            notes.append(
                f"pendulum absorber {ab.name!r} on {ab.host!r}, tuned to order {n_t:.4g}: "
                "orders and campbell apply it order by order; the other linear analyses "
                "leave it out"
            )
    if len(names) > 1:
        for k, n in enumerate(names):
            if n not in written:
                raise ConfigError(
                    f"DOF {n!r} is not connected to anything; add a coupling or remove it",
                    field=f"network.inertias.{k}",
                )
    roles_spec = spec.roles
    roles: dict[str, str] = {}
    for role in ("engine", "flywheel", "gearbox", "output", "vehicle"):
        value = getattr(roles_spec, role)
        if value is not None:
            if value not in seen:
                raise ConfigError(
                    f"unknown DOF {value!r}; known DOFs: {', '.join(names)}",
                    field=f"network.roles.{role}",
                )
            roles[role] = value
    for k, w in enumerate(roles_spec.watch):
        if w not in seen:
            raise ConfigError(f"unknown DOF {w!r}", field=f"network.roles.watch.{k}")
    roles["watch"] = ",".join(roles_spec.watch)
    try:
        network = Network(
            name, tuple(inertias), tuple(couplings), roles, tuple(notes), isolated=isolated
        )
    except ModelError as exc:
        raise ConfigError(str(exc), field="network") from None
    loop = contradictory_loop(network, rigid_only=True)
    if loop is not None:
        raise ConfigError(
            f"{variant}the rigid couplings around the loop {loop.text()} give contradictory "
            f"speed ratios (they multiply to {loop.gain:.6g}, not 1), so the loop cannot turn; "
            "make one of its meshes flexible, correct a radius or remove a weld",
            field=coupling_field(origin, loop.couplings),
        )
    if roles_spec.clutch is None:
        return network
    try:  # the role holds the coupling's name, whether a name or a group was written
        clutch = clutch_of(network, roles_spec.clutch).name
    except ModelError as exc:
        raise ConfigError(str(exc), field="network.roles.clutch") from None
    return replace(network, roles={**roles, "clutch": clutch})
