"""The initial fluid field of a periodic pipe, and running the single-phase spin-up.

Initial field: the 1/7-power turbulent mean profile U_c (1 - r/R)^(1/7) of bulk velocity U
(U_c = 60/49 U) plus a divergence-free perturbation u' = curl(g(r) a(x)), with
g = (1 - r^2/R^2)^2 (u' = 0 at the wall, where g and grad g vanish) and a(x) a sum of random
Fourier modes periodic along the pipe, scaled to an rms of `amplitude` U. Random vortices of
that size trip the flow to turbulence within a few D/U on a mesh that can sustain it.

    /usr/bin/python3 -m jkrflow.pipe.flow CASE [--amplitude 0.2] [--spinup]
      (CASE: a folder written by jkrflow.pipe.case; --spinup then runs lesDemFoam standalone
       to the controlDict's endTime, so that the coupled run starts from developed flow)
"""
import argparse
import json
import pathlib

import numpy as np

from jkrflow import foam


def mean_profile(r, R, U):
    """The 1/7-power law of bulk velocity U (zero at and beyond the wall)."""
    return 60.0 / 49.0 * U * np.clip(1 - r / R, 0, None) ** (1 / 7)


def vortex_modes(x, R, L, nmodes=24, seed=2018):
    """curl(g a) at the points x (n, 3): divergence-free, periodic in x over L, zero at r = R
    (unscaled: the same field for any set of points)."""
    rng = np.random.default_rng(seed)
    y, z = x[:, 1], x[:, 2]
    s = 1 - (y * y + z * z) / (R * R)
    g = np.clip(s, 0, None) ** 2
    dg = -4 * np.clip(s, 0, None) / (R * R)          # grad g = dg (0, y, z)
    grad_g = np.stack([np.zeros_like(y), dg * y, dg * z], axis=1)
    u = np.zeros_like(x)
    for _ in range(nmodes):
        k = np.array([2 * np.pi * rng.integers(1, 5) / L,
                      np.pi * rng.uniform(0.5, 3) / R * rng.choice([-1, 1]),
                      np.pi * rng.uniform(0.5, 3) / R * rng.choice([-1, 1])])
        A = rng.normal(size=3)
        phase = x @ k + rng.uniform(0, 2 * np.pi)
        a = np.outer(np.sin(phase), A)                  # a = A sin(k.x + phi)
        curl_a = np.outer(np.cos(phase), np.cross(k, A))
        u += np.cross(grad_g, a) + g[:, None] * curl_a
    return u


def perturbation(x, R, L, amplitude_rms, nmodes=24, seed=2018):
    """vortex_modes scaled to an rms |u'| = amplitude_rms over the points x."""
    u = vortex_modes(x, R, L, nmodes, seed)
    rms = np.sqrt(np.mean(np.sum(u * u, axis=1)))
    return u * (amplitude_rms / rms if rms > 0 else 0.0)


RENUMBERED = "renumbered"   # the marker (in cfd/) of a mesh renumberMesh has reordered


def make_mesh(case):
    """The mesh of a pipe case: blockMesh unless it has one, then renumberMesh when its solver
    settings ask for it (params.json's renumber_mesh, pipe.case.SOLVERS) and it has not been
    renumbered yet (the marker cfd/renumbered, written once renumberMesh has succeeded)."""
    case = pathlib.Path(case)
    params = json.loads((case / "params.json").read_text())
    cfd = case / "cfd"
    if not (cfd / "constant" / "polyMesh" / "owner").exists():
        (cfd / RENUMBERED).unlink(missing_ok=True)
        foam.run("blockMesh", cfd, log=cfd / "log.blockMesh", timeout=3600)
    if params.get("renumber_mesh") and not (cfd / RENUMBERED).exists():
        # the bandwidth-reduced cell order, which GAMG's agglomeration follows
        foam.run("renumberMesh", cfd, ["-overwrite"], log=cfd / "log.renumberMesh", timeout=3600)
        (cfd / RENUMBERED).write_text("renumberMesh -overwrite\n")


def write_initial_field(case, amplitude=0.2, seed=2018):
    """Write cfd/0/U of a pipe case: mean profile + perturbation of rms amplitude x U."""
    case = pathlib.Path(case)
    params = json.loads((case / "params.json").read_text())
    p = params["physical"]
    cfd = case / "cfd"
    make_mesh(case)
    foam.run("postProcess", cfd, ["-func", "writeCellCentres", "-time", "0"], log=cfd / "log.writeCellCentres", timeout=3600)
    x = foam.read_vector_field(cfd / "0" / "C")
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (cfd / "0" / name).unlink(missing_ok=True)
    r = np.hypot(x[:, 1], x[:, 2])
    U = np.zeros_like(x)
    U[:, 0] = mean_profile(r, p["R"], p["U"])
    U += perturbation(x, p["R"], p["L"], amplitude * p["U"], seed=seed)
    foam.write_vector_internal_field(cfd / "0" / "U", U)
    return U


def spinup(case, solver=None, log=None, timeout=None):
    """Run the single-phase LES of a pipe case to its controlDict endTime (lesDemFoam standalone,
    pimpleFoam's equations; solver: its path, default foam.solver_executable()); returns the
    solver's output."""
    case = pathlib.Path(case)
    solver = solver or foam.solver_executable()
    env = {"MALLOC_MMAP_MAX_": "0", "MALLOC_TRIM_THRESHOLD_": "17179869184", "MALLOC_TOP_PAD_": "268435456"}
    return foam.run(solver, case / "cfd", log=log or case / "cfd" / "log.spinup", timeout=timeout, env=env)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.pipe.flow", description=__doc__.split("\n\n")[0])
    ap.add_argument("case")
    ap.add_argument("--amplitude", type=float, default=0.2, help="rms perturbation / U (default 0.2)")
    ap.add_argument("--seed", type=int, default=2018)
    ap.add_argument("--spinup", action="store_true", help="then run the single-phase LES to endTime")
    ap.add_argument("--solver", help="lesDemFoam to run (default: $JKRFLOW_LESDEMFOAM, build/bin/lesDemFoam, "
                                      "or the one on PATH)")
    a = ap.parse_args(argv)
    try:
        foam.check_environment()
        if a.spinup and not a.solver:
            a.solver = foam.solver_executable()
    except FileNotFoundError as err:
        raise SystemExit(str(err))
    write_initial_field(a.case, a.amplitude, a.seed)
    print(f"{a.case}/cfd/0/U: mean profile + perturbation (rms {a.amplitude} U)")
    if a.spinup:
        spinup(a.case, a.solver)
        print(f"spin-up done: {a.case}/cfd/log.spinup")


if __name__ == "__main__":
    main()
