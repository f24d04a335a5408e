"""`drivetrain tolerance`: Monte Carlo over the batched solver."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis.tolerance import draw
from drivetrain_cli.cli import app
from drivetrain_cli.errors import ModelError

ROOT = Path(__file__).resolve().parents[1]
ONE_SPRING = """\
name: one_spring
network:
  inertias:
    - {name: a, inertia: 0.1 kg*m^2}
    - {name: b, inertia: 0.3 kg*m^2}
  couplings:
    - {type: shaft, name: spring, between: [a, b], stiffness: 2000 N*m/rad}
tolerances:
  - path: network.couplings.spring.stiffness
    normal: SPREAD
"""


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def write(tmp_path: Path, text: str, name: str = "c.yaml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("spread", ["1 %", "20 N*m/rad", "0.5 %"])
def test_one_spring_spread_is_half_the_stiffness_spread(tmp_path: Path, spread: str) -> None:
    """σ_f/f = ½·σ_k/k to first order; with 40,000 samples the estimate of σ carries a relative
    standard error of 1/√(2N) = 0.35 %, so 2 % would catch a missing or doubled ½."""
    config = write(tmp_path, ONE_SPRING.replace("SPREAD", spread))
    code, out, err = run(
        "tolerance", config, "--samples", "40000", "--seed", "7", "--json", "--out",
        str(tmp_path / "o"),
    )  # fmt: skip
    assert code == 0, err
    mode = json.loads(out)["modes"][0]
    sigma_k = 20.0 if spread != "0.5 %" else 10.0
    assert mode["std_hz"] / mode["nominal_hz"] == pytest.approx(0.5 * sigma_k / 2000.0, rel=0.02)
    f0 = np.sqrt(2000.0 * (1 / 0.1 + 1 / 0.3)) / (2 * np.pi)
    assert mode["nominal_hz"] == pytest.approx(f0, rel=1e-12)
    assert mode["q01_hz"] < mode["mean_hz"] < mode["q99_hz"]
    assert sum(mode["histogram"]["counts"]) == 40000


def test_same_seed_same_bytes_other_seed_differs(tmp_path: Path) -> None:
    config = write(tmp_path, ONE_SPRING.replace("SPREAD", "2 %"))
    outs = []
    for seed in ("1", "1", "2"):
        code, out, err = run(
            "tolerance", config, "--samples", "500", "--seed", seed, "--json", "--no-plots",
            "--out", str(tmp_path / "o"),
        )  # fmt: skip
        assert code == 0, err
        outs.append(out)
    assert outs[0] == outs[1] and outs[0] != outs[2]


def test_rwd_with_tolerances_and_firing_probability(tmp_path: Path) -> None:
    text = (ROOT / "configs" / "rwd_propshaft.yaml").read_text() + (
        "tolerances:\n"
        "  - {path: network.couplings.clutch.stiffness, normal: 15 %}\n"
        "  - {path: network.inertias.f.inertia, uniform: 0.01 kg*m^2}\n"
    )
    config = write(tmp_path, text)
    code, out, err = run("tolerance", config, "--samples", "2000", "--json", "--out", str(tmp_path))
    assert code == 0, err
    payload = json.loads(out)
    assert [p["distribution"] for p in payload["parameters"]] == ["normal", "uniform"]
    assert payload["parameters"][0]["width"] == pytest.approx(0.15 * 1500.0)
    for mode in payload["modes"]:
        assert 0.0 <= mode["p_firing_in_range"] <= 1.0
        assert mode["std_hz"] >= 0.0
    assert (tmp_path / "tolerance.png").is_file()


def test_bad_tolerance_path_names_file_line_and_nearby(tmp_path: Path) -> None:
    config = write(
        tmp_path,
        ONE_SPRING.replace("SPREAD", "1 %").replace("spring.stiffness", "spring.stifness"),
    )
    code, _, err = run("tolerance", config, "--samples", "100", "--out", str(tmp_path / "o"))
    assert code == 2 and "Traceback" not in err
    assert f"{config}:9: tolerances.0.path" in err
    assert "network.couplings.spring.stiffness" in err
    assert not (tmp_path / "o").exists()


def test_both_distributions_refused(tmp_path: Path) -> None:
    config = write(tmp_path, ONE_SPRING.replace("SPREAD", "1 %") + "    uniform: 2 %\n")
    code, _, err = run("tolerance", config, "--out", str(tmp_path / "o"))
    assert code == 2 and "exactly one of 'normal'" in err


def test_draw_refuses_non_positive_samples() -> None:
    with pytest.raises(ModelError, match="smaller spread"):
        draw([1.0], ["normal"], [0.5], 1000, 0)


def test_failure_rate_of_each_check_over_the_samples(tmp_path: Path) -> None:
    """k ~ N(k₀, σ²) and f = f₀·√(k/k₀): a limit L fails where k > k₀·(L/f₀)², so the failure
    rate is exactly 1 − Φ((k₀(L/f₀)² − k₀)/σ); 40,000 samples estimate it to ±0.2 % (1 SE)."""
    from scipy.stats import norm

    f0 = float(np.sqrt(2000.0 * (1 / 0.1 + 1 / 0.3)) / (2 * np.pi))
    below, clear_from = 1.004 * f0, 1.008 * f0  # [Hz]; the band's low edge is clear_from
    checks = (
        "checks:\n"
        f"  - {{type: mode-frequency, mode: 1, below: {below!r} Hz}}\n"
        f"  - {{type: order-clearance, order: 1, rpm: [{60 * clear_from / 0.99!r}, {600 * f0!r}],"
        " margin_percent: 1}\n"
        "  - {type: transmissibility, response: b, excite: a, at: 5 Hz, below: 2}\n"
    )
    config = write(tmp_path, ONE_SPRING.replace("SPREAD", "1 %") + checks)
    code, out, err = run(
        "tolerance", config, "--samples", "40000", "--seed", "3", "--json", "--no-plots",
        "--out", str(tmp_path / "o"),
    )  # fmt: skip
    assert code == 0, err
    rates = json.loads(out)["checks"]
    for rate, limit in zip(rates[:2], (below, clear_from), strict=True):
        expected = 1.0 - norm.cdf((2000.0 * (limit / f0) ** 2 - 2000.0) / 20.0)
        se = np.sqrt(expected * (1 - expected) / 40000)
        assert rate["evaluated"] and abs(rate["failure_rate"] - expected) < 4 * se
        assert rate["failures"] == round(rate["failure_rate"] * 40000)
    assert not rates[2]["evaluated"] and "not evaluated per sample" in rates[2]["note"]
