"""An independent reference for the axisymmetric transport: the capacity of spheres on the
axis of a closed cylinder, by a finite-volume solve of Laplace's equation in (r, z).

Quasi-steady evaporation with Stefan flow carries the vapour flux rho D grad ln(1 - Y), so
ln(1 - Y) obeys Laplace's equation and the ratio of two rates in the same box is a ratio of
capacities. Cells of side ``hg`` cover r in [0, W], z in [0, H]; the axis is a face with no
flux, the walls (r = W, z = 0, z = H) are held at 0, every cell whose centre lies in a
sphere at 1 (a staircase: O(hg) in each capacity, far less in a ratio)."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl


def capacity(W: float, H: float, centres: list[float], R: float, hg: float) -> float:
    """The flux into the walls per radian with phi = 1 on the spheres of radius R centred on
    the axis at heights ``centres`` (phi = 0 on the walls): (1/r) d(r phi_r)/dr + phi_zz = 0."""
    nr, nz = int(round(W / hg)), int(round(H / hg))
    r = (np.arange(nr) + 0.5) * hg
    z = (np.arange(nz) + 0.5) * hg
    rr, zz = np.meshgrid(r, z, indexing="ij")
    inside = np.zeros(rr.shape, bool)
    for c in centres:
        inside |= np.hypot(rr, zz - c) <= R
    idx = np.arange(nr * nz).reshape(nr, nz)
    # face conductances r_face (the face's length hg cancels the gradient's 1/hg)
    pairs = [(idx[:-1, :], idx[1:, :], np.broadcast_to((r[:-1] + 0.5 * hg)[:, None], (nr - 1, nz))),
             (idx[:, :-1], idx[:, 1:], np.broadcast_to(r[:, None], (nr, nz - 1)))]
    rows, cols, vals = [], [], []
    diag = np.zeros(nr * nz)
    for a, b, w in pairs:
        a, b, w = a.ravel(), b.ravel(), w.ravel()
        rows += [a, b]
        cols += [b, a]
        vals += [-w, -w]
        np.add.at(diag, a, w)
        np.add.at(diag, b, w)
    wall = np.zeros(nr * nz)  # the walls half a cell beyond the last centres: conductance 2 r_face
    np.add.at(wall, idx[-1, :], 2.0 * W)
    np.add.at(wall, idx[:, 0], 2.0 * r)
    np.add.at(wall, idx[:, -1], 2.0 * r)
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nr * nz,) * 2)
    A = A + sp.diags(diag + wall)
    fixed = inside.ravel()
    free = ~fixed
    phi = np.zeros(nr * nz)
    phi[fixed] = 1.0
    phi[free] = spl.spsolve(A[free][:, free].tocsc(), -(A[free][:, fixed] @ phi[fixed]))
    return float((wall * phi).sum())
