"""Issue 8 item 5: a DOF the user asks to keep is kept, also when a mesh next to it is made
rigid; a DOF that cannot be lumped away says which nodes it holds. And reduce_network builds
the same models while assembling fewer times (issue 11)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import drivetrain_cli.analysis.reduction as reduction
from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError

RWD = "configs/rwd_propshaft.yaml"
runner = CliRunner()


def test_guyan_keeps_a_dof_beyond_a_rigidized_mesh() -> None:
    """Keeping e, d, v: the pinion pn is not kept, so the pn-d mesh is made rigid and pn folds
    into d; d stays a DOF of the reduced model, under its own name."""
    red = reduction.reduce_network(load(RWD).network(), ["e", "d", "v"], "guyan")
    assert red.kept == ("e", "d", "v") and red.reduced.dofs == ("e", "d", "v")
    full, reduced = solve_modes(red.full), solve_modes(red.reduced)
    assert reduced.n_rigid == 1
    # Guyan is a Ritz method: the surging mode is bounded from above, and close (0.2 %)
    surging_full, surging_red = full.frequencies_hz[1], reduced.frequencies_hz[1]
    assert surging_full < surging_red < surging_full * 1.005
    # the kept coordinates are the full model's: a rigid rotation of e turns d at its speed ratio
    rigid = reduced.shapes[:, 0]
    ratio_full = full.shapes[red.kept_index, 0]
    np.testing.assert_allclose(
        rigid / rigid[0], ratio_full / ratio_full[0] / red.scale * red.scale[0]
    )


def test_reduce_cli_keeps_d(tmp_path) -> None:
    args = ["reduce", RWD, "--method", "guyan", "--keep", "e", "--keep", "d", "--keep", "v"]
    result = runner.invoke(app, [*args, "--no-plots", "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["kept"] == ["e", "d", "v"]


def test_lumped_names_what_a_dof_holds() -> None:
    with pytest.raises(ModelError, match=r"DOF 'os' cannot be lumped away \(it holds gi, cs"):
        reduction.reduce_network(load(RWD).network(), ["e", "d", "v"], "lumped")


@pytest.mark.parametrize("method", ["lumped", "guyan"])
def test_reduce_assembles_three_times(monkeypatch, method: str) -> None:
    """The full model, the rigidized one and (lumped) the reduced network: no assembly per
    removed DOF. The paper's reduction is unchanged (tests/test_reduction_paper.py)."""
    calls = []
    real = reduction.assemble
    monkeypatch.setattr(reduction, "assemble", lambda n: calls.append(n.name) or real(n))
    reduction.reduce_network(load("configs/paper.yaml").network(), None, method)
    assert len(calls) == (3 if method == "lumped" else 2)
