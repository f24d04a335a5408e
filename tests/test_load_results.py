"""Every results kind, saved here, is read back by ``load_results`` in a fresh process (which has
imported none of the results modules), and ``load`` knows every module that defines a kind."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import drivetrain_cli as dt
from drivetrain_cli.analysis.results import RESULTS_MODULES
from drivetrain_cli.config.tune import TuneObjective

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"


def test_load_imports_every_module_that_defines_a_kind() -> None:
    package = ROOT / "drivetrain_cli"
    defining = {
        "drivetrain_cli." + ".".join(p.relative_to(package).with_suffix("").parts)
        for p in package.rglob("*.py")
        if re.search(r'^    kind = "\w', p.read_text(encoding="utf-8"), re.M)  # a named kind
    }
    assert defining == set(RESULTS_MODULES)


def test_every_kind_loads_in_a_fresh_process(tmp_path: Path) -> None:
    paper = dt.load(CONFIGS / "paper.yaml")
    rwd = dt.load(CONFIGS / "rwd_propshaft.yaml")
    engine = dt.load(CONFIGS / "paper_engine.yaml")
    spread = tmp_path / "rwd_spread.yaml"
    spread.write_text(
        (CONFIGS / "rwd_propshaft.yaml").read_text()
        + "tolerances:\n  - {path: network.couplings.clutch.stiffness, normal: 5 %}\n"
    )
    made = [
        paper.modes(),
        paper.frf(),
        paper.reduce(),
        paper.variant(reduced=True).dmf(),
        paper.gears(),
        paper.clutch_sweep(),
        paper.clutch_amplitude((0.01, 0.1, 4)),
        rwd.campbell(),
        rwd.orders(points=20),
        rwd.compare(rwd.variant(dmf=True)),
        rwd.sweep({"network.couplings.clutch.stiffness": (500.0, 3000.0, 3)}),
        rwd.sensitivity(),
        rwd.check(),
        dt.load(spread).tolerance(samples=20),
        engine.simulate(duration=0.22),
        engine.simulate(duration=0.22, compare_dmf=True),
        rwd.tune({"network.couplings.clutch.stiffness": (500.0, 3000.0)}, samples=4),
        dt.load(CONFIGS / "tva_den_hartog.yaml").tune(),
        dt.load(CONFIGS / "tva_den_hartog.yaml").tune(
            samples=4, objective=[TuneObjective(quantity="natural_frequency", mode=0)] * 2
        ),
        dt.load(CONFIGS / "inline4_inertia.yaml").excitation(3000.0),
        engine.run_up(rpm=(1000.0, 1400.0)),
        rwd.state_space(dt=1e-3),
        rwd.validate(),
        dt.load(CONFIGS / "clearance_oscillator.yaml").nlfrf(harmonics=3),
        dt.load(CONFIGS / "clearance_oscillator.yaml").steady_states(frequency=0.135, starts=1),
    ]
    paths = [r.save(tmp_path / f"{k}_{r.kind}.json") for k, r in enumerate(made)]
    code = (
        "import json, sys, drivetrain_cli as dt\n"
        "print(json.dumps([type(dt.load_results(p)).__name__ for p in sys.argv[1:]]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, *map(str, paths)],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    assert json.loads(out.stdout) == [type(r).__name__ for r in made]
    kinds = set()
    for module in RESULTS_MODULES:
        text = (ROOT / (module.replace(".", "/") + ".py")).read_text(encoding="utf-8")
        kinds |= set(re.findall(r'^    kind = "([a-z-]+)"$', text, re.M))
    assert {r.kind for r in made} == kinds  # every kind there is was saved and loaded
