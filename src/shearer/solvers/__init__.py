"""Compiled time integrators behind one front door, :func:`solve`.

The names below are imported from their modules when first used (PEP 562 module
``__getattr__``), not when the package is: importing a module of numba kernels loads
them from numba's cache (and the first load starts numba's compiler, about 0.3-0.5 s), so
``from shearer.solvers import TimeGrid`` (plain Python, :mod:`.settings`) loads no kernel,
and a run loads only the modules of what it uses. ``from shearer.solvers import *`` and
``dir(shearer.solvers)`` still list every name.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING

#: public name -> the module of this package that defines it
_WHERE = {
    "harmonic_block": "forcing", "harmonic_force": "forcing", "table_block": "forcing",
    "table_force": "forcing",
    "Slot": "params", "block": "params", "pack_params": "params", "pack_record": "params",
    "pack_rows": "params", "record": "params",
    "HHT": "settings", "RK4": "settings", "DormandPrince": "settings", "Newmark": "settings",
    "TimeGrid": "settings",
    "constant_mass": "signatures", "constant_stiffness": "signatures",
    "force_function": "signatures", "mass_function": "signatures",
    "monitor_function": "signatures", "no_monitor": "signatures",
    "no_nonlinear": "signatures", "nonlinear_function": "signatures",
    "rhs_function": "signatures", "stiffness_function": "signatures",
    "zero_force": "signatures",
    "Solution": "solve", "solve": "solve",
    "FirstOrderSystem": "system", "SecondOrderSystem": "system",
}

__all__ = [
    "HHT", "RK4", "DormandPrince", "Newmark", "TimeGrid", "Solution", "solve",
    "FirstOrderSystem", "SecondOrderSystem", "force_function", "nonlinear_function",
    "rhs_function", "mass_function", "stiffness_function", "monitor_function", "no_monitor",
    "no_nonlinear", "zero_force",
    "constant_mass", "constant_stiffness", "table_force", "table_block", "harmonic_force",
    "harmonic_block", "Slot", "block", "pack_params", "pack_record", "pack_rows", "record",
]


def __getattr__(name: str):
    where = _WHERE.get(name)
    if where is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{where}", __name__), name)
    globals()[name] = value  # once imported, a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


class _Package(types.ModuleType):
    """The package's module type: importing the submodule :mod:`.solve` binds the package
    attribute ``solve`` to the function, as the eager ``from .solve import solve`` did
    (the import system sets ``package.solve = <module>`` once the submodule has run)."""

    def __setattr__(self, name, value):
        if isinstance(value, types.ModuleType) and _WHERE.get(name) == name:
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


if TYPE_CHECKING:  # for type checkers and editors: the names as eager imports
    from .forcing import harmonic_block, harmonic_force, table_block, table_force
    from .params import Slot, block, pack_params, pack_record, pack_rows, record
    from .settings import HHT, RK4, DormandPrince, Newmark, TimeGrid
    from .signatures import (
        constant_mass,
        constant_stiffness,
        force_function,
        mass_function,
        monitor_function,
        no_monitor,
        no_nonlinear,
        nonlinear_function,
        rhs_function,
        stiffness_function,
        zero_force,
    )
    from .solve import Solution, solve
    from .system import FirstOrderSystem, SecondOrderSystem
