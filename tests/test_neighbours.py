"""Cell-list neighbour search against brute force."""
import numpy as np
import pytest

from isph.neighbours import neighbour_list


def brute_force(x, z, radius):
    d2 = (x[:, None] - x[None, :]) ** 2 + (z[:, None] - z[None, :]) ** 2
    np.fill_diagonal(d2, np.inf)
    return [set(np.flatnonzero(row < radius * radius)) for row in d2]


def as_sets(start, index):
    return [set(index[start[i]:start[i + 1]].tolist()) for i in range(start.size - 1)]


@pytest.mark.parametrize("n", [1, 2, 50, 700])
def test_random_sets_equal_brute_force(rng, n):
    radius = 0.048
    x = rng.uniform(-0.3, 0.7, n)
    z = rng.uniform(0.0, 0.4, n)
    start, index = neighbour_list(x, z, radius)
    assert as_sets(start, index) == brute_force(x, z, radius)


def test_particles_on_cell_edges_and_empty_cells(rng):
    radius = 0.0625  # a power of two, so that the offsets below are exact in floating point
    # exact multiples of the cell size (edges and corners of cells), two far clusters with
    # empty cells between them, and pairs at exactly the radius (excluded: strict <)
    grid = np.arange(0, 6) * radius
    gx, gz = np.meshgrid(grid, grid)
    x = np.concatenate([gx.ravel(), 10 + rng.uniform(0, 0.1, 40), [3.0, 3.0 + radius]])
    z = np.concatenate([gz.ravel(), 5 + rng.uniform(0, 0.1, 40), [1.0, 1.0]])
    start, index = neighbour_list(x, z, radius)
    assert as_sets(start, index) == brute_force(x, z, radius)
    last = x.size - 1
    assert index[start[last]:start[last + 1]].size == 0


def test_build_is_deterministic(rng):
    x = rng.uniform(0, 1, 300)
    z = rng.uniform(0, 1, 300)
    a = neighbour_list(x, z, 0.1)
    b = neighbour_list(x, z, 0.1)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


@pytest.mark.parametrize("spacing", [0.02, 0.2])
def test_list_sized_by_spacing_equals_unsized_list(rng, spacing):
    """The build with room sized by the spacing (twice a lattice particle's neighbours) gives
    the very same list, order included, as the build without it; with a spacing far too
    large for the particles the room overflows and the pass is made again with more."""
    x = rng.uniform(0, 1.0, 3000)
    z = rng.uniform(0, 0.5, 3000)
    start2, index2 = neighbour_list(x, z, 0.048)
    start1, index1 = neighbour_list(x, z, 0.048, spacing)
    assert np.array_equal(start1, start2) and np.array_equal(index1, index2)
