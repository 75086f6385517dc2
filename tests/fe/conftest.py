"""Small meshes for the FE tests: structured tetrahedral boxes (scikit-fem), no gmsh."""

import numpy as np
import pytest

from shearer.fe.mesh import FeMesh


def box_mesh(L, b, h, nx, ny, nz, groups=True) -> FeMesh:
    """A box [0, L] x [0, b] x [0, h] split into 6 nx ny nz tetrahedra, with the node
    groups ``root`` (x = 0) and ``tip`` (x = L)."""
    from skfem import MeshTet

    m = MeshTet.init_tensor(np.linspace(0, L, nx + 1), np.linspace(0, b, ny + 1),
                            np.linspace(0, h, nz + 1))
    p = np.ascontiguousarray(m.p.T)
    g = {}
    if groups:
        g = {"root": np.flatnonzero(np.isclose(p[:, 0], 0.0)),
             "tip": np.flatnonzero(np.isclose(p[:, 0], L))}
    return FeMesh(p, np.ascontiguousarray(m.t.T).astype(np.int64), g, "box")


@pytest.fixture
def box():
    return box_mesh
