"""The one interface of the model's alternative formulations (docs/model.md §17): a parameter whose
value chooses one module of a package, each module the same few names. The fluid closures
(flow/fluid_closures/), the grain counts (grain_count_closures/) and the irregular bed's readings of
eq. (1) (beds/bed_height_readings/) are each one ``Alternatives``.

A new formulation is one module with the names the package asks for, one entry where the package
builds its ``Alternatives`` and its name in the parameter's choices (parameters.py, which must not
import the modules: it loads without numpy); the two are checked against each other on import.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import ModuleType


class Alternatives(Mapping):
    """{value of ``parameter``: its module}, in the order of the parameter's ``choices``."""

    def __init__(self, parameter: str, choices: tuple[str, ...], modules: dict[str, ModuleType], names: tuple):
        if tuple(modules) != tuple(choices):
            raise ImportError(
                f"{parameter}: the modules {tuple(modules)} differ from the parameter's choices {choices}"
            )
        for value, module in modules.items():
            missing = [name for name in names if not hasattr(module, name)]
            if missing:
                raise ImportError(f"{parameter} {value!r} ({module.__name__}) lacks {', '.join(missing)}")
        self.parameter = parameter
        self._modules = dict(modules)

    def __getitem__(self, value: str) -> ModuleType:
        if value not in self._modules:
            raise ValueError(f"{self.parameter} must be one of {', '.join(self._modules)}, got {value!r}")
        return self._modules[value]

    def __iter__(self):
        return iter(self._modules)

    def __len__(self) -> int:
        return len(self._modules)
