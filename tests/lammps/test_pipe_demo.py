"""The main job shortened (python/jkrflow/pipe/demo.py): the coupled turbulent pipe case from the
groups to the figures, on a smaller mesh, 0.3 t+ of spin-up on 2 CFD ranks and 0.3 t+ coupled.
The particles start with random velocities of 3 m/s rms (0.04 U, below the sticking velocity of
4.1 m/s at Ad = 0.05) so that they collide within the short run (at rest, as in the paper and the
full demo, the first collisions take about 1 t+)."""
import json
import os

import h5py
import numpy as np
import pytest

from jkrflow import pipe

LESDEMFOAM = os.environ.get("JKRFLOW_LESDEMFOAM", "")
pytestmark = pytest.mark.skipif(not os.access(LESDEMFOAM, os.X_OK), reason="lesDemFoam not built")


def test_short_coupled_pipe_case_forms_agglomerates_and_writes_the_figures(tmp_path, capsys):
    mesh = pipe.mesh.PipeMesh(48, 8, 16, length_over_d=2.0)
    rows = pipe.demo.run_demo(tmp_path, spinup=0.3, tplus=0.3, mesh=mesh, vinit=3.0)
    assert rows[-1][1] == pytest.approx(0.3, rel=1e-9)             # t+ reached
    assert rows[-1][2] >= 1                                         # agglomerates formed
    with h5py.File(tmp_path / "pipe.h5", "r") as f:
        assert np.max(f["stats"]["n_agglomerates"][()]) >= 1
        assert np.max(f["stats"]["n_contacts"][()]) >= 1
        assert "flow" in f and f["flow"].attrs["re_tau"] > 0
    assert (tmp_path / "velocity_profile.png").exists()
    assert list(tmp_path.glob("*.png")), "jkrflow.plot wrote no figure"
    flow = json.loads((tmp_path / "flow_stats.json").read_text())
    assert len(flow["y_plus"]) > 5
    # u_tau (and the printed Re_tau) from the wall shear stress of the coupled run's window
    assert flow["u_tau_source"] == "the wall shear stress" and flow["wall_samples"] > 5
    assert flow["window_t_plus"][1] == pytest.approx(0.6, rel=1e-6)   # the coupled run's end (UMean there)
    # the main job says what its flow is worth: Re_tau and U+ against the pipe DNS at Re = 10 000
    # (the DNS reference's Re_tau at Re = 10 000 against Blasius' 314.2, within 1 %)
    assert flow["dns"]["ref_re_tau"] == pytest.approx(pipe.case.blasius_re_tau(1e4), rel=0.01)
    printed = capsys.readouterr().out
    assert (f"flow fidelity of this {mesh.cells}-cell mesh" in printed
            and f"Re_tau = {flow['re_tau']:.0f}, {100 * flow['dns']['re_tau_rel_error']:+.0f} % against the pipe DNS" in printed)
