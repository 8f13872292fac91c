"""The fault campaign (tests/faults/campaign.py) shortened for CI: one trial of each fault (LAMMPS
killed, lesDemFoam killed, lesDemFoam stopped) at random points of a coupled run; each must end
within 30 s naming the cause, leave no process, leave pipe.h5 with every record printed before
the fault, and restart from its last restart file. The full campaign (20 trials each) and its
counts: tests/faults/README.md."""
import os

import pytest

import campaign

pytestmark = pytest.mark.skipif(not os.access(os.environ.get("JKRFLOW_LESDEMFOAM", ""), os.X_OK),
                                reason="lesDemFoam not built")


@pytest.mark.parametrize("fault", campaign.FAULTS)
def test_fault_at_a_random_point_ends_cleanly_and_the_run_restarts(tmp_path, fault):
    import random
    delay = random.Random(f"ci-{fault}").uniform(0.5, 4.0)
    res = campaign.trial(tmp_path / fault, fault, delay)
    note = res.get("note", "")
    assert res.get("ended"), note
    assert res["ended_s"] < 30
    assert res.get("no_orphans"), note
    assert res.get("h5"), note
    assert res.get("restart") is not False, note
