"""Timings with model and output size (issue 11). A script: prints figures, asserts nothing.

    python benchmarks/bench_scale.py [--rounds N] [--quick]

Each figure comes with a baseline measured in the same run (interleaved medians) and the ratio:

6. ``assemble`` of a 1,000- and a 10,000-DOF chain (targets 20 ms and 200 ms; the baseline of
   the 10,000 chain is ten times the 1,000 chain, so a ratio near 1 is linear growth);
7. ``solve_modes(system, 20)`` on the 10,000-DOF chain, and the process ``drivetrain modes
   chain.yaml --modes 20 --json --no-plots`` (target 2 s), against a bare python start-up, with
   the share of it that the config load takes (the rest is the analysis and the outputs);
8. a damped FRF (a damper on every shaft, 5 % modal damping) of a 1,000-DOF chain at 2,000
   frequencies: time and peak memory (targets 10 s, 2 GiB), against the bare eigen-solution
   ``numpy.linalg.eig`` of its 2n-state matrix, the O(n³) part it cannot avoid;
9. the process ``frf paper.yaml --points 100000 --json --no-plots`` against the FRF computation
   in-process plus a bare start-up (target <= 3x), and its peak memory (target 150 MiB);
10. ``batch --jobs 2 --no-plots`` on a folder of two copies of every ``configs/*.yaml`` against
    ``--jobs 1`` (target: the parallel run 1.5x faster, i.e. a ratio <= 0.67); and, for the
    record, against ``--jobs 1`` run with one BLAS thread (``OPENBLAS_NUM_THREADS=1``), as the
    workers run, so that the part of the gain that is BLAS threads rather than processes shows;
    then the best a split in two can do here (two ``--jobs 1`` runs on half the folder each,
    side by side, their start-ups in parallel), the machine's own parallelism in the same run
    (two CPU-bound processes side by side against one: 1.0 on two free cores), and the batch
    on eight copies, where the serial start-up is shared by four times the work.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import interleaved, line, peak_mib, processes

from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.model import Inertia, Network, Shaft, assemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"
BARE = [sys.executable, "-c", "import numpy, scipy.linalg"]
PAIR = (
    "import subprocess, sys; ps = [subprocess.Popen(sys.argv[1:]) for _ in range(2)]; "
    "[p.wait() for p in ps]"
)
SPLIT = (  # two commands side by side: python -c SPLIT first ... -- second ...
    "import subprocess, sys; i = sys.argv.index('--'); "
    "ps = [subprocess.Popen(c) for c in (sys.argv[1:i], sys.argv[i + 1 :])]; [p.wait() for p in ps]"
)


def chain(n: int, damping: float = 0.0) -> Network:
    """n inertias of 0.5-1.5 kg·m² on shafts of 0.7-1.3e4 N·m/rad, free-free."""
    inertias = tuple(Inertia(f"n{k}", 1.0 + 0.5 * np.sin(k)) for k in range(n))
    shafts = tuple(
        Shaft(f"s{k}", f"n{k}", f"n{k + 1}", 1e4 * (1.0 + 0.3 * np.cos(k)), damping)
        for k in range(n - 1)
    )
    return Network(f"chain{n}", inertias, shafts)


def chain_yaml(n: int) -> str:
    lines = [f"name: chain{n}", "network:", "  inertias:"]
    lines += [f"    - {{name: n{k}, inertia: {float(1.0 + 0.5 * np.sin(k))!r}}}" for k in range(n)]
    lines.append("  couplings:")
    lines += [
        f"    - {{type: shaft, between: [n{k}, n{k + 1}], stiffness: "
        f"{float(1e4 * (1.0 + 0.3 * np.cos(k)))!r}}}"
        for k in range(n - 1)
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    rounds = args.rounds
    exe = shutil.which("drivetrain")
    cli = [exe] if exe else [sys.executable, "-m", "drivetrain_cli"]

    small, large = chain(1000), chain(10_000)
    t = interleaved({"1k": lambda: assemble(small), "10k": lambda: assemble(large)}, rounds)
    line("6. assemble, 1,000-DOF chain", t["1k"], 20e-3, "<= 20 ms; baseline the target")
    line("   assemble, 10,000-DOF chain", t["10k"], 10 * t["1k"], "<= 200 ms; baseline 10x 1k")

    system = assemble(large)
    t = interleaved(
        {"modes": lambda: solve_modes(system, 20), "assemble": lambda: assemble(large)}, rounds
    )
    line(
        "7. solve_modes(system, 20), 10,000-DOF chain",
        t["modes"],
        t["assemble"],
        "<= 2 s; baseline its assembly",
        unit="s",
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "chain.yaml").write_text(chain_yaml(10_000))
        out = str(folder / "out")
        command = [*cli, "modes", "chain.yaml", "--modes", "20", "--json", "--no-plots"]
        t = processes(
            {"modes": [*command, "--out", out], "bare": BARE}, max(3, rounds // 2), folder
        )
        line(
            "   process `modes chain10000.yaml --modes 20 --json --no-plots`",
            t["modes"],
            t["bare"],
            "<= 2 s; baseline bare start-up",
            unit="s",
        )
        t_load = interleaved({"load": lambda: load(folder / "chain.yaml")}, 1)
        line(
            "   of which the config load (in-process)",
            t_load["load"],
            t["modes"],
            "ratio: its share of the process",
            unit="s",
        )

        damped = chain(1000, damping=5.0)
        frf_script = (
            f"import numpy as np, sys; sys.path.insert(0, {str(Path(__file__).parent)!r})\n"
            "from bench_scale import chain\n"
            "from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes\n"
            "from drivetrain_cli.model import assemble\n"
            "modal = solve_modes(assemble(chain(1000, damping=5.0)))\n"
            "frequency_response(modal, frequency_grid(0.01, 50.0, 2000), 'n0')\n"
        )
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", frf_script], check=True)
        wall = time.perf_counter() - start
        peak = peak_mib([sys.executable, "-c", frf_script], folder)
        modal = solve_modes(assemble(damped))
        m = modal.system.size - modal.n_rigid
        S = np.zeros((2 * m, 2 * m))
        S[:m, m:] = np.eye(m)
        S[m:, :m] = -np.diag(modal.omega[modal.n_rigid :] ** 2)
        S[m:, m:] = -(modal.shapes[:, 1:].T @ modal.system.C @ modal.shapes[:, 1:])
        start = time.perf_counter()
        np.linalg.eig(S)
        eig = time.perf_counter() - start
        line(
            "8. damped FRF, 1,000-DOF chain x 2,000 frequencies (process)",
            wall,
            eig,
            "<= 10 s; baseline numpy.linalg.eig(S)",
            unit="s",
        )
        line("   its peak memory", peak, 2048.0, "<= 2 GiB; baseline the target", unit="MiB")

        loaded = load(PAPER)
        paper = assemble(loaded.network())
        grid = frequency_grid(0.5, 500.0, 100_000)
        paper_modal = solve_modes(paper)
        t_frf = interleaved({"frf": lambda: frequency_response(paper_modal, grid, "f")}, rounds)
        command = [
            *cli,
            "frf",
            str(PAPER),
            "--points",
            "100000",
            "--json",
            "--no-plots",
            "--out",
            out,
        ]
        t = processes({"frf": command, "bare": BARE}, max(3, rounds // 2), folder)
        line(
            "9. process `frf paper.yaml --points 100000 --json --no-plots`",
            t["frf"],
            t_frf["frf"] + t["bare"],
            "<= 3x FRF + bare start-up",
            unit="s",
        )
        line(
            "   its peak memory",
            peak_mib(command, folder),
            peak_mib(BARE, folder),
            "<= 150 MiB; baseline bare start-up",
            unit="MiB",
        )

        configs = folder / "configs"
        configs.mkdir()
        for k in range(2):
            for path in sorted((ROOT / "configs").glob("*.yaml")):
                (configs / f"{path.stem}_{k}.yaml").write_bytes(path.read_bytes())
        n_configs = len(list(configs.iterdir()))
        batch = [*cli, "batch", str(configs), "--no-plots"]
        one_blas = ["env", "OPENBLAS_NUM_THREADS=1", "OMP_NUM_THREADS=1"]
        t = processes(
            {
                "2": [*batch, "--jobs", "2", "--out", str(folder / "b2")],
                "1": [*batch, "--jobs", "1", "--out", str(folder / "b1")],
                "1 blas": [*one_blas, *batch, "--jobs", "1", "--out", str(folder / "b1b")],
            },
            max(5, rounds),
            folder,
        )
        line(
            f"10. batch --jobs 2 --no-plots, {n_configs} configs",
            t["2"],
            t["1"],
            "ratio <= 0.67 (1.5x faster); baseline --jobs 1",
            unit="s",
        )
        line(
            "    the same against --jobs 1 with one BLAS thread",
            t["2"],
            t["1 blas"],
            "none, for the record; baseline --jobs 1, OPENBLAS_NUM_THREADS=1",
            unit="s",
        )
        # the best split in two on this machine: two --jobs 1 batches of half the folder each,
        # side by side, one BLAS thread each (as the workers): their start-ups run in parallel
        halves = [folder / "half0", folder / "half1"]
        for k, path in enumerate(sorted(configs.iterdir())):
            halves[k % 2].mkdir(exist_ok=True)
            (halves[k % 2] / path.name).write_bytes(path.read_bytes())
        split = [sys.executable, "-c", SPLIT]
        for k, half in enumerate(halves):
            split += ["--"] if k else []
            split += [*one_blas, *cli, "batch", str(half), "--no-plots", "--jobs", "1"]
            split += ["--out", str(folder / f"h{k}")]
        t = processes(
            {"split": split, "1": [*batch, "--jobs", "1", "--out", str(folder / "b1")]},
            max(5, rounds),
            folder,
        )
        line(
            "    two --jobs 1 runs on half the folder each, side by side",
            t["split"],
            t["1"],
            "none: the best a split in two gets here; baseline --jobs 1",
            unit="s",
        )
        # the machine's own parallelism in this run: two CPU-bound processes side by side
        # against one (1.0 on two free cores; a shared VM's second core comes and goes)
        spin = [sys.executable, "-c", "s = 0\nfor i in range(4_000_000): s += i"]
        pair = [sys.executable, "-c", PAIR, *spin]
        t = processes({"pair": pair, "one": spin}, max(5, rounds), folder)
        line(
            "    two CPU-bound processes side by side, against one",
            t["pair"],
            t["one"],
            "none, for the record: 1.0 is two free cores",
            unit="s",
        )
        # eight copies: the serial start-up shared by four times the work
        big = folder / "configs8"
        big.mkdir()
        for k in range(8):
            for path in sorted((ROOT / "configs").glob("*.yaml")):
                (big / f"{path.stem}_{k}.yaml").write_bytes(path.read_bytes())
        batch = [*cli, "batch", str(big), "--no-plots"]
        t = processes(
            {
                "2": [*batch, "--jobs", "2", "--out", str(folder / "c2")],
                "1": [*batch, "--jobs", "1", "--out", str(folder / "c1")],
            },
            max(3, rounds // 2),
            folder,
        )
        line(
            f"    batch --jobs 2 --no-plots, {len(list(big.iterdir()))} configs",
            t["2"],
            t["1"],
            "ratio <= 0.67 (1.5x faster); baseline --jobs 1",
            unit="s",
        )
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}")


if __name__ == "__main__":
    main()
