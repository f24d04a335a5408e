"""`simulate` finds the other branches (issue 22, item 6): up and down sweeps, each speed
started from the previous one's end state, and seeded fresh starts, report every distinct
steady state per speed. Checked on the clearance oscillator against the harmonic balance and
the closed form of its contact branch, and on a two-gear rattle pair (not the paper's) whose
sweeps disagree inside its hysteresis band only."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
CLEARANCE = ROOT / "configs" / "clearance_oscillator.yaml"
PAIR = ROOT / "tests" / "configs" / "rattle_pair.yaml"
TWO_PI = 2.0 * np.pi
OMEGA = np.linspace(0.7, 1.0, 7)  # rad/s, 0.85 among them; the folds at 0.798 and 0.909


@pytest.fixture(scope="module")
def clearance():
    """Up and down sweeps over Ω = 0.7-1.0 rad/s, and two fresh starts per speed."""
    d = dt.load(CLEARANCE)
    band = (OMEGA[0] / TWO_PI, OMEGA[-1] / TWO_PI)
    return d.steady_states(frequency=band, points=OMEGA.size, sweep="both", starts=2, seed=1)


def hb_stable_at(result, w: float) -> list[float]:
    """First-harmonic amplitudes of the stable harmonic-balance solutions at Ω = w [rad/s],
    interpolated linearly between the two branch points around it."""
    out = []
    for b in result.branches:
        a = b.amplitude[:, 0]
        for i in np.flatnonzero((b.omega[1:] - w) * (b.omega[:-1] - w) <= 0.0):
            if b.stable[i] and b.stable[i + 1] and b.omega[i + 1] != b.omega[i]:
                u = (w - b.omega[i]) / (b.omega[i + 1] - b.omega[i])
                out.append(float((1 - u) * a[i] + u * a[i + 1]))
    return sorted(set(np.round(out, 6)))


def finders(speed, who: str) -> list[float]:
    return [float(s.amplitude[0]) for s in speed.states if who in s.found_by]


def test_both_stable_solutions_at_085(clearance) -> None:
    """At Ω = 0.85 rad/s the search finds exactly two states, the HB's two stable ones within
    2 %; the one in contact is the linear FRF F_a/|1 − Ω² + 2iζΩ| (to 1e-4) and never
    separates, the other separates once per period."""
    speed = clearance.speeds[3]
    assert speed.omega == pytest.approx(0.85)
    assert len(speed.states) == 2
    low, high = (float(s.amplitude[0]) for s in speed.states)
    hb = hb_stable_at(dt.load(CLEARANCE).nlfrf(), 0.85)
    assert len(hb) == 2
    assert low == pytest.approx(hb[0], rel=0.02) and high == pytest.approx(hb[1], rel=0.02)
    assert low == pytest.approx(0.02 / abs(1 - 0.85**2 + 2j * 0.05 * 0.85), rel=1e-4)
    contact, separating = speed.states
    assert contact.contact_fraction[0] == pytest.approx(1.0) and contact.impacts_per_s[0] == 0
    period = TWO_PI / 0.85
    assert separating.impacts_per_s[0] * period == pytest.approx(1.0, abs=0.2)
    assert separating.contact_fraction[0] < 0.9
    assert all(s.residual < 1e-3 for s in speed.states)


def test_sweeps_disagree_inside_the_hysteresis_loop_only(clearance) -> None:
    """Up (from contact) and down (from separation) land on different states exactly between
    the folds (0.798, 0.909 rad/s): at 0.8, 0.85, 0.9; elsewhere on the same one."""
    for w, speed in zip(OMEGA, clearance.speeds, strict=True):
        up, down = finders(speed, "up"), finders(speed, "down")
        inside = 0.798 < w < 0.909
        assert (up != down) == inside, (w, up, down)
        if inside:
            assert up[0] < down[0]  # the up sweep stays in contact, the down sweep separated


def test_seeded_starts_repeat(clearance) -> None:
    """The same seed gives the same starts and so the same states."""
    again = dt.load(CLEARANCE).steady_states(
        frequency=float(0.85 / TWO_PI), sweep="none", starts=3, seed=1
    )
    ref = dt.load(CLEARANCE).steady_states(
        frequency=float(0.85 / TWO_PI), sweep="none", starts=3, seed=1
    )
    assert again.to_dict() == ref.to_dict()


def pair_config(tmp_path: Path) -> Path:
    """The rattle pair with runs long enough to settle (1 s, 40+ periods; ζ = 0.03)."""
    text = PAIR.read_text().replace(
        "simulate:\n  contact_damping: 0\n",
        "simulate:\n  contact_damping: 0\n  rtol: 1.0e-8\n  duration: 1.5\n  settle: 1.0\n",
    )
    path = tmp_path / "rattle_pair_long.yaml"
    path.write_text(text)
    return path


def test_rattle_pair_hysteresis(tmp_path: Path) -> None:
    """Two gears with backlash swept 38-50 Hz: both sweeps find one state (in contact) at
    38-40 Hz and 47-50 Hz; at 41-42 Hz the up sweep is still in contact while the down sweep
    rattles (at 41 Hz periodic, three impacts per period), the amplitudes 20 % or more apart."""
    d = dt.load(pair_config(tmp_path))
    result = d.steady_states(frequency=(38.0, 50.0), points=13, sweep="both")
    hz = [result.hz(s.omega) for s in result.speeds]
    for f, speed in zip(hz, result.speeds, strict=True):
        if f <= 40.0 or f >= 47.0:
            assert len(speed.states) == 1, f
            (state,) = speed.states
            assert set(state.found_by) == {"up", "down"} and state.contact_fraction[0] == 1.0
        if 41.0 <= f <= 42.0:
            assert len(speed.states) == 2, f
            by = {s.found_by: s for s in speed.states}
            up, down = by[("up",)], by[("down",)]
            assert up.contact_fraction[0] == 1.0 and up.impacts_per_s[0] == 0.0
            assert down.contact_fraction[0] < 0.6
            if f == 41.0:  # periodic there: three impacts every period
                assert down.residual < 1e-3
                assert down.impacts_per_s[0] / f == pytest.approx(3.0, abs=0.01)
            assert np.max(down.amplitude) > 1.2 * np.max(up.amplitude)


def test_invariant_under_renaming_and_reordering(tmp_path: Path) -> None:
    """Renaming the DOFs and the mesh and declaring the inertias in reverse order changes no
    number (compared by name): six seeded starts at 41 Hz find the same two states, in contact
    and rattling. (A sweep through the chaotic rattle at 44-46 Hz, flagged unsettled, amplifies
    the round-off of another summation order until the basin it leaves into differs: only
    renaming, which changes no arithmetic, keeps such a sweep bit for bit.)"""
    text = pair_config(tmp_path).read_text()
    renamed = text.replace("name: a,", "name: p,").replace("name: b,", "name: q,")
    renamed = renamed.replace("[a, ground]", "[p, ground]").replace("[a, b]", "[p, q]")
    renamed = renamed.replace("[b, ground]", "[q, ground]").replace("engine: b", "engine: q")
    renamed = renamed.replace("name: pair\n", "name: mesh_1\n")
    lines = renamed.splitlines(keepends=True)
    first = next(i for i, line in enumerate(lines) if "{name: p," in line)
    lines[first], lines[first + 1] = lines[first + 1], lines[first]
    other = tmp_path / "renamed.yaml"
    other.write_text("".join(lines))
    band = {"frequency": 41.0, "sweep": "none", "starts": 6, "seed": 0}
    one = dt.load(tmp_path / "rattle_pair_long.yaml").steady_states(**band).to_dict()
    two = dt.load(other).steady_states(**band).to_dict()
    assert two["speeds"][0]["states"][0]["amplitude"].keys() == {"q", "p"}
    names = {"p": "a", "q": "b", "mesh_1": "pair"}
    assert len(one["speeds"][0]["states"]) == 2  # in contact, and rattling
    for s, t in zip(one["speeds"], two["speeds"], strict=True):
        assert len(s["states"]) == len(t["states"])
        for x, y in zip(s["states"], t["states"], strict=True):
            # the contact fraction weighs the integrator's steps (:mod:`.metrics`), which the
            # order of summation moves: equal to 1e-3, the rest to 1e-6
            for key, tol in (
                ("amplitude", 1e-6),
                ("impacts_per_s", 1e-6),
                ("contact_fraction", 1e-3),
            ):
                theirs = {names[k]: v for k, v in y[key].items()}
                assert theirs == pytest.approx(x[key], rel=tol, abs=1e-12), key
            assert x["found_by"] == y["found_by"]


def test_cli_json_is_the_api_result(tmp_path: Path) -> None:
    """``simulate --frequency F --sweep up --starts 2`` prints ``Driveline.steady_states``'s
    ``to_dict()``."""
    hz = 0.85 / TWO_PI
    args = ["simulate", str(CLEARANCE), "--frequency", repr(hz), "--sweep", "up", "--starts", "2"]
    done = CliRunner().invoke(app, [*args, "--json", "--no-plots", "--out", str(tmp_path)])
    assert done.exit_code == 0, done.output
    api = dt.load(CLEARANCE).steady_states(frequency=hz, sweep="up", starts=2).to_dict()
    assert json.loads(done.stdout) == json.loads(json.dumps(api))


def test_bad_search_exits_2(tmp_path: Path) -> None:
    """A sweep that is not one of up, down, both, none, or no start at all, is refused with
    the option named."""
    base = ["simulate", str(CLEARANCE), "--frequency", "0.13", "--out", str(tmp_path)]
    done = CliRunner().invoke(app, [*base, "--sweep", "sideways"])
    assert done.exit_code == 2 and "--sweep" in done.output and "sideways" in done.output
    done = CliRunner().invoke(app, [*base, "--sweep", "none", "--starts", "0"])
    assert done.exit_code == 2 and "--starts" in done.output
    done = CliRunner().invoke(app, [*base, "--rpm", "10"])
    assert done.exit_code == 2 and "--rpm" in done.output and "--frequency" in done.output
    paper = ["simulate", str(ROOT / "configs" / "paper_engine.yaml"), "--frequency", "30"]
    done = CliRunner().invoke(app, [*paper, "--out", str(tmp_path)])
    assert done.exit_code == 2 and "nlfrf.amplitude" in done.output
    assert not any(tmp_path.iterdir())


def test_saved_and_loaded(clearance, tmp_path: Path) -> None:
    """The results save and load back to the same JSON (.json and .npz)."""
    for suffix in (".json", ".npz"):
        back = dt.load_results(clearance.save(tmp_path / f"states{suffix}"))
        assert back.to_dict() == clearance.to_dict()
