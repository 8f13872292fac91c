"""The wall shear stress the pipe case measures u_tau from (wallShearStress + surfaceFieldValue,
read by jkrflow.pipe.stats), checked on laminar Poiseuille flow in the same O-grid at the pipe
case's own settings (backward, LUST, PISO 2 correctors, WALE, meanVelocityForce, the default
'fast' solvers on the renumbered mesh): a steady flow
whose wall stress is known, tau_w = 4 mu U_b / R (kinematic: 4 nu U_b / R), and whose driving
gradient is g = 8 nu U_b / R^2 (Hagen-Poiseuille). WALE's eddy viscosity vanishes in this pure
shear, so the LES model does not disturb it.

The flow starts on the exact parabola 2 U_b (1 - r^2/R^2) and runs 200 steps; the tolerance is
1 %: the wall-cell gradient of a parabola is low by about h/(4R) (0.4 % for the 48 x 16 grid,
wall cell h = 0.016 R) and the 48-sided faceted wall adds (pi/48)^2/2 = 0.2 %."""
import os
import pathlib

import numpy as np
import pytest

from jkrflow import foam, pipe

SOLVER = os.environ.get("JKRFLOW_LESDEMFOAM", "")
pytestmark = pytest.mark.skipif(not SOLVER, reason="JKRFLOW_LESDEMFOAM not set")


def test_wall_shear_stress_of_poiseuille_flow_in_the_o_grid(tmp_path):
    steps = 200
    groups = pipe.case.Groups(Re=100.0, phi=1e-5, length_over_d=0.5)
    mesh = pipe.mesh.PipeMesh(48, 16, 2, length_over_d=0.5, expansion=1.1)
    p, _ = pipe.case.write_case(tmp_path, groups, mesh, spinup_plus=0.0,
                                average_plus=steps / pipe.case.CFD_PER_D_OVER_U)
    cfd = tmp_path / "cfd"
    pipe.flow.make_mesh(tmp_path)   # blockMesh and renumberMesh, as the pipe case's own solvers ask
    assert (cfd / pipe.flow.RENUMBERED).exists()
    foam.run("postProcess", cfd, ["-func", "writeCellCentres", "-time", "0"])
    x = foam.read_vector_field(cfd / "0" / "C")
    R, U, nu = p["R"], p["U"], p["nu_f"]
    u = np.zeros_like(x)
    u[:, 0] = 2 * U * np.clip(1 - (x[:, 1] ** 2 + x[:, 2] ** 2) / R**2, 0, None)
    foam.write_vector_internal_field(cfd / "0" / "U", u)
    out = foam.run(SOLVER, cfd, log=cfd / "log.solver")
    t, tau = pipe.stats.read_wall_shear(cfd / "postProcessing" / "wallShear")
    assert len(t) >= steps // 5 - 1
    ratio = -tau[:, 0] / (4 * nu * U / R)          # OpenFOAM's stress points against the flow
    assert ratio[-1] == pytest.approx(1.0, abs=0.01)
    assert abs(ratio[-1] - ratio[len(ratio) // 2]) < 1e-3   # steady: the flow is Poiseuille's
    np.testing.assert_allclose(tau[:, 1:], 0.0, atol=1e-3 * abs(tau[-1, 0]))
    u_tau, _, n = pipe.stats.wall_friction_velocity(t, tau, t[len(t) // 2])
    assert u_tau == pytest.approx(np.sqrt(4 * nu * U / R), rel=0.005) and n > 10
    g = pipe.stats.pressure_gradients(out)
    assert g[-1] == pytest.approx(8 * nu * U / R**2, rel=0.01)
