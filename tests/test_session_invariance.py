"""Declaration order and names change nothing in two results added without such a test: a pure
damper's torque response (frf) and the harmonic balance of sources (nlfrf --rpm)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from invariance import permuted, renamed

import drivetrain_cli as dt

CONFIGS = Path(__file__).parent / "configs"


def _load(tmp_path: Path, data: dict) -> dt.Driveline:
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return dt.load(path)


@pytest.mark.parametrize("seed", [1, 2])
def test_damper_torque_response_invariant(tmp_path: Path, seed: int) -> None:
    data = yaml.safe_load((CONFIGS / "two_disc_damper.yaml").read_text())
    grid = np.linspace(1.0, 40.0, 30)
    base = dt.load(CONFIGS / "two_disc_damper.yaml").frf(frequencies_hz=grid,
                                                          response_coupling=["d", "s"])  # fmt: skip
    other, back = renamed(permuted(data, seed), seed)
    new = {v: k for k, v in back.items()}
    result = _load(tmp_path, other).frf(frequencies_hz=grid,
                                        response_coupling=[new["d"], new["s"]])  # fmt: skip
    a, b = base.to_dict()["torque"], result.to_dict()["torque"]
    for name in ("d", "s"):
        np.testing.assert_allclose(b[new[name]]["abs"], a[name]["abs"], rtol=1e-10)
        np.testing.assert_allclose(b[new[name]]["deg"], a[name]["deg"], rtol=0, atol=1e-7)


def test_sources_harmonic_balance_invariant(tmp_path: Path) -> None:
    data = yaml.safe_load((CONFIGS / "two_sources_mesh.yaml").read_text())
    base = dt.load(CONFIGS / "two_sources_mesh.yaml").nlfrf(rpm=(500.0, 3000.0), harmonics=4)
    other, back = renamed(permuted(data, 3), 3)
    result = _load(tmp_path, other).nlfrf(rpm=(500.0, 3000.0), harmonics=4)
    assert len(result.branches) == len(base.branches)
    for b0, b1 in zip(base.branches, result.branches, strict=True):
        np.testing.assert_allclose(b1.omega, b0.omega, rtol=1e-9)
        for dof in base.dofs:
            new = next(k for k, v in back.items() if v == dof)
            i0, i1 = base.dofs.index(dof), result.dofs.index(new)
            np.testing.assert_allclose(b1.amplitude[:, i1], b0.amplitude[:, i0], rtol=1e-8,
                                       atol=1e-12 * b0.amplitude.max())  # fmt: skip
