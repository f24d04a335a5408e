"""Timings of the core (issues 2 and 11). A script: prints figures, asserts nothing.

    python benchmarks/bench_core.py [--rounds N]

Every figure is printed with a baseline measured in the same run, interleaved, as medians, and
their ratio (the machine is shared, so the ratio is the figure to read):

1. one eigen-solution of the paper model from an assembled System, against
   ``scipy.linalg.eigh(K, M)`` on the same matrices (target <= 3x);
2. from a Network, assemble + solve, against openTorsion's build + solve of the same model
   (a 14-DOF chain both can express; target <= 0.5x; skipped when openTorsion is not installed),
   and the paper Network's assemble + solve next to it;
3. the YAML load of configs/paper.yaml (parse + validate + build), against a bare
   ``yaml.safe_load`` of the same text (target <= 1 ms);
4. the FRF of every DOF on 10,000 frequencies, against numpy modal superposition
   (target <= 1.5x);
5. the process ``drivetrain modes configs/paper.yaml --json --no-plots``, against a bare
   ``python -c 'import numpy, scipy.linalg'`` (target <= 1.3x);
6. the first load of a config in a fresh process (the validators of its sections built, see
   config/deferred.py), timed inside the process, against the steady-state load of the same
   file, for a template, a network and an RWD network (for the record).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import scipy.linalg
import yaml
from _timing import interleaved, line, processes

from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.model import Inertia, Network, Shaft, assemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"


def chain_pair(n: int = 14):
    """The same n-DOF chain for drivetrain (a Network) and openTorsion (a build function)."""
    inertias = [0.01 * (1 + i) for i in range(n)]
    stiffness = [1e4 * (1 + i) for i in range(n - 1)]
    network = Network(
        "chain",
        tuple(Inertia(f"n{i}", J) for i, J in enumerate(inertias)),
        tuple(Shaft(f"s{i}", f"n{i}", f"n{i + 1}", k) for i, k in enumerate(stiffness)),
    )
    try:
        import opentorsion as ot
    except ImportError:
        return network, None

    def ot_build_solve():
        shafts = [ot.Shaft(i, i + 1, k=k) for i, k in enumerate(stiffness)]
        disks = [ot.Disk(i, J) for i, J in enumerate(inertias)]
        return ot.Assembly(shafts, disk_elements=disks).undamped_modal_analysis()

    return network, ot_build_solve


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=15)
    rounds = parser.parse_args().rounds

    system = assemble(load(PAPER).network())
    K, M = system.K, system.M
    t = interleaved(
        {"ours": lambda: solve_modes(system), "eigh": lambda: scipy.linalg.eigh(K, M)},
        rounds,
        inner=200,
    )
    line(
        "1. eigen-solution, paper model (System -> ModalResult)",
        t["ours"],
        t["eigh"],
        "<= 3x scipy.linalg.eigh(K, M)",
    )

    network, ot_solve = chain_pair()
    paper_network = load(PAPER).network()
    cases = {
        "ours": lambda: solve_modes(assemble(network)),
        "paper": lambda: solve_modes(assemble(paper_network)),
    }
    if ot_solve is not None:
        cases["ot"] = ot_solve
    t = interleaved(cases, rounds, inner=100)
    if ot_solve is not None:
        from importlib.metadata import version

        line(
            f"2. assemble + solve, 14-DOF chain (openTorsion {version('opentorsion')})",
            t["ours"],
            t["ot"],
            "<= 0.5x openTorsion build + solve",
        )
        line(
            "   assemble + solve, paper Network (14 DOFs, geared)",
            t["paper"],
            t["ot"],
            "reference: openTorsion's chain",
        )
    else:
        print("2. openTorsion is not installed: pip install opentorsion==0.3.2 to measure")
        print(f"   assemble + solve, paper Network: {t['paper'] * 1e3:.3f} ms")

    text = PAPER.read_text()
    t = interleaved(
        {"load": lambda: load(PAPER).network(), "yaml": lambda: yaml.safe_load(text)},
        rounds,
        inner=20,
    )
    line(
        "3. YAML load of configs/paper.yaml (parse, validate, build)",
        t["load"],
        t["yaml"],
        "<= 1 ms; baseline yaml.safe_load",
    )

    modal = solve_modes(system)
    grid = frequency_grid(0.5, 500.0, 10_000)
    force = system.selector("f")
    zeta = np.where(modal.omega > 0.0, 0.05, 0.0)

    def numpy_modal_sum():
        w = 2 * np.pi * grid
        wr = modal.omega
        denominator = wr[:, None] ** 2 - w[None, :] ** 2 + 2j * (zeta * wr)[:, None] * w[None, :]
        return modal.shapes @ ((modal.shapes.T @ force)[:, None] / denominator)

    t = interleaved(
        {"ours": lambda: frequency_response(modal, grid, "f"), "numpy": numpy_modal_sum},
        rounds,
        inner=5,
    )
    line(
        "4. FRF, 14 DOFs x 10,000 frequencies",
        t["ours"],
        t["numpy"],
        "<= 1.5x numpy modal superposition",
    )

    exe = shutil.which("drivetrain")
    cli = [exe] if exe else [sys.executable, "-m", "drivetrain_cli"]
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "out")
        t = processes(
            {
                "modes": [*cli, "modes", str(PAPER), "--json", "--no-plots", "--out", out],
                "bare": [sys.executable, "-c", "import numpy, scipy.linalg"],
            },
            max(5, rounds // 2),
            Path(tmp),
        )
    line(
        "5. process `drivetrain modes paper.yaml --json --no-plots`",
        t["modes"],
        t["bare"],
        "<= 1.3x python -c 'import numpy, scipy.linalg'",
        unit="s",
    )
    # the first load, timed inside fresh processes (a process's own start and teardown would
    # drown it), against the steady-state load of the same file in the same process
    timing = (
        "import sys, time, warnings; warnings.simplefilter('ignore')\n"
        "from drivetrain_cli.config import load\n"
        "t = time.perf_counter(); load(sys.argv[1]); first = time.perf_counter() - t\n"
        "t = time.perf_counter(); [load(sys.argv[1]) for _ in range(20)]\n"
        "print(first, (time.perf_counter() - t) / 20)"
    )
    for k, name in enumerate(("paper", "two_gear_network", "rwd_propshaft")):
        path = str(ROOT / "configs" / f"{name}.yaml")
        runs = [
            subprocess.run(
                [sys.executable, "-c", timing, path], capture_output=True, text=True, check=True
            ).stdout.split()
            for _ in range(max(5, rounds))
        ]
        first, steady = (statistics.median(float(r[i]) for r in runs) for i in (0, 1))
        line(
            f"{'6.' if k == 0 else '  '} first load of {name}.yaml in a fresh process",
            first,
            steady,
            "none, for the record; baseline its steady-state load",
        )
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}")


if __name__ == "__main__":
    main()
