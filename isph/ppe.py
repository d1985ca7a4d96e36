"""Assembly and solution of the pressure Poisson equation (Eq. 11 with the Laplacian of Eq. 17).

Unknowns are the FLUID particles off the free surface (Eq. 19) and the wet WALL particles
(those with a fluid neighbour, see :mod:`isph.step`). Free-surface particles hold P = 0
(Dirichlet), and so do dry wall particles and their dummies: atmospheric pressure on a dry
face, without which the dry part of a structure would be a floating block of the matrix with
no equation fixing its level. A
DUMMY particle's column is mapped onto its wall particle, P_dummy = P_wall (Section 3.2), which
imposes dP/dn = 0 through the wall.

Row i, multiplied by -1 so that the diagonal is positive:

    sum_j a_ij (P_i - P_j) = (rho*_i - rho0_i) / (rho0_i dt^2),    a_ij = -A_ij >= 0,

where A_ij are the Eq. 17 pair coefficients (see :func:`isph.operators.laplacian_coefficients`).
With the ``density_relaxation`` option alpha, fluid rows add alpha (rho0_i - rho_ref) /
(rho_ref dt^2) to the right-hand side (see :mod:`isph.step`).
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ._jit import serial
from .operators import DUMMY, FLUID


@dataclass
class PPEResult:
    pressure: np.ndarray   # [Pa], one value per particle (dummies carry their wall's value)
    iterations: int        # solver iterations (0 for the direct solver)
    residual: float        # final relative residual ||b - A p|| / ||b||
    converged: bool
    n_unknowns: int


@serial
def unknown_numbering(kind, parent, free_surface):
    """Index of each particle's unknown in the linear system, or -1 where P is prescribed.

    Fluid and wall particles off the free surface are unknowns; a dummy shares the number of
    its wall particle."""
    n = kind.shape[0]
    number = np.full(n, -1, dtype=np.int64)
    count = 0
    for i in range(n):
        if kind[i] != DUMMY and not free_surface[i]:
            number[i] = count
            count += 1
    for i in range(n):
        if kind[i] == DUMMY:
            number[i] = number[parent[i]]
    return number, count


@serial
def assemble(number, n_unknowns, parent, start, index, coeff, rho0, rho_star, dt, relaxation,
             rho_ref, is_fluid):
    """CSR arrays (indptr, cols, vals) and right-hand side of the system described above.

    Duplicate column entries (several dummies of one wall particle) are left for scipy to sum.
    """
    n = number.shape[0]
    row_particle = np.empty(n_unknowns, dtype=np.int64)
    for i in range(n):
        r = number[i]
        if r >= 0 and parent[i] == i:
            row_particle[r] = i
    indptr = np.zeros(n_unknowns + 1, dtype=np.int64)
    for r in range(n_unknowns):
        i = row_particle[r]
        indptr[r + 1] = indptr[r] + 1 + (start[i + 1] - start[i])
    cols = np.empty(indptr[-1], dtype=np.int64)
    vals = np.zeros(indptr[-1])
    rhs = np.empty(n_unknowns)
    for r in range(n_unknowns):
        i = row_particle[r]
        q = indptr[r]
        diag_at = q
        cols[q] = r
        q += 1
        diag = 0.0
        for k in range(start[i], start[i + 1]):
            j = index[k]
            if parent[j] == i:
                continue  # a dummy of this very wall particle: P_j = P_i, no contribution
            a = -coeff[k]
            diag += a
            c = number[j]
            if c >= 0:
                cols[q] = c
                vals[q] = -a
                q += 1
        vals[diag_at] = diag
        # unused slots (prescribed neighbours) become explicit zeros on the diagonal
        for s in range(q, indptr[r + 1]):
            cols[s] = r
        rhs[r] = (rho_star[i] - rho0[i]) / (rho0[i] * dt * dt)
        if is_fluid[i] and relaxation > 0.0:
            rhs[r] += relaxation * (rho0[i] - rho_ref) / (rho_ref * dt * dt)
    return indptr, cols, vals, rhs, row_particle


def solve(kind, parent, free_surface, start, index, coeff, rho0, rho_star, dt, p_guess,
          method="bicgstab", rtol=1e-8, max_iter=2000, relaxation=0.0, rho_ref=1000.0):
    """Solve the PPE; returns a :class:`PPEResult`.

    ``method``: "bicgstab" (Jacobi-preconditioned BiCGSTAB started from ``p_guess``, the
    previous step's pressure) or "direct" (SuperLU). The matrix is not symmetric, because the
    dummy mapping adds wall columns to fluid rows only, so CG does not apply.
    """
    number, m = unknown_numbering(kind, parent, free_surface)
    pressure = np.zeros(kind.shape[0])
    if m == 0:
        return PPEResult(pressure, 0, 0.0, True, 0)
    indptr, cols, vals, rhs, row_particle = assemble(number, m, parent, start, index, coeff,
                                                     rho0, rho_star, dt, relaxation, rho_ref,
                                                     kind == FLUID)
    a = sp.csr_matrix((vals, cols, indptr), shape=(m, m))
    a.sum_duplicates()
    bnorm = float(np.linalg.norm(rhs))
    iterations = 0
    if bnorm == 0.0:
        sol = np.zeros(m)
    elif method == "direct":
        sol = spla.spsolve(a.tocsc(), rhs)
    else:
        diag = a.diagonal()
        precond = sp.diags(1.0 / diag)
        count = [0]

        def _tick(_):
            count[0] += 1

        sol, _info = spla.bicgstab(a, rhs, x0=p_guess[row_particle], rtol=rtol, atol=0.0,
                                   maxiter=max_iter, M=precond, callback=_tick)
        iterations = count[0]
    residual = float(np.linalg.norm(rhs - a @ sol) / bnorm) if bnorm > 0 else 0.0
    converged = bool(np.all(np.isfinite(sol))) and residual <= max(10 * rtol, 1e-6)
    pressure = np.where(number >= 0, sol[np.maximum(number, 0)], 0.0)
    return PPEResult(pressure, iterations, residual, converged, m)
