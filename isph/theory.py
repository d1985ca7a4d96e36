"""Analytic and empirical references: the solitary wave (Eqs. 21-22), the convergence order
(Eq. 23), Hall & Watts (Eq. 24) and the paper's run-up fit (Eq. 25). SI units throughout."""
import math

import numpy as np

G = 9.81  # gravitational acceleration [m/s^2]

# Highest solitary wave (a/d) that theory admits, to two figures (Longuet-Higgins & Fenton 1974:
# 0.827; McCowan 1894: 0.78). The validation keeps to the smaller, the value the project's
# scene files are checked against.
SOLITARY_LIMIT = 0.78


def wavenumber(a, d):
    """Solitary-wave shape factor k = sqrt(3 a / (4 d^3)) [1/m] of Eq. 21."""
    return math.sqrt(3.0 * a / (4.0 * d ** 3))


def celerity(a, d, g=G):
    """Solitary-wave celerity c = sqrt(g (d + a)) [m/s] (Section 5.1)."""
    return math.sqrt(g * (d + a))


def surface(x, t, a, d, x0=0.0, g=G):
    """Surface elevation eta(x, t) = a sech^2(k (x - x0 - c t)) [m] of Eq. 21."""
    k = wavenumber(a, d)
    c = celerity(a, d, g)
    return a / np.cosh(k * (np.asarray(x) - x0 - c * t)) ** 2


def tail_length(a, d, fraction=0.01):
    """Distance from the crest at which eta falls to ``fraction`` of a [m]:
    arccosh(1/sqrt(fraction)) / k."""
    return math.acosh(1.0 / math.sqrt(fraction)) / wavenumber(a, d)


def velocity_long_wave(eta, d, g=G):
    """Horizontal velocity u = eta sqrt(g / d) [m/s] of Eq. 22 (the paper's initial condition;
    the long-wave approximation)."""
    return np.asarray(eta) * math.sqrt(g / d)


def velocity_steady(eta, a, d, g=G):
    """Depth-averaged velocity u = c eta / (d + eta) [m/s] of a solitary wave that translates
    without change of form (mass flux c eta through a section moving with the wave)."""
    eta = np.asarray(eta)
    return celerity(a, d, g) * eta / (d + eta)


def convergence_order(spacings, errors):
    """Order n of E ~ dr^n (Eq. 23): least-squares slope of log E against log dr, with its
    standard error (NaN for two points). With two spacings this is Eq. 23's
    log(E1/E2) / log(dr1/dr2)."""
    lx = np.log(np.asarray(spacings, float))
    ly = np.log(np.asarray(errors, float))
    if lx.size < 2:
        return math.nan, math.nan
    slope, intercept = np.polyfit(lx, ly, 1)
    if lx.size < 3:
        return float(slope), math.nan
    resid = ly - (slope * lx + intercept)
    se = math.sqrt(resid @ resid / (lx.size - 2) / ((lx - lx.mean()) @ (lx - lx.mean())))
    return float(slope), se


def hall_watts(a_over_d):
    """Hall & Watts (1953) run-up on a 45 degree slope, R/d = 3.1 (a/d)^1.15 (Eq. 24)."""
    return 3.1 * np.asarray(a_over_d, float) ** 1.15


PAPER_EQ25 = (2.95, 1.11, 0.05)  # c2, c1, c0 of Eq. 25


def paper_runup_fit(a_over_d):
    """The paper's fit over all steep slopes, R/d = 2.95 (a/d)^2 + 1.11 (a/d) + 0.05 (Eq. 25)."""
    s = np.asarray(a_over_d, float)
    c2, c1, c0 = PAPER_EQ25
    return c2 * s ** 2 + c1 * s + c0
