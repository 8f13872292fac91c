"""Running the LAMMPS that loads the jkrflow plugin.

The lmp and jkrflow.so used are, in order: the JKRFLOW_LMP / JKRFLOW_PLUGIN environment variables
(set by the test suite), or the ones built in <repo>/build by the README's commands.
"""
import os
import pathlib
import re
import subprocess

REPO = pathlib.Path(__file__).resolve().parents[2]

# Open MPI refuses to run as root without these.
MPI_ENV = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
    "OMPI_MCA_rmaps_base_oversubscribe": "1",
}


def lmp_executable():
    path = os.environ.get("JKRFLOW_LMP") or str(REPO / "build" / "deps" / "lammps-build" / "lmp")
    if not os.access(path, os.X_OK):
        raise FileNotFoundError(f"jkrflow: no LAMMPS executable at {path} (build first: see README.md)")
    return path


def plugin_path():
    path = os.environ.get("JKRFLOW_PLUGIN") or str(REPO / "build" / "jkrflow.so")
    if not os.path.exists(path):
        raise FileNotFoundError(f"jkrflow: no plugin at {path} (build first: see README.md)")
    return path


def command(script="in.lmp", variables=None, nprocs=1):
    """The command line that runs lmp with the plugin on script (in the working folder), logging
    to log.lammps, under mpiexec when nprocs > 1; floats are passed exactly (repr)."""
    cmd = [lmp_executable(), "-log", "log.lammps", "-echo", "none", "-in", script, "-var", "plugin", plugin_path()]
    if nprocs > 1:
        cmd = ["mpiexec", "-np", str(nprocs), "--oversubscribe"] + cmd
    for name, value in (variables or {}).items():
        cmd += ["-var", name, repr(value) if isinstance(value, float) else str(value)]
    return cmd


def preamble(box=None, boundary="f f f", ntypes=1, atom_map=True, ghost_velocity=True, processors=None, newton=None):
    """The opening lines of an input for the plugin's styles: the plugin (the ${plugin} variable
    that run() passes), SI units, atom_style sphere, the boundary (default "f f f"; None: no
    boundary command, LAMMPS's default "p p p"), and,
    when box ("xlo xhi ylo yhi zlo zhi") is given, a region 'box' and a box of ntypes atom types
    (None: the input makes its own, e.g. with read_data). atom_map: an atom map (compute
    agglomerate and per-atom lookups need one); ghost_velocity: comm_modify vel yes (the contact
    styles need it); processors, newton: those commands' values, when given (LAMMPS takes them only
    before the box exists)."""
    lines = ["plugin load ${plugin}", "units       si", "atom_style  sphere"]
    if atom_map:
        lines.append("atom_modify map array")
    if ghost_velocity:
        lines.append("comm_modify vel yes")
    if processors:
        lines.append(f"processors  {processors}")
    if newton:
        lines.append(f"newton      {newton}")
    if boundary:
        lines.append(f"boundary    {boundary}")
    if box:
        lines += [f"region      box block {box}", f"create_box  {ntypes} box"]
    return "\n".join(lines) + "\n"


def run(input_text, workdir, variables=None, timeout=600, nprocs=1, env=None, with_stderr=False):
    """Run lmp on an input script in workdir (under mpiexec when nprocs > 1); return its screen
    output (with stderr appended when with_stderr: a spawned solver's warnings go there). Raises on
    failure. env: the environment to run in (default: this process's)."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    script = workdir / "in.lmp"
    script.write_text(input_text)
    cmd = command(script.name, variables, nprocs)
    env = dict(env if env is not None else os.environ, **MPI_ENV)
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        # An error on one rank ends LAMMPS with MPI_Abort, which may drop buffered screen output:
        # the log file (flushed line by line) often still has the ERROR line.
        log = workdir / "log.lammps"
        tail = "\n".join(log.read_text(errors="replace").splitlines()[-15:]) if log.exists() else ""
        raise RuntimeError(f"lmp failed ({proc.returncode}) in {workdir}:\n{proc.stdout[-3000:]}\n"
                           f"{proc.stderr[-2000:]}\n--- log.lammps (end):\n{tail}")
    return proc.stdout + (proc.stderr if with_stderr else "")


def results(output, tag="JKRFLOW_RESULT"):
    """Parse 'TAG key value key value ...' lines printed by an input into a dict of floats."""
    out = {}
    for line in output.splitlines():
        if line.startswith(tag):
            words = line.split()[1:]
            out.update({k: float(v) for k, v in zip(words[::2], words[1::2])})
    return out


def loop_time(output):
    """(seconds, steps) of the last 'Loop time of T on P procs for N steps' line of a run."""
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", output)
    if not m:
        raise RuntimeError("lmp output has no 'Loop time' line")
    return float(m[-1][0]), int(m[-1][1])


def thermo_rows(output, run=0):
    """The numeric thermo rows of the run-th run of a LAMMPS output (0: the first), as lists of
    floats: the lines after a thermo header that parse as numbers, up to its 'Loop time'."""
    part = output.split("Loop time")[run] if run < output.count("Loop time") else output.split("Loop time")[-1]
    rows = []
    for line in part.splitlines():
        w = line.split()
        if not w or not w[0].lstrip("-").isdigit():
            continue
        try:
            rows.append([float(x) for x in w])
        except ValueError:
            pass
    return rows
