"""Which wheels are loose, and where drag torques act, come from the variant's topology (issue 18,
item 1): permuting the declaration of inertias and couplings and renaming every DOF and coupling
changes no verdict and no number of ``orders``, on networks that are not the paper's and on the
bundled configs; the load path is checked against its definition by brute force."""

from __future__ import annotations

import copy
import dataclasses
from itertools import permutations
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.rattle import loose_drag_sites
from drivetrain_cli.api import Driveline
from drivetrain_cli.errors import ConfigError, ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble
from drivetrain_cli.model.elements import GROUND, Damper
from drivetrain_cli.model.topology import load_path, loose_nodes
from drivetrain_cli.studies.orders import order_result

ROOT = Path(__file__).resolve().parents[1]
TRUCK = ROOT / "tests" / "configs" / "truck_range.yaml"
TWO_GEAR = ROOT / "configs" / "two_gear_network.yaml"
POINTS = 40
# the configs put drag torques on wheels welded in their own gear: validate warns, as it should
pytestmark = pytest.mark.filterwarnings("ignore::drivetrain_cli.errors.ConfigWarning")
SLOW = settings(
    max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


# --- the load path ---------------------------------------------------------------------------


def chain(*extra: object, roles: dict | None = None) -> Network:
    """e -k- g -k- v with a loose wheel w on g's mesh, plus ``extra`` inertias and couplings."""
    inertias = [Inertia("e", 0.2), Inertia("g", 0.01), Inertia("w", 1e-3), Inertia("v", 50.0)]
    couplings = [
        Shaft("clutch", "e", "g", 1e3),
        GearMesh("mesh w", "g", "w", 0.03, 0.05, 1e8),
        Shaft("out", "g", "v", 1e4),
    ]
    for item in extra:
        (inertias if isinstance(item, Inertia) else couplings).append(item)
    return Network(
        "chain", tuple(inertias), tuple(couplings), roles or {"engine": "e", "vehicle": "v"}
    )


def test_a_wheel_on_its_mesh_alone_is_loose_and_the_shafts_of_the_path_are_not() -> None:
    assert loose_nodes(assemble(chain())) == {"w"}


@pytest.mark.parametrize("first", ["w", "g"])
def test_a_wheel_welded_to_a_loaded_shaft_is_not_loose_in_either_declaration_order(
    first: str,
) -> None:
    """The bug of issue 18 item 1: the welded group takes its first-declared member's name."""
    other = {"w": "g", "g": "w"}[first]
    network = chain(Weld("synchro", first, other))
    assert assemble(network).dofs[1] in {"g", "w"}
    assert loose_nodes(assemble(network)) == frozenset()


def test_a_branch_off_the_path_is_loose_and_a_loop_on_the_path_is_not() -> None:
    """Two parallel axles (a loop e-a-{b, c}-d) carry the torque; an idler chain x-y hung on b
    by one mesh does not."""
    network = Network(
        "loop",
        tuple(Inertia(n, 0.01) for n in ("e", "a", "b", "c", "d", "x", "y", "v")),
        (
            Shaft("s1", "e", "a", 1e3),
            Shaft("s2", "a", "b", 1e3),
            Shaft("s3", "a", "c", 1e3),
            Shaft("s4", "b", "d", 1e3),
            Shaft("s5", "c", "d", 1e3),
            GearMesh("m1", "b", "x", 0.03, 0.03, 1e8),
            GearMesh("m2", "x", "y", 0.03, 0.04, 1e8),
            Shaft("s6", "d", "v", 1e3),
        ),
        {"engine": "e", "vehicle": "v"},
    )
    assert loose_nodes(assemble(network)) == {"x", "y"}


def test_ground_is_a_load_and_neutral_leaves_every_wheel_loose() -> None:
    grounded = chain(roles={"engine": "e"})
    grounded = dataclasses.replace(
        grounded, couplings=(*grounded.couplings, Shaft("dyno", "v", GROUND, 1e4))
    )
    assert loose_nodes(assemble(grounded)) == {"w"}
    cut = chain()  # the output shaft replaced by a dashpot: no spring carries torque to v
    out = Damper("out", "g", "v", 1.0)
    cut = dataclasses.replace(cut, couplings=(*cut.couplings[:2], out))
    assert loose_nodes(assemble(cut)) == {"g", "w"}  # the engine and the vehicle never are


def test_no_load_is_refused_naming_the_roles() -> None:
    with pytest.raises(ModelError, match=r"network\.roles\.vehicle"):
        loose_nodes(assemble(chain(roles={"engine": "e"})))


def brute_force_path(n: int, edges: list[tuple[int, int]], source: int, sink: int) -> set[int]:
    """Every vertex of every simple path source → sink, by enumerating the paths."""
    adjacency: dict[int, set[int]] = {i: set() for i in range(n)}
    for a, b in edges:
        adjacency[a].add(b)
        adjacency[b].add(a)
    found: set[int] = set()

    def walk(path: list[int]) -> None:
        if path[-1] == sink:
            found.update(path)
            return
        for nxt in adjacency[path[-1]]:
            if nxt not in path:
                walk([*path, nxt])

    walk([source])
    return found


@settings(max_examples=200, deadline=None)
@given(st.integers(2, 8), st.data())
def test_load_path_is_every_vertex_of_a_simple_path(n: int, data: st.DataObject) -> None:
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    edges = data.draw(st.lists(st.sampled_from(pairs), max_size=12, unique=True))
    source, sink = data.draw(st.permutations(range(n)))[:2]
    network = Network(
        "graph",
        tuple(Inertia(f"n{i}", 1.0) for i in range(n)),
        (
            *(Shaft(f"s{k}", f"n{a}", f"n{b}", 1.0) for k, (a, b) in enumerate(edges)),
            *(Damper(f"d{i}", f"n{i}", GROUND, 1.0) for i in range(n)),  # no spring: no path
        ),
    )
    system = assemble(network)
    index = [system.index(f"n{i}") for i in range(n)]
    got = {index.index(j) for j in load_path(system, index[source], [index[sink]])}
    assert got == brute_force_path(n, edges, source, sink)


def test_rigidly_joined_loose_wheels_leave_the_flank_together() -> None:
    """Loose wheels w and u (u rigidly geared to w, θu = −(Rw/Ru)·θw): one site at their DOF,
    I = J_w + J_u·t², T_d = T_w + |t|·T_u (virtual work), whichever is declared first."""
    t = -0.03 / 0.06
    base = chain(Inertia("u", 2e-3), GearMesh("rigid", "w", "u", 0.03, 0.06, None))
    for inertias in (base.inertias, base.inertias[::-1]):
        system = assemble(dataclasses.replace(base, inertias=inertias))
        (site,), notes = loose_drag_sites(system, {"w": 0.5, "u": 0.2}, loose_nodes(system))
        assert notes == () and site.gear == "w+u"
        assert site.inertia == pytest.approx(1e-3 + 2e-3 * t * t, rel=1e-12)
        assert site.drag == pytest.approx(0.5 + abs(t) * 0.2, rel=1e-12)


# --- invariance of `orders` ------------------------------------------------------------------


def verdict_keys(result, back: dict[str, str]) -> list[tuple]:
    """Every verdict, named in the original names: (kind, wheel(s), I, T_d, ranges)."""
    keys = []
    for variant in result.variants:
        for v in variant.verdicts():
            who = v.get("wheel") or v["dof"]
            names = tuple(sorted(back[n] for n in who.split("+")))
            keys.append(
                (
                    v["kind"],
                    names,
                    back.get(v.get("reference", ""), ""),
                    v.get("inertia_kgm2", 0.0),
                    v.get("drag_torque_Nm", 0.0),
                    np.array(v["ranges"], dtype=float).reshape(-1, 2),
                )
            )
    return sorted(keys, key=lambda k: (k[0], k[1]))


def assert_same(result, base, back: dict[str, str]) -> None:
    """No verdict and no number changed: verdicts, ranges [rpm], inertias, drags and every
    node's |θ̈|, compared in the original names."""
    got, want = verdict_keys(result, back), verdict_keys(base, {n: n for n in back.values()})
    assert [k[:3] for k in got] == [k[:3] for k in want]
    for g, w in zip(got, want, strict=True):
        assert g[3] == pytest.approx(w[3], rel=1e-12) and g[4] == pytest.approx(w[4], rel=1e-12)
        np.testing.assert_allclose(g[5], w[5], rtol=0, atol=1e-6)
    for v, b in zip(result.variants, base.variants, strict=True):
        scale = max(float(np.max(a)) for a in b.magnitude.values())
        for name, a in v.magnitude.items():
            np.testing.assert_allclose(a, b.magnitude[back[name]], rtol=1e-8, atol=1e-12 * scale)


def renaming(names: list[str], draw, prefix: str) -> dict[str, str]:
    shuffled = draw(st.permutations(range(len(names))))
    return {n: f"{prefix}{k}" for n, k in zip(names, shuffled, strict=True)}


def shuffled_config(data: dict, draw) -> tuple[dict, dict[str, str]]:
    """``data`` with its inertias and couplings declared in another order and every DOF and
    coupling renamed; returns it and the map new DOF name → old."""
    out = copy.deepcopy(data)
    net = out["network"]
    dof = renaming([i["name"] for i in net["inertias"]], draw, "x")
    cpl = renaming([c["name"] for c in net["couplings"]], draw, "c")
    dof[GROUND] = GROUND
    net["inertias"] = [dict(i, name=dof[i["name"]]) for i in draw(st.permutations(net["inertias"]))]
    net["couplings"] = [
        dict(c, name=cpl[c["name"]], between=[dof[n] for n in c["between"]])
        for c in draw(st.permutations(net["couplings"]))
    ]
    for gear in net.get("gears", {}).values():
        gear["couplings"] = [cpl[c] for c in gear["couplings"]]
    net["roles"] = {
        role: cpl.get(name, name) if role == "clutch" else dof[name]
        for role, name in net["roles"].items()
    }
    rattle = out.get("rattle", {})
    rattle["drag_torques"] = {dof[k]: v for k, v in rattle.get("drag_torques", {}).items()}
    return out, {new: old for old, new in dof.items()}


def with_drags(path: Path, drags: dict[str, str]) -> dict:
    data = yaml.safe_load(path.read_text())
    data.setdefault("rattle", {})["drag_torques"] = drags
    return data


NETWORK_CASES = [
    (yaml.safe_load(TRUCK.read_text()), ["3L", "3H", "1L", "2L", "N"]),
    (with_drags(TWO_GEAR, {"m3": "0.3 N*m", "m4": "0.3 N*m"}), ["3", "4"]),
]


def orders_of(data: dict, gear: str):
    return Driveline.from_dict(data).variant(engaged=gear).orders(points=POINTS)


@SLOW
@given(st.sampled_from(range(len(NETWORK_CASES))), st.data())
def test_network_orders_do_not_depend_on_declaration_order_or_names(
    case: int, data: st.DataObject
) -> None:
    config, gears = NETWORK_CASES[case]
    shuffled, back = shuffled_config(config, data.draw)
    for gear in gears:
        assert_same(orders_of(shuffled, gear), orders_of(config, gear), back)


@pytest.mark.parametrize(
    ("gear", "loose", "skipped"),
    [
        ("3L", ["m1", "m2"], ["m3", "rl"]),
        ("3H", ["m1", "m2", "rl"], ["m3"]),
        ("1L", ["m2", "m3"], ["m1", "rl"]),
    ],
)
def test_truck_wheel_welded_to_the_main_shaft_gets_no_drag_verdict(
    gear: str, loose: list[str], skipped: list[str]
) -> None:
    """m3 is declared before ms and welded to it in 3rd; rl before ro, welded in low range; m1
    outweighs ms, welded to it in 1st. Named by the first-declared member, 3L printed
    'I·|θ̈_m3| > T_drag = 0.5 N·m: 600-2000 rpm' on the main shaft's welded group; named by
    the heaviest, 1L printed 'I·|θ̈_m1| > T_drag = 0.5 N·m: 600-2000 rpm' on it."""
    config = yaml.safe_load(TRUCK.read_text())
    result = orders_of(config, gear)
    (variant,) = result.variants
    assert [d.gear for d in variant.drag] == loose
    wheels = {i["name"]: float(i["inertia"].split()[0]) for i in config["network"]["inertias"]}
    for d in variant.drag:
        assert d.inertia == pytest.approx(wheels[d.gear], rel=1e-12)  # the wheel's own inertia
    said = [n for n in variant.notes if "drive torque's path" in n]
    assert said == [
        f"drag torques of {', '.join(skipped)} skipped: on the drive torque's path "
        "in this variant (held by the drive torque, not by their drag)"
    ]


def permuted_network(network: Network, draw) -> tuple[Network, dict[str, str]]:
    """``network`` declared in another order with every DOF and coupling renamed (model level,
    for the template configs, whose YAML has no declaration order of its own)."""
    dof = renaming([i.name for i in network.inertias], draw, "x")
    cpl = renaming([c.name for c in network.couplings], draw, "c")
    dof[GROUND] = GROUND
    inertias = tuple(
        dataclasses.replace(i, name=dof[i.name]) for i in draw(st.permutations(network.inertias))
    )
    couplings = tuple(
        dataclasses.replace(c, name=cpl[c.name], a=dof[c.a], b=dof[c.b])
        for c in draw(st.permutations(network.couplings))
    )
    roles = {}
    for role, name in network.roles.items():
        if role == "watch":
            roles[role] = ",".join(dof[n] for n in name.split(",") if n)
        else:
            roles[role] = cpl[name] if role == "clutch" else dof[name]
    shuffled = Network(network.name, inertias, couplings, roles, network.notes)
    return shuffled, {new: old for old, new in dof.items()}


def renamed_loaded(loaded, dof: dict[str, str]):
    config = loaded.config
    rattle = config.rattle.model_copy(
        update={"drag_torques": {dof[k]: v for k, v in config.rattle.drag_torques.items()}}
    )
    return dataclasses.replace(loaded, config=config.model_copy(update={"rattle": rattle}))


EXTRA = {  # six_speed.yaml has neither harmonics nor drag torques: illustrative ones
    "six_speed.yaml": yaml.safe_load(
        """
rattle:
  drag_torques: {o1: 0.5 N*m, o2: 0.4 N*m, i3: 0.3 N*m, o5: 0.3 N*m, o6: 0.3 N*m, ri: 0.2 N*m}
engine:
  cylinders: 6
  strokes: 4
  idle_rpm: 750
  max_rpm: 6500
  harmonics: [{order: 3, amplitude: 80 N*m}]
"""
    )
}


TEMPLATE_CASES = [
    ("paper_engine.yaml", ["3", "2", "N"]),
    ("six_speed.yaml", ["3", "6"]),
]


@SLOW
@given(st.sampled_from(range(len(TEMPLATE_CASES))), st.data())
def test_template_orders_do_not_depend_on_declaration_order_or_names(
    case: int, data: st.DataObject
) -> None:
    name, gears = TEMPLATE_CASES[case]
    raw = yaml.safe_load((ROOT / "configs" / name).read_text())
    raw.update(EXTRA.get(name, {}))
    loaded = Driveline.from_dict(raw, name).loaded
    span = (loaded.config.engine.idle_rpm, loaded.config.engine.max_rpm)
    for gear in gears:
        network = loaded.network(engaged=gear)
        shuffled, back = permuted_network(network, data.draw)
        forward = {old: new for new, old in back.items()}
        base = order_result(loaded, [solve_modes(assemble(network))], [False], None, span, POINTS)
        moved = order_result(
            renamed_loaded(loaded, forward),
            [solve_modes(assemble(shuffled))],
            [False],
            None,
            span,
            POINTS,
        )
        assert_same(moved, base, back)
        assert base.variants[0].drag  # the drag criterion is exercised


def test_a_network_without_a_load_is_refused_by_the_drag_criterion() -> None:
    config = yaml.safe_load(TRUCK.read_text())
    del config["network"]["roles"]["vehicle"]
    with pytest.raises(ConfigError, match=r"rattle\.drag_torques.*network\.roles\.vehicle"):
        orders_of(config, "3L")


def test_every_declaration_order_of_a_small_chain_gives_the_same_loose_wheels() -> None:
    """Every declaration order of the chain's wheel, shaft and weld gives the same loose set."""
    base = chain(Weld("synchro", "w", "g"))
    for inertias in permutations(base.inertias):
        for couplings in permutations(base.couplings):
            system = assemble(Network("p", inertias, couplings, base.roles))
            assert loose_nodes(system) == frozenset()
