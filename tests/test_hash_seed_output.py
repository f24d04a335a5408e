"""Output does not depend on Python's string-hash seed: a note built from a set printed its
names in a different order from one run to the next (validate on a gear-set config)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_validate_prints_the_same_under_every_hash_seed() -> None:
    config = ROOT / "configs" / "simpson_4speed.yaml"
    seen = set()
    for seed in range(6):
        done = subprocess.run(
            [sys.executable, "-m", "drivetrain_cli", "validate", str(config)],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": str(seed), "COLUMNS": "200"},
            timeout=300,
        )
        assert done.returncode == 0, done.stderr
        assert "gear couplings: B3, C0, C1" in done.stdout
        seen.add(done.stdout)
    assert len(seen) == 1
