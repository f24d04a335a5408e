"""The package version (one place; the package, its files and `--version` read it)."""

__version__ = "0.1.0"
