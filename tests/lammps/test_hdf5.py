"""fix jkrflow/hdf5 and the plots (issue 5): the file holds exactly what compute agglomerate
produced (checked against LAMMPS's own thermo, fix ave/time and dump output of the same run), on
1 and 2 ranks; a killed run leaves a readable file with its completed records; the XDMF companion
points at datasets that exist; the plotted series are the file's data."""
import os
import pathlib
import signal
import subprocess
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest

from jkrflow import h5, lammps, plot

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = (REPO / "examples" / "agglomeration" / "agglomeration.in").read_text()
EXTRA = """
fix         rad all ave/time ${every} 1 ${every} c_agg[2] c_agg[3] c_agg[4] c_agg[5] mode vector file radial.txt format " %.17g"
dump        snap all custom ${snap} snap.dump id x y z vx vy vz radius c_agg[1] c_agg[2] c_agg[3]
dump_modify snap sort id format float %.17g
"""
SHORT = dict(nsteps=10000, every=500, snap=5000)


def example_with_checks():
    return EXAMPLE.replace("run         ${nsteps}", EXTRA + "run         ${nsteps}")


def thermo_rows(log):
    """The numeric thermo rows of a log (step + the 8 compute agglomerate scalars)."""
    rows = []
    for line in pathlib.Path(log).read_text().splitlines():
        w = line.split()
        if len(w) == 9 and all(_isnum(x) for x in w):
            rows.append([float(x) for x in w])
    return np.array(rows)


def _isnum(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


@pytest.fixture(scope="module", params=[1, 2])
def run_dir(request, tmp_path_factory):
    d = tmp_path_factory.mktemp(f"hdf5_np{request.param}")
    lammps.run(example_with_checks(), d, SHORT, nprocs=request.param)
    return d


def test_stats_equal_thermo_and_ave_time(run_dir):
    run = h5.load(run_dir)
    th = thermo_rows(run_dir / "log.lammps")
    assert len(th) == 21                                   # steps 0, 500, ..., 10000
    assert run.stats["step"].tolist() == th[:, 0].astype(int).tolist()
    for k, name in enumerate(h5.SCALARS):
        # thermo prints %.17g: the round trip is exact
        assert run.stats[name].tolist() == th[:, 1 + k].tolist(), name
    assert run.stats["time"] == pytest.approx(th[:, 0] * 1e-8, rel=1e-12, abs=0)
    assert run.stats["fraction_in_agglomerates"][-1] > 0.1   # the scene does agglomerate
    # Radial profiles against fix ave/time (mode vector, one block of 10 rows per record).
    rows = [ln.split() for ln in (run_dir / "radial.txt").read_text().splitlines() if not ln.startswith("#")]
    blocks = np.array([[float(x) for x in r[1:]] for r in rows if len(r) == 5]).reshape(-1, 10, 4)
    for c, name in enumerate(h5.RADIAL):
        assert np.array_equal(run.radial[name], blocks[:, :, c]), name
    assert run.r_edges().tolist() == [k / 10 for k in range(11)]


def test_snapshots_equal_dump(run_dir):
    run = h5.load(run_dir)
    assert run.snapshot_steps == [0, 5000, 10000]
    text = (run_dir / "snap.dump").read_text().split("ITEM: TIMESTEP\n")[1:]
    for step, block in zip(run.snapshot_steps, text):
        lines = block.splitlines()
        assert int(lines[0]) == step
        n = int(lines[2])
        data = np.array([[float(x) for x in ln.split()] for ln in lines[8:8 + n]])
        s = run.snapshot(step)
        assert s["id"].tolist() == data[:, 0].astype(int).tolist()
        assert np.array_equal(s["position"], data[:, 1:4])
        assert np.array_equal(s["velocity"], data[:, 4:7])
        assert np.array_equal(s["radius"], data[:, 7])
        assert s["agglomerate"].tolist() == data[:, 8].astype(int).tolist()
        assert s["size"].tolist() == data[:, 9].astype(int).tolist()
        assert s["deposited"].tolist() == data[:, 10].astype(int).tolist()
        # The global size histogram of the same step counts the per-atom agglomerates.
        rec = run.stats["step"].tolist().index(step)
        capped = np.minimum(s["size"], 10)
        hist = [len(np.unique(s["agglomerate"][capped == k])) for k in range(1, 11)]
        assert run.stats["size_histogram"][rec].tolist() == hist


def test_parameters_and_xdmf(run_dir):
    run = h5.load(run_dir)
    assert run.params["U"] == 0.1 and run.params["D"] == 2.0e-4 and run.params["scene"] == "dry_pipe"
    assert run.attrs["units"] == "si" and run.attrs["timestep"] == 1e-8
    assert run.t_plus() == pytest.approx(run.stats["time"] * 0.1 / 2e-4, rel=1e-14, abs=0)
    root = ET.parse(run_dir / "agglomeration.xdmf").getroot()
    grids = root.findall("./Domain/Grid/Grid")
    assert [float(g.find("Time").get("Value")) for g in grids] == pytest.approx([0.0, 5e-5, 1e-4], rel=1e-12, abs=0)
    with h5py.File(run.path, "r") as f:
        for item in root.iter("DataItem"):
            fname, path = item.text.split(":")
            assert fname == run.path.name
            dims = tuple(int(x) for x in item.get("Dimensions").split())
            assert f[path].shape == dims, path


def test_plots_hold_the_file_data(run_dir, tmp_path):
    run = h5.load(run_dir)
    written = plot.write_figures([run], tmp_path, times=[0.01, 0.02, 0.04])
    assert sorted(p.name for p in written) == sorted(["fraction.png", "mean_size.png", "deposited.png",
                                                      "radial_agglomerates.png", "radial_particles.png"])
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000
    t_plus = run.t_plus()
    for key in ("fraction_in_agglomerates", "mean_size"):
        fig = plot.series([run], key)
        (line,) = fig.axes[0].lines
        assert np.array_equal(line.get_xdata(), t_plus)
        assert np.array_equal(line.get_ydata(), run.stats[key])
        assert fig.axes[0].get_xlabel() == r"$t^+ = tU/D$"
    assert t_plus[-1] == pytest.approx(0.05, rel=1e-12, abs=0)    # 1e-4 s at U/D = 500 1/s
    fig, records = plot.radial(run, "C_agglomerates", times=[0.01, 0.02, 0.04])
    assert records == [4, 8, 16]                          # records every 0.0025 in t+
    # times beyond the run (the paper's 25..100): panels at 1/4, 1/2, 3/4 and the end instead
    assert plot.nearest_records(run, [25, 50, 75, 100]) == [4, 9, 14, 20]
    for ax, rec in zip(fig.axes, records):
        heights = [b.get_height() for b in ax.patches]
        assert heights == run.radial["C_agglomerates"][rec].tolist()


def test_overlay_of_a_sweep(tmp_path):
    # Two runs of an Ad-like sweep (gamma): one figure, one labelled line per run.
    runs = []
    for gamma in (0.05, 0.5):
        d = tmp_path / f"gamma{gamma}"
        lammps.run(EXAMPLE, d, dict(SHORT, gamma=gamma, snap=10000))
        runs.append(h5.load(d))
    assert plot.main([str(tmp_path / "gamma0.05"), str(tmp_path / "gamma0.5"), "-o", str(tmp_path / "fig"),
                      "--label", "gamma"]) == 0
    assert (tmp_path / "fig" / "fraction.png").exists()
    fig = plot.series(runs, "fraction_in_agglomerates", [plot.run_label(r, "gamma") for r in runs])
    assert [ln.get_label() for ln in fig.axes[0].lines] == ["gamma = 0.05", "gamma = 0.5"]
    for ln, r in zip(fig.axes[0].lines, runs):
        assert np.array_equal(ln.get_ydata(), r.stats["fraction_in_agglomerates"])
    # more adhesion, more agglomeration (v_s grows as gamma^(5/6): 0.5 sticks at these speeds)
    assert runs[1].stats["fraction_in_agglomerates"][-1] > runs[0].stats["fraction_in_agglomerates"][-1]


def test_killed_run_leaves_completed_records(tmp_path):
    # A long run killed with SIGKILL after some records: the file opens and holds every record
    # whose thermo line (printed after the record is written and flushed) was seen.
    (tmp_path / "in.lmp").write_text(EXAMPLE)
    cmd = lammps.command("in.lmp", dict(nsteps=100000000, every=200, snap=1000))
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=dict(os.environ, **lammps.MPI_ENV), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        seen = np.zeros((0, 9))
        while time.time() < deadline:
            time.sleep(0.01)
            if (tmp_path / "log.lammps").exists():
                seen = thermo_rows(tmp_path / "log.lammps")
                if len(seen) >= 12:
                    break
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert len(seen) >= 12
    run = h5.load(tmp_path)
    n = len(seen)
    assert len(run.stats["step"]) >= n
    assert run.stats["step"][:n].tolist() == seen[:, 0].astype(int).tolist()
    assert run.stats["mean_size"][:n].tolist() == seen[:, 3].tolist()
    assert all(s % 1000 == 0 for s in run.snapshot_steps) and len(run.snapshot_steps) >= 2
    assert len(run.snapshot(run.snapshot_steps[1])["id"]) == 1360


BAD = lammps.preamble("0 1e-4 0 1e-4 0 1e-4", boundary=None) + """
create_atoms 1 single 5e-5 5e-5 5e-5
pair_style  jkr/rolling
pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.0
compute     agg all agglomerate
${line}
run 0
"""


@pytest.mark.parametrize("line,message", [
    ("fix out all jkrflow/hdf5 out.h5 stats agg 10 colour red", "unknown keyword 'colour'"),
    ("fix out all jkrflow/hdf5 out.h5", "nothing to write"),
    ("fix out all jkrflow/hdf5 out.h5 stats nosuch 10", "no compute with ID 'nosuch'"),
    ("fix out all jkrflow/hdf5 out.h5 stats agg 0", "stats interval = 0 must be > 0"),
    ("fix out all jkrflow/hdf5 /nonexistent/dir/out.h5 snapshot 10", "cannot be created"),
])
def test_bad_input_is_named(tmp_path, line, message):
    with pytest.raises(RuntimeError, match=message):
        lammps.run(BAD.replace("${line}", line), tmp_path)


# --- a run continued from a restart file (append yes) -----------------------------------------

RESUMED = """variable plugin index jkrflow.so
variable Dpipe  index 2.0e-4
variable d      index 1.0e-5
variable gamma  index 0.5
variable v0     index 0.1
variable nsteps index 10000
variable dt     index 1.0e-8
variable every  index 500
variable snap   index 5000
plugin load ${plugin}
read_restart restart.5000
comm_modify vel yes
variable    R equal ${Dpipe}/2
""" + EXAMPLE[EXAMPLE.index("variable    skin"):].replace("attribute scene dry_pipe", "attribute scene dry_pipe append yes") \
    .replace("run         ${nsteps}", "run         ${nsteps} upto")


def first_part(d, nprocs=1):
    """The example to step 7000 with a restart file at 5000: the file then holds records past
    the restart, as a run killed after its last restart file does."""
    text = EXAMPLE.replace("run         ${nsteps}", "restart     5000 restart.*\nrun         ${nsteps}")
    lammps.run(text, d, dict(nsteps=7000, every=500, snap=5000), nprocs=nprocs)
    assert (d / "restart.5000").exists()
    return h5.load(d / "agglomeration.h5")


@pytest.mark.parametrize("nprocs", [1, 2])
def test_continued_run_appends_from_its_first_step(tmp_path, nprocs):
    # The continued run's records replace the first run's from the restart step on (5000: both
    # wrote it, the first also 5500-7000); the earlier ones stay as they were, and every kept
    # or new record is the one its own run printed (thermo, %.17g).
    first = first_part(tmp_path, nprocs)
    before = thermo_rows(tmp_path / "log.lammps")
    assert first.stats["step"].tolist() == list(range(0, 7001, 500))
    out = lammps.run(RESUMED, tmp_path, dict(nsteps=10000), nprocs=nprocs)
    assert "appending to agglomeration.h5 from step 5000: 10 statistics records and 1 snapshots" in out
    after = thermo_rows(tmp_path / "log.lammps")
    run = h5.load(tmp_path / "agglomeration.h5")
    assert run.stats["step"].tolist() == list(range(0, 10001, 500))
    # The time goes on (this LAMMPS restarts it at 0 with read_restart): step x dt throughout.
    assert run.stats["time"] == pytest.approx(run.stats["step"] * 1e-8, rel=1e-12, abs=1e-20)
    assert [run.snapshot(s)["id"].size for s in run.snapshot_steps] == [1360] * 3
    assert after[0, 0] == 5000 and after[-1, 0] == 10000
    expected = np.vstack([before[before[:, 0] < 5000], after])
    for k, name in enumerate(h5.SCALARS):
        assert run.stats[name].tolist() == expected[:, 1 + k].tolist(), name
    # The restart holds the positions exactly: the record at 5000 is the first run's again.
    i = list(first.stats["step"]).index(5000)
    assert run.stats["fraction_in_agglomerates"][10] == first.stats["fraction_in_agglomerates"][i]
    assert run.stats["n_contacts"][10] == first.stats["n_contacts"][i]
    for name in h5.RADIAL:
        assert np.array_equal(run.radial[name][:10], first.radial[name][:10]), name
    assert run.snapshot_steps == [0, 5000, 10000]
    for step in (0, 5000):   # the kept one, and the continued run's own at the restart step
        assert np.array_equal(run.snapshot(step)["position"], first.snapshot(step)["position"])
    grids = ET.parse(tmp_path / "agglomeration.xdmf").getroot().findall(".//Grid[@GridType='Uniform']")
    assert [g.get("Name") for g in grids] == ["step 0", "step 5000", "step 10000"]


@pytest.mark.parametrize("change,message,nprocs", [
    (("append yes", "append no"), "agglomeration.h5 exists and this run starts at step 5000", 1),
    (("attribute scene dry_pipe", "attribute scene wet_pipe"), "its parameter scene is dry_pipe, this run's is wet_pipe", 1),
    (("attribute scene dry_pipe", "attribute scene wet_pipe"), "its parameter scene is dry_pipe, this run's is wet_pipe", 2),
    (("histogram 10", "histogram 12"), "is not a series of rows of 12 values \\(found rows of 10 values\\)", 1),
    (("radial x 0.0 0.0 ${R} 10 ", ""), "it has radial profiles and compute agg has no radial sections", 1),
    (("radial x 0.0 0.0 ${R} 10 ", "radial x 0.0 0.0 ${R} 10 norm volume "), "normalised by sections, this run.s by volume", 1),
    (("stats agg ${every}", "stats agg 1000"), "its statistics interval is 500, this run's is 1000", 2),
    (("read_restart restart.5000", "read_restart restart.5000\nreset_timestep 0"), "this run starts at step 0 and would drop every record", 1),
])
def test_continued_run_that_does_not_fit_leaves_the_file(tmp_path, change, message, nprocs):
    # A continued run without append, or one whose parameters or layout differ from the file's,
    # or one from step 0, is refused by name (on 2 ranks too: rank 0 decides), and the file is
    # left byte for byte as it was.
    first_part(tmp_path)
    data = (tmp_path / "agglomeration.h5").read_bytes()
    assert change[0] in RESUMED
    with pytest.raises(RuntimeError, match=message):
        lammps.run(RESUMED.replace(*change), tmp_path, dict(nsteps=10000), nprocs=nprocs, timeout=120)
    assert (tmp_path / "agglomeration.h5").read_bytes() == data
