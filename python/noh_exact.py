#!/usr/bin/python3
"""Exact solution of the Noh implosion problem (W. F. Noh, J. Comput. Phys.
72, 78, 1987) for an ideal gamma-law gas.

Initial state: density ``rho0``, velocity ``-u0`` towards the centre
(plane, axis or point), zero internal energy and pressure.  ``nu`` is the
symmetry index: 1 planar, 2 cylindrical, 3 spherical.  A shock leaves the
centre at speed ``D = (gamma - 1) u0 / 2``.  Behind it (r < D t) the gas is at
rest with density ``rho0 ((gamma+1)/(gamma-1))^nu`` (4, 16, 64 for
gamma = 5/3), specific internal energy ``u0^2 / 2`` and pressure
``(gamma-1) rho e``; ahead of it the gas still falls in at ``-u0`` with zero
energy, compressed geometrically to ``rho0 (1 + u0 t / r)^(nu-1)``.

Units are those of the csph code: r in cm, t in us, u0 in cm/us, rho in
g/cm^3, e in Mbar cm^3/g and p in Mbar (with the paper's rho0 = u0 = 1 the
numbers are dimensionless).  All functions accept numpy arrays for ``r``;
a point exactly on the shock is counted as pre-shock.
"""

import numpy as np

GAMMA = 5.0 / 3.0


def _check_nu(nu):
    if nu not in (1, 2, 3):
        raise ValueError(f"nu must be 1, 2 or 3, got {nu!r}")


def shock_speed(gamma=GAMMA, u0=1.0):
    """Shock speed D = (gamma - 1) u0 / 2 (cm/us); the same for every nu."""
    return 0.5 * (gamma - 1.0) * u0


def shock_radius(t, nu, gamma=GAMMA, u0=1.0):
    """Shock radius D t (cm) at time t (us)."""
    _check_nu(nu)
    return shock_speed(gamma, u0) * np.asarray(t, dtype=float)


def postshock_density(nu, gamma=GAMMA, rho0=1.0):
    """Density of the shocked gas, rho0 ((gamma+1)/(gamma-1))^nu (g/cm^3)."""
    _check_nu(nu)
    return rho0 * ((gamma + 1.0) / (gamma - 1.0)) ** nu


def preshock_density(r, t, nu, rho0=1.0, u0=1.0):
    """Density of the unshocked inflow, rho0 (1 + u0 t / r)^(nu-1) (g/cm^3)."""
    _check_nu(nu)
    r = np.asarray(r, dtype=float)
    with np.errstate(divide="ignore"):
        return rho0 * (1.0 + u0 * t / r) ** (nu - 1)


def _inside(r, t, nu, gamma, u0):
    return np.asarray(r, dtype=float) < shock_radius(t, nu, gamma, u0)


def density(r, t, nu, gamma=GAMMA, rho0=1.0, u0=1.0):
    """Exact density (g/cm^3) at radius r (cm) and time t (us)."""
    r = np.asarray(r, dtype=float)
    return np.where(_inside(r, t, nu, gamma, u0),
                    postshock_density(nu, gamma, rho0),
                    preshock_density(np.where(r > 0, r, 1.0), t, nu, rho0, u0))


def velocity(r, t, nu, gamma=GAMMA, u0=1.0):
    """Exact radial velocity (cm/us): 0 behind the shock, -u0 ahead of it."""
    r = np.asarray(r, dtype=float)
    return np.where(_inside(r, t, nu, gamma, u0), 0.0, -u0) + 0.0 * r


def energy(r, t, nu, gamma=GAMMA, u0=1.0):
    """Exact specific internal energy (Mbar cm^3/g): u0^2/2 behind, 0 ahead."""
    r = np.asarray(r, dtype=float)
    return np.where(_inside(r, t, nu, gamma, u0), 0.5 * u0 * u0, 0.0) + 0.0 * r


def pressure(r, t, nu, gamma=GAMMA, rho0=1.0, u0=1.0):
    """Exact pressure (Mbar), (gamma-1) rho e: (gamma-1)/2 rho_post u0^2 behind, 0 ahead."""
    return ((gamma - 1.0) * density(r, t, nu, gamma, rho0, u0)
            * energy(r, t, nu, gamma, u0))


def main(argv=None):
    """Command line: the exact profile at a few radii as a table."""
    import argparse
    ap = argparse.ArgumentParser(prog="noh_exact.py", description="Exact Noh solution (ideal gas, rho0 = u0 = 1): "
                                 "density, velocity, energy and pressure at the radii given.")
    ap.add_argument("radii", nargs="*", type=float, default=[5.0, 19.9, 20.1, 30.0], help="radii, cm")
    ap.add_argument("--nu", type=int, choices=(1, 2, 3), default=3, help="1 planar, 2 cylindrical, 3 spherical")
    ap.add_argument("--t", type=float, default=60.0, help="time, us (default 60)")
    ap.add_argument("--gamma", type=float, default=GAMMA)
    args = ap.parse_args(argv)
    r = np.asarray(args.radii, dtype=float)
    print(f"# nu = {args.nu}, t = {args.t:g} us, gamma = {args.gamma:g}, shock at {shock_radius(args.t, args.nu, args.gamma):g} cm")
    print("# r (cm)   rho (g/cm^3)   v (cm/us)   e (Mbar cm^3/g)   p (Mbar)")
    for ri, rho, v, e, p in zip(r, density(r, args.t, args.nu, args.gamma), velocity(r, args.t, args.nu, args.gamma),
                                energy(r, args.t, args.nu, args.gamma), pressure(r, args.t, args.nu, args.gamma)):
        print(f"{ri:8.4g} {rho:14.6g} {v:11.4g} {e:17.6g} {p:11.6g}")
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main())
