"""Shared test hygiene: figures a test drew (results' ``plot()`` returns them open, as
python-control's and matplotlib's own functions do) are closed after it, so that later tests do
not trip matplotlib's open-figure warning, which ``filterwarnings = error`` makes an error."""

from __future__ import annotations

import sys
from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
