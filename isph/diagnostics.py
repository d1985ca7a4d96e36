"""Gauges and checks: free-surface elevation, crest tracking, run-up, and blow-up detection.

Water level as a gauge measures it
-----------------------------------
A point (x, z) is wet when its *fluid fraction*

    phi(x, z) = sum_fluid V_j W(|r - r_j|, h) / (1 - sum_solid V_j W(|r - r_j|, h)),  V_j = dr^2,

is at least 1/2: the share of the kernel volume not taken by the walls that is filled with
fluid. In still water phi is 1 (the lattice sum), in air 0, and it crosses 1/2 where the
free surface is (halfway between the top fluid row and the first empty one). A single
splashed particle reaches at most V W(0) = 0.32 and a pair 0.44, so isolated drops never
count as water.

- ``surface_elevation``: at a gauge x, the highest z where phi crosses 1/2, found by stepping
  down from above the highest particle in steps of dr/8 and interpolating linearly, minus d.
- crest (``crest_elevation``, ``crest_x``): the largest surface elevation over gauges every
  dr/2 along the flat part of the flume (0 < x < toe), and where it is.
- run-up (``runup``): the wet stretch of the structure face that is connected to the toe.
  phi is sampled every dr/4 along a line parallel to the face, dr/2 into the fluid, going up
  from the toe; the stretch ends at the first crossing below 1/2, and the run-up is the
  elevation of that point of the face above still water. Water that left the tongue (a
  splash above it, a jet off a vertical wall) does not count until it lands connected.
- highest-particle run-up (``runup_particle``), for comparison with particle plots: the
  elevation above still water of the highest fluid particle within 2 dr of the face that has
  at least two fluid neighbours within 2 h (a lone drop does not count; a thin jet does).
"""
from __future__ import annotations

import math

import numpy as np

from ._jit import parallel, prange, serial
from .kernels import kernel_w
from .neighbours import build_cells
from .operators import FLUID


@serial
def _phi_at(px, pz, x, z, is_fluid, vol, h, xmin, zmin, size, ncx, ncz, cell_start, order):
    cx = int((px - xmin) / size)
    cz = int((pz - zmin) / size)
    fl = 0.0
    so = 0.0
    for bz in range(cz - 1, cz + 2):
        if bz < 0 or bz >= ncz:
            continue
        for bx in range(cx - 1, cx + 2):
            if bx < 0 or bx >= ncx:
                continue
            c = bx + ncx * bz
            for s in range(cell_start[c], cell_start[c + 1]):
                j = order[s]
                wv = kernel_w(math.sqrt((px - x[j]) ** 2 + (pz - z[j]) ** 2), h)
                if is_fluid[j]:
                    fl += wv
                else:
                    so += wv
    free = 1.0 - vol * so
    if free < 0.2:
        return 0.0  # inside the solid: no water
    return vol * fl / free


@parallel
def fluid_fraction(px, pz, x, z, is_fluid, vol, h):
    """phi at the points (px, pz) [-]; see the module docstring."""
    size = 2.0 * h
    xmin, zmin, ncx, ncz, cell_start, order = build_cells(x, z, size)
    out = np.empty(px.shape[0])
    for k in prange(px.shape[0]):
        out[k] = _phi_at(px[k], pz[k], x, z, is_fluid, vol, h, xmin, zmin, size, ncx, ncz,
                         cell_start, order)
    return out


@parallel
def _surface_levels(gx, z_hi, z_lo, step, x, z, is_fluid, vol, h):
    size = 2.0 * h
    xmin, zmin, ncx, ncz, cell_start, order = build_cells(x, z, size)
    out = np.full(gx.shape[0], np.nan)
    for k in prange(gx.shape[0]):
        prev_z = z_hi
        prev_phi = _phi_at(gx[k], prev_z, x, z, is_fluid, vol, h, xmin, zmin, size, ncx, ncz,
                           cell_start, order)
        zc = z_hi - step
        while zc >= z_lo:
            phi = _phi_at(gx[k], zc, x, z, is_fluid, vol, h, xmin, zmin, size, ncx, ncz,
                          cell_start, order)
            if phi >= 0.5:
                out[k] = zc + (phi - 0.5) / (phi - prev_phi) * (prev_z - zc) if phi > prev_phi else zc
                break
            prev_z = zc
            prev_phi = phi
            zc -= step
    return out


def surface_elevation(gauge_x, x, z, kind, dr, h, depth):
    """Free-surface elevation above still water [m] at each gauge x [m] (NaN where dry)."""
    is_fluid = kind == FLUID
    z_hi = float(z[is_fluid].max()) + 2.0 * h
    return _surface_levels(np.asarray(gauge_x, float), z_hi, 0.0, dr / 8.0, x, z, is_fluid,
                           dr * dr, h) - depth


def crest(gauge_x, x, z, kind, dr, h, depth):
    """(crest elevation above still water [m], its x [m]) over the gauges, the position
    refined by a parabola through the highest gauge and its two neighbours."""
    eta = surface_elevation(gauge_x, x, z, kind, dr, h, depth)
    if not np.any(np.isfinite(eta)):
        return math.nan, math.nan
    k = int(np.nanargmax(eta))
    xc = float(gauge_x[k])
    if 0 < k < len(gauge_x) - 1 and np.all(np.isfinite(eta[k - 1:k + 2])):
        e0, e1, e2 = eta[k - 1], eta[k], eta[k + 1]
        den = e0 - 2 * e1 + e2
        if den < 0:
            xc += 0.5 * (e0 - e2) / den * (gauge_x[k + 1] - gauge_x[k])
    return float(eta[k]), xc


def runup(face, x, z, kind, dr, h, depth):
    """Run-up above still water [m] on the structure face ``face`` = (origin, tangent, normal,
    length) from :meth:`isph.scenes.Flume.runup_face`; see the module docstring."""
    origin, t, n, length = face
    s = np.arange(0.0, length, dr / 4.0)
    px = origin[0] + s * t[0] + 0.5 * dr * n[0]
    pz = origin[1] + s * t[1] + 0.5 * dr * n[1]
    phi = fluid_fraction(px, pz, x, z, kind == FLUID, dr * dr, h)
    return runup_from_profile(s, phi, t) - depth


def runup_from_profile(s, phi, tangent):
    """Elevation [m] of the upper end of the wet stretch (phi >= 1/2) that starts at s = 0,
    given phi sampled at distances s [m] up a face of unit tangent ``tangent``."""
    dry = np.flatnonzero(phi < 0.5)
    if dry.size == 0:
        s_tip = s[-1]
    elif dry[0] == 0:
        s_tip = 0.0
    else:
        k = dry[0]
        s_tip = s[k - 1] + (phi[k - 1] - 0.5) / (phi[k - 1] - phi[k]) * (s[k] - s[k - 1])
    return float(s_tip * tangent[1])


def runup_particle(face, x, z, kind, dr, h, depth):
    """Highest-particle run-up [m] above still water (see the module docstring), NaN when no
    fluid particle is near the face."""
    from scipy.spatial import cKDTree

    origin, t, n, _length = face
    fluid = kind == FLUID
    fx, fz = x[fluid], z[fluid]
    rel_x, rel_z = fx - origin[0], fz - origin[1]
    normal = rel_x * n[0] + rel_z * n[1]
    along = rel_x * t[0] + rel_z * t[1]
    near = (normal >= 0.0) & (normal <= 2.0 * dr) & (along >= 0.0)
    if not near.any():
        return math.nan
    tree = cKDTree(np.c_[fx, fz])
    pts = np.c_[fx[near], fz[near]]
    counts = np.array([len(c) - 1 for c in tree.query_ball_point(pts, 2.0 * h)])
    ok = counts >= 2
    if not ok.any():
        return math.nan
    return float(fz[near][ok].max() - depth)


def blow_up_check(x, z, u, w, p, kind, flume, speed_limit):
    """Name of the first failed check and why, or None when the state is sound.

    Checks, in order: every position, velocity and pressure finite; no fluid particle behind
    a wall line (more than dr/2 inside a solid face), above twice the height of the flume or
    beyond its ends; no fluid speed above ``speed_limit`` [m/s]."""
    for name, arr in (("x", x), ("z", z), ("u", u), ("w", w), ("p", p)):
        bad = ~np.isfinite(arr)
        if bad.any():
            return "non-finite values", f"{int(bad.sum())} particles have non-finite {name}"
    fluid = kind == FLUID
    fx, fz = x[fluid], z[fluid]
    sd = flume.signed_distance(fx, fz)
    out = (sd < -0.5 * flume.dr) | (fz > 2.0 * flume.z_top) | (fx > flume.x_end + flume.dr)
    if out.any():
        k = int(np.flatnonzero(out)[0])
        return ("particle left the flume",
                f"{int(out.sum())} fluid particles outside the flume, e.g. at x = {fx[k]:.4g} m, "
                f"z = {fz[k]:.4g} m")
    speed = np.hypot(u[fluid], w[fluid])
    if speed.size and speed.max() > speed_limit:
        return ("velocity bound",
                f"fluid speed {speed.max():.3g} m/s exceeds {speed_limit:.3g} m/s (10 sqrt(g (d + a)))")
    return None
