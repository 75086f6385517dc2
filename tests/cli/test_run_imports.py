"""What a run imports (issue 12, "Fast end to end"): each library only where it is used.

Each check runs in a fresh interpreter and reads ``sys.modules``; nothing here is timed
(the times are ``benchmarks/cli_wall.py`` and ``benchmarks/pipeline.py``)."""

from __future__ import annotations

import json
import subprocess
import sys


def _modules_after(code: str, names) -> list[str]:
    """The ``names`` in ``sys.modules`` after ``code`` ran in a fresh interpreter."""
    probe = (f"{code}\nimport sys, json\n"
             f"print(json.dumps([m for m in {list(names)!r} if m in sys.modules]))")
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_a_run_without_figures_imports_neither_matplotlib_nor_scipy_optimize(tmp_path):
    """`shearer run traction-swing --no-plots`: no figure library, and the fractal shoe
    law's root solves use shearer.contact.roots, not scipy.optimize."""
    code = ("from shearer.cli import main; import sys; sys.argv = ['shearer', 'run', "
            f"'traction-swing', '--duration', '0.05', '--no-plots', '--out', "
            f"{str(tmp_path / 'run')!r}]\n"
            "try:\n    main()\nexcept SystemExit as e:\n    assert not e.code, e.code")
    found = _modules_after(code, ("matplotlib", "scipy.optimize", "shearer.contact.roots",
                                  "shearer.contact.fractal_shoe"))
    assert found == ["shearer.contact.roots", "shearer.contact.fractal_shoe"]
    assert (tmp_path / "run" / "summary.csv").exists()


def test_the_figures_import_no_pyplot(tmp_path):
    """The run's figures are drawn by the Agg canvas, without pyplot (no backend chosen,
    no GUI library looked for)."""
    code = ("from shearer.cli import main; import sys; sys.argv = ['shearer', 'run', "
            f"'traction-swing', '--duration', '0.05', '--out', {str(tmp_path / 'run')!r}]\n"
            "try:\n    main()\nexcept SystemExit as e:\n    assert not e.code, e.code")
    assert _modules_after(code, ("matplotlib", "matplotlib.pyplot",
                                 "matplotlib.backends.backend_agg")) == [
        "matplotlib", "matplotlib.backends.backend_agg"]
    assert (tmp_path / "run" / "displacements.png").stat().st_size > 0


def test_the_solvers_package_loads_no_kernel_until_one_is_used():
    """`import shearer.solvers` and its plain-Python names (TimeGrid, the settings) load
    no numba kernel; a kernel's name loads its module."""
    assert _modules_after("import shearer.solvers\nfrom shearer.solvers import TimeGrid, "
                          "Newmark, HHT", ("numba", "shearer.solvers.solve")) == []
    assert _modules_after("from shearer.solvers import table_force",
                          ("numba", "shearer.solvers.forcing",
                           "shearer.solvers.runge_kutta")) == [
        "numba", "shearer.solvers.forcing"]


def test_the_solvers_names_are_the_eager_ones():
    """Every name of __all__ is what its module defines, `solve` is the function even
    after its submodule was imported by name, and a star import gives them all."""
    code = ("import importlib, sys, types, shearer.solvers as S\n"
            "import shearer.solvers.solve\n"
            "mod = sys.modules['shearer.solvers.solve']\n"
            "assert isinstance(S.solve, types.FunctionType) and S.solve is mod.solve\n"
            "from shearer.solvers import solve; assert solve is mod.solve\n"
            "ns = {}; exec('from shearer.solvers import *', ns)\n"
            "for n in S.__all__:\n"
            "    m = importlib.import_module('shearer.solvers.' + S._WHERE[n])\n"
            "    assert ns[n] is getattr(m, n) is getattr(S, n), n\n"
            "assert set(S.__all__) <= set(dir(S))\n"
            "try:\n    S.not_a_name\nexcept AttributeError:\n    pass\n"
            "else:\n    raise AssertionError('no AttributeError')")
    assert _modules_after(code, ("shearer.solvers.solve",)) == ["shearer.solvers.solve"]
