"""The pipe case generator (python/jkrflow/pipe/case.py, pipe/mesh.py, particles.py) against the
paper's Table 2 and §3.3 (Hærvig et al. 2018) and OpenFOAM's checkMesh."""
import dataclasses
import json
import math
import os
import pathlib

import numpy as np
import pytest

from jkrflow import foam, particles, pipe


@pytest.mark.parametrize("row", sorted(pipe.case.table2()))
def test_every_row_of_table2_is_reproduced(row):
    # The physical values reproduce the row's groups to 1e-12 relative (the bound; the
    # expected values are Table 2's), and the time steps D/(U dt_CFD) = 160, dt_CFD/dt_DEM = 500.
    g, mesh = pipe.case.table2()[row]
    x = (row - 1) % 7
    expected = {"Re": 1e4, "eps": 0.005, "e": 0.3, "phi": 1e-3,
                "St_e": 1.0 if 29 <= row <= 35 else 0.4 * 2**x,
                "lam": 5000.0 if 22 <= row <= 28 else 500.0,
                "Ad": (0.05 * 10 ** 0.4 if 22 <= row <= 28 else 0.001 * 2**x if 29 <= row <= 35
                       else 0.0 if row >= 36 else 0.05)}
    assert mesh == ("coarse" if row <= 7 else "fine" if 15 <= row <= 21 else "medium")
    for fluid, D in ((pipe.case.Fluid(), 2e-3), (pipe.case.Fluid(998.0, 1.0e-3), 0.05)):
        p = pipe.case.physical(g, fluid, D)
        got = pipe.case.groups_of(p)
        for name, value in expected.items():
            assert got[name] == pytest.approx(value, rel=1e-12, abs=1e-15), f"row {row}: {name}"
        assert got["St_e_direct"] == pytest.approx(expected["St_e"], rel=1e-12)   # tau_p/(D/U) itself
        assert got["D_over_U_dt_cfd"] == pytest.approx(160, rel=1e-12)
        assert got["dt_cfd_over_dt_dem"] == pytest.approx(500, rel=1e-12)


def test_paper_volume_fraction_gives_48000_particles():
    # phi = 1e-3, eps = 0.005, L = 4D: n_p = 1.5 phi (L/D) / eps^3 = 48 000 (the paper: "n_p ~ 50 000").
    p = pipe.case.physical(pipe.case.Groups())
    assert p["n_p"] == 48000


def test_generated_particles_never_overlap_and_clear_the_wall():
    # The 48 000 spheres of row 8 in the 4D pipe: every centre distance >= (1 + 0.05) d, periodic
    # images along x included, every sphere inside the wall radius.
    p = pipe.case.physical(pipe.case.table2()[8][0])
    R = p["R"] * math.cos(math.pi / 32)
    x = particles.random_in_pipe(p["n_p"], p["d_p"], R, p["L"], seed=7)
    assert len(x) == 48000
    assert particles.min_distance(x, p["L"]) >= 1.05 * p["d_p"] * (1 - 1e-12)
    r = np.hypot(x[:, 1], x[:, 2])
    assert r.max() <= R - 0.5 * p["d_p"]
    assert x[:, 0].min() >= 0 and x[:, 0].max() < p["L"]
    # and they fill the pipe: the mean of r^2 of a uniform disc is R'^2/2 (3 % for 48 000 samples)
    assert np.mean(r**2) == pytest.approx((R - 0.525 * p["d_p"]) ** 2 / 2, rel=0.03)


def test_too_many_particles_is_a_clear_error():
    with pytest.raises(ValueError, match="too full"):
        particles.random_in_pipe(2000, 0.2, 1.0, 1.0)


@pytest.mark.parametrize("field,value", [("Re", -1.0), ("e", 1.5), ("phi", 0.5), ("Ad", -0.1),
                                         ("stiffness_reduction", 2.0)])
def test_bad_groups_name_the_parameter(field, value):
    g = dataclasses.replace(pipe.case.Groups(), **{field: value})
    with pytest.raises(ValueError, match=field):
        pipe.case.physical(g)


def test_mesh_presets_match_table1_resolution():
    # Table 1's Delta theta+ max and Delta x+ max (12, 10, 8 and 15, 12.5, 10) at the paper's
    # Re_tau (Blasius at Re = 10^4: 314), to the 2 digits the table gives.
    re_tau = pipe.case.blasius_re_tau(1e4)
    assert re_tau == pytest.approx(314, abs=1)
    for name, dth, dx in (("coarse", 12, 15), ("medium", 10, 12.5), ("fine", 8, 10)):
        r = pipe.mesh.PRESETS[name].resolution(1.0, re_tau)
        assert r["dtheta+"] == pytest.approx(dth, rel=0.05), name
        assert r["dx+"] == pytest.approx(dx, rel=0.05), name
        assert r["dr_wall+"] < 1.5, name


@pytest.mark.skipif(not os.path.exists(foam.BASHRC), reason="OpenFOAM not installed")
def test_case_folder_meshes_and_passes_checkmesh(tmp_path):
    # The whole case for a small mesh: blockMesh and checkMesh pass ("Mesh OK"), the mesh's
    # volume is the faceted pipe's (N_theta-gon area x L, 1e-4), and params.json holds the groups.
    mesh = pipe.mesh.PRESETS["m20k"]
    p, text = pipe.case.write_case(tmp_path, pipe.case.table2()[29][0], mesh, tplus=0.01)
    foam.run("blockMesh", tmp_path / "cfd")
    out = foam.run("checkMesh", tmp_path / "cfd")
    assert "Mesh OK." in out
    vol = float(out.split("Total volume = ")[1].split(".  ")[0])
    n = mesh.n_theta
    assert vol == pytest.approx(0.5 * n * p["R"] ** 2 * math.sin(2 * math.pi / n) * p["L"], rel=1e-4)
    params = json.loads((tmp_path / "params.json").read_text())
    assert params["reproduced"]["Ad"] == pytest.approx(0.001, rel=1e-12)
    assert "pair_style  jkr/rolling" in (tmp_path / "pipe.in").read_text()
    data = (tmp_path / "particles.data").read_text()
    assert f"{p['n_p']} atoms" in data


def test_the_openfoam_files_are_the_templates_filled(tmp_path):
    # Each file of cfd/ is its template under jkrflow/pipe/templates filled, and each template
    # is written; OpenFOAM's own $p in fvSolution's pFinal comes with the solvers preset (a value,
    # not template text) and reaches the case as it is; a placeholder without a value is an error.
    pipe.case.write_case(tmp_path, pipe.case.table2()[29][0], pipe.mesh.PRESETS["m20k"])
    cfd = tmp_path / "cfd"
    written = sorted(f.relative_to(cfd) for f in cfd.rglob("*") if f.is_file())
    assert written == sorted(f.relative_to(pipe.TEMPLATES) for f in pipe.TEMPLATES.rglob("*") if f.is_file())
    assert "    pFinal { $p; relTol 0.01; }\n" in (cfd / "system" / "fvSolution").read_text()
    with pytest.raises(KeyError, match="nu"):
        pipe.template("constant/transportProperties")


@pytest.mark.skipif(not (os.path.exists(foam.BASHRC) and os.access(os.environ.get("JKRFLOW_LESDEMFOAM", ""), os.X_OK)),
                    reason="OpenFOAM or lesDemFoam not available")
def test_single_phase_spinup_and_statistics(tmp_path):
    # A short single-phase run of the generated case (m20k, 0.5 t+ spin-up from the initial field,
    # then 1 t+ of averaging): the field average and the centreline probe are written, and the
    # averaged field holds the bulk velocity that meanVelocityForce imposes (volume-weighted mean
    # of UMean_x = U within 1e-4: the force corrects the bulk to ~1e-6 every step).
    pipe.case.write_case(tmp_path, pipe.case.table2()[29][0], pipe.mesh.PRESETS["m20k"], spinup_plus=0.5,
                         average_plus=1.0)
    pipe.flow.write_initial_field(tmp_path)
    pipe.flow.spinup(tmp_path, os.environ["JKRFLOW_LESDEMFOAM"], timeout=600)
    cfd = tmp_path / "cfd"
    last = max((d for d in cfd.iterdir() if (d / "UMean").exists()), key=lambda d: float(d.name))
    foam.run("postProcess", cfd, ["-func", "writeCellVolumes", "-time", last.name])
    V = foam.read_scalar_field(last / "V")
    um = foam.read_vector_field(last / "UMean")
    p = json.loads((tmp_path / "params.json").read_text())["physical"]
    assert float(np.sum(um[:, 0] * V) / np.sum(V)) == pytest.approx(p["U"], rel=1e-4)
    pipe.stats.main([str(tmp_path)])
    stats = json.loads((tmp_path / "flow_stats.json").read_text())
    assert stats["re_tau"] > 0 and len(stats["y_plus"]) > 10 and stats["s0"] > 0
    assert (tmp_path / "velocity_profile.png").exists() and (tmp_path / "autocorrelation.png").exists()


def test_the_default_mesh_is_one_the_les_study_measured():
    # a custom case's summary states its flow's measured fidelity (issue: "the main job states
    # honestly what fidelity its mesh has"): the default mesh must be a case of bench/les_study
    from jkrflow import les_study
    mesh = pipe.mesh.PRESETS[pipe.case.DEFAULT_MESH]
    assert mesh.length_over_d == 4.0   # the paper's pipe length
    s = les_study.measured(mesh, 1e4)
    assert s is not None and "failed" not in s
    assert "measured for this mesh" in les_study.fidelity_text(mesh, 1e4)


def test_coupled_knobs_reach_lammps_and_the_solver(tmp_path):
    # The knobs of the error-against-cost study: D/(U dt_CFD) = 80 (the CFD step twice the paper's)
    # with dt_CFD/dt_DEM = 250 (the exchange every 250 DEM steps: the DEM step 4x the paper's), the
    # momentum exchange and the damping; the paper's settings when none is given. The statistics
    # stay every 0.1 t+ on an exchange step (8 exchanges of 250 steps), snapshots every 10 t+.
    g, mesh = pipe.case.table2()[29][0], pipe.mesh.PRESETS["m20k"]
    p0, _ = pipe.case.write_case(tmp_path / "paper", g, mesh)
    p, _ = pipe.case.write_case(tmp_path / "knobs", g, mesh, cfd_per_tplus=80, dem_per_cfd=250, coupling="explicit",
                                damping="contact")
    assert p["dt_cfd"] == pytest.approx(2 * p0["dt_cfd"], rel=1e-15) and p["dt_dem"] == pytest.approx(4 * p0["dt_dem"], rel=1e-15)
    paper, knobs = ((tmp_path / k / "pipe.in").read_text() for k in ("paper", "knobs"))
    assert "cfd/couple every 500 " in paper and "damping hertz\n" in paper
    assert "cfd/couple every 250 " in knobs and "pair_style  jkr/rolling damping contact\n" in knobs
    assert "stats agg 8000 snapshot 800000 " in paper and "stats agg 2000 snapshot 200000 " in knobs
    props = (tmp_path / "knobs" / "cfd" / "constant" / "demCouplingProperties").read_text()
    assert "momentumCoupling explicit;" in props
    assert "momentumCoupling implicit;" in (tmp_path / "paper" / "cfd" / "constant" / "demCouplingProperties").read_text()
    assert json.loads((tmp_path / "knobs" / "params.json").read_text())["dem_per_cfd"] == 250
    for kw, message in ((dict(coupling="lagged"), "coupling 'lagged' is not implicit or explicit"),
                        (dict(damping="viscous"), "damping 'viscous' is not one of"),
                        (dict(dem_per_cfd=2.5), "dem_per_cfd a whole number")):
        with pytest.raises(ValueError, match=message):
            pipe.case.write_case(tmp_path / "bad", g, mesh, **kw)


def test_volume_fraction_method_reaches_the_solver(tmp_path):
    g, mesh = pipe.case.table2()[29][0], pipe.mesh.PRESETS["m20k"]
    for method in ("divided", "centred"):
        pipe.case.write_case(tmp_path / method, g, mesh, volume_fraction=method)
        props = (tmp_path / method / "cfd" / "constant" / "demCouplingProperties").read_text()
        assert f"volumeFraction   {method};" in props
    with pytest.raises(ValueError, match="volume_fraction 'nearest' is not divided or centred"):
        pipe.case.write_case(tmp_path / "bad", g, mesh, volume_fraction="nearest")
