"""Configs: schema, YAML loading with line numbers, and compilation into networks."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError
from ..model import Network
from ..model.network import tagged
from .build import build_network
from .loader import parse_yaml, read_text, validate
from .schema import DrivetrainConfig

__all__ = ["ConfigError", "DrivetrainConfig", "LoadedConfig", "load"]


@dataclass(frozen=True)
class LoadedConfig:
    """A validated config with what is needed to report errors against its file."""

    path: str
    name: str
    config: DrivetrainConfig
    lines: dict[tuple[str, ...], int]

    def network(self, *, dmf: bool = False, engaged: str | None = None) -> Network:
        """The driveline as a network; ``engaged`` overrides the config's gear."""
        config = self.config
        if engaged is not None:
            if config.transmission is None:
                raise ConfigError("--engaged needs a 'transmission:' config", file=self.path)
            tm = config.transmission.model_copy(update={"engaged": engaged})
            config = config.model_copy(update={"transmission": tm})
        name = self.name if engaged is None else tagged(self.name, f"gear {engaged}")
        try:
            return build_network(config, name, dmf=dmf)
        except ConfigError as exc:
            if engaged is not None and exc.field == "transmission.engaged":
                # the bad gear came from the command line, not from the file's line
                raise ConfigError(f"--engaged {engaged}: {exc.message}", file=self.path) from None
            raise self.locate(exc) from None

    def locate(self, exc: ConfigError) -> ConfigError:
        """``exc`` with this file and the line of its field filled in."""
        line = exc.line
        if line is None and exc.field:
            parts = tuple(exc.field.split("."))
            for cut in range(len(parts), -1, -1):
                if parts[:cut] in self.lines:
                    line = self.lines[parts[:cut]]
                    break
        return ConfigError(exc.message, file=exc.file or self.path, line=line, field=exc.field)


def load(path: str | Path) -> LoadedConfig:
    """Read, parse and validate a config file, and check that its network builds."""
    path = Path(path)
    text = read_text(path)
    data, lines = parse_yaml(text, str(path))
    config = validate(data, lines, str(path))
    loaded = LoadedConfig(str(path), config.name or path.stem, config, lines)
    loaded.network()
    return loaded
