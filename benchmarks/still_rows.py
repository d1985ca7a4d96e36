"""Pressure read from the rows of still water, for the still-water benchmarks.

On the flat bed the fluid starts on rows whose centres sit at (k + 1/2) dr above the bed face
z = 0. These helpers take the mean pressure of each row and read the bed face's pressure from
the water, so that every benchmark measures it the same way.
"""
from __future__ import annotations

import numpy as np


def row_pressures(z, p, mask, dr, n_rows):
    """Mean height and mean pressure of each of the first ``n_rows`` rows among ``mask``:
    the particles within 0.3 dr of height (k + 1/2) dr; rows with no particle are left out.
    Returns two arrays (heights [m], pressures [Pa]) in row order."""
    rows = []
    for k in range(n_rows):
        r = mask & (np.abs(z - (k + 0.5) * dr) < 0.3 * dr)
        if r.any():
            rows.append((z[r].mean(), p[r].mean()))
    heights, pressures = np.array(rows).T
    return heights, pressures


def face_pressure(heights, pressures):
    """The pressure at the bed face z = 0 [Pa], the first two rows' mean pressures extrapolated
    linearly to it."""
    (z1, z2), (p1, p2) = heights[:2], pressures[:2]
    return p1 - (p2 - p1) / (z2 - z1) * z1
