"""Shared by every test folder: the conftest.py files are plugins, not test modules.

With ``--doctest-modules`` (pyproject.toml) pytest would also import each folder's
conftest.py as a module named ``conftest`` to look for doctests; two folders' conftests
then clash ("import file mismatch") whenever both folders are named on the command
line. They hold no doctests, so they are not collected as modules (pytest still loads
them as the folders' plugins)."""

import pytest

collect_ignore_glob = ["*/conftest.py"]


@pytest.fixture(autouse=True, scope="session")
def _fe_cache_in_a_temporary_folder(tmp_path_factory):
    """The FE disk cache (shearer.fe.housing, $SHEARER_FE_CACHE) of every test goes to a
    temporary folder, not ~/.cache: the cugh, fatigue and FE tests mesh the housing and
    their subprocesses inherit the variable (the cache tests point it elsewhere
    themselves)."""
    import os

    old = os.environ.get("SHEARER_FE_CACHE")
    os.environ["SHEARER_FE_CACHE"] = str(tmp_path_factory.mktemp("fe_cache"))
    yield
    if old is None:
        os.environ.pop("SHEARER_FE_CACHE", None)
    else:
        os.environ["SHEARER_FE_CACHE"] = old
