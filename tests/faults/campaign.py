"""Fault campaign of the coupled run: LAMMPS + lesDemFoam (fix cfd/couple) on the 1 mm periodic box
of the coupling tests (tests/openfoam/periodic_box, the pipe's settings: backward, PISO,
implicit exchange), 40 adhesive spheres of 60 um (collisions resolved: the Hertz time ~20 steps), the HDF5 file (fix jkrflow/hdf5, stats every exchange)
and restart files every 5 exchanges. Each trial starts the run, waits a random time after the
first exchange and then applies one fault:

  kill_dem    SIGKILL to LAMMPS
  kill_cfd    SIGKILL to the lesDemFoam rank
  stall_cfd   SIGSTOP to the lesDemFoam rank (fix cfd/couple timeout 10 s)

and checks:
  ended       the run ends within 30 s of the fault: LAMMPS with an error naming the cause for
              the CFD faults; for kill_dem the solver is gone (Open MPI's daemon ends it, without a
              message: LAMMPS, killed, cannot write one)
  no_orphans  no process of the trial is left 30 s after the fault
  h5          pipe.h5 opens and holds every record whose thermo line was printed (each record is
              written and flushed before its line)
  restart     a run from the last restart file (with its fluid fields) goes on; restart files
              and fields both exist from the 5th exchange on (a fault before: counted as n/a)

    PYTHONPATH=python /usr/bin/python3 tests/faults/campaign.py [--trials N] [--seed S] [-o OUT.md]

(env as for the tests: JKRFLOW_LMP, JKRFLOW_PLUGIN, JKRFLOW_LESDEMFOAM, build/ by default). Each
trial takes 10-25 s. tests/faults/test_faults.py runs a shortened campaign in CI."""
import argparse
import os
import pathlib
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
for var, path in (("JKRFLOW_LMP", "build/deps/lammps-build/lmp"), ("JKRFLOW_PLUGIN", "build/jkrflow.so"),
                  ("JKRFLOW_LESDEMFOAM", "build/bin/lesDemFoam")):
    os.environ.setdefault(var, str(REPO / path))
sys.path.insert(0, str(REPO / "tests" / "lammps"))
sys.path.insert(0, str(REPO / "python"))
import test_lesdemfoam_coupling as scene   # noqa: E402  (the coupling tests' case and helpers)

from jkrflow import foam, h5, lammps   # noqa: E402

FAULTS = ("kill_dem", "kill_cfd", "stall_cfd")
EVERY, RESTART_EVERY, TIMEOUT = 10, 50, 10

INPUT = """
plugin load ${plugin}
${start}
comm_modify vel yes
neighbor    2e-5 bin
neigh_modify binsize 2.5e-4
pair_style  jkr/rolling
pair_coeff  * * E 1e6 nu 0.3 e 0.5 mu 0.3 gamma 0.01 hysteresis 0.5
fix         cpl all cfd/couple every ${every} solver ${solver} nprocs 1 case case force ff timeout ${timeout}
fix         ff all fluid/force rho 1.2 mu 1.8e-5 field fix cpl drag bso
fix         integrate all nve/sphere
timestep    1e-6
compute     agg all agglomerate
fix         out all jkrflow/hdf5 ${h5} stats agg ${every}
restart     ${restart_every} restart.*
thermo_style custom step c_agg[1] c_agg[2]
thermo_modify format float %.17g flush yes
thermo      ${every}
run         ${nsteps}
"""

FRESH = """units       si
atom_style  sphere
atom_modify map array
boundary    p p p
region      box block 0 1e-3 0 1e-3 0 1e-3
create_box  1 box
${atoms}
set         type 1 density 2500
velocity    all create 1e-9 2018 dist gaussian
variable    vx atom 0.01*normal(0.0,1.0,7)
variable    vy atom 0.01*normal(0.0,1.0,8)
variable    vz atom 0.01*normal(0.0,1.0,9)
velocity    all set v_vx v_vy v_vz"""


def spheres(n=40, d=6e-5, seed=3):
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        p = tuple(rng.uniform(d, 1e-3 - d) for _ in range(3))
        if all(sum((a - b) ** 2 for a, b in zip(p, q[:3])) > (1.5 * d) ** 2 for q in out):
            out.append(p + (d,))
    return out


def trial_processes(d):
    """PIDs of the processes working in the trial folder d (LAMMPS, the launcher, the solver)."""
    pids = []
    for p in pathlib.Path("/proc").iterdir():
        if not p.name.isdigit() or int(p.name) == os.getpid():
            continue
        try:
            if pathlib.Path(p / "cwd").resolve() == d.resolve():
                pids.append((int(p.name), (p / "comm").read_text().strip()))
        except OSError:
            pass
    return pids


def thermo_steps(log):
    steps = []
    if not log.exists():
        return steps
    text = log.read_text(errors="replace").split("Loop time")[0]
    for line in text.splitlines():
        w = line.split()
        if len(w) == 3 and w[0].isdigit():
            steps.append(int(w[0]))
    return steps


def start(d, h5name="pipe.h5", restart=None, nsteps=10**7, timeout=TIMEOUT, screen="screen.txt"):
    if restart:
        head = f"read_restart {restart}"
    else:
        head = FRESH.replace("${atoms}", scene.atoms(spheres()))
    text = INPUT.replace("${start}", head)
    (d / "in.lmp").write_text(text)
    v = dict(every=EVERY, solver=os.environ["JKRFLOW_LESDEMFOAM"], timeout=timeout, h5=h5name,
             restart_every=RESTART_EVERY, nsteps=nsteps)
    cmd = lammps.command("in.lmp", v)
    if restart:   # the first run's log stays
        cmd[cmd.index("log.lammps")] = "restart.log"
    log = open(d / screen, "w")
    return subprocess.Popen(cmd, cwd=d, env=dict(foam.environment(), **lammps.MPI_ENV), stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)


def solver_pid(d, wait=60):
    deadline = time.time() + wait
    while time.time() < deadline:
        for pid, comm in trial_processes(d):
            if comm == "lesDemFoam":
                return pid
        time.sleep(0.05)
    return None


EXPECTED = {
    # LAMMPS's own error line (the launcher's report on stderr says the same without "ERROR")
    "kill_cfd": r"ERROR[^\n]*solver rank 0 \(pid \d+\) was ended by signal 9",
    "stall_cfd": rf"ERROR[^\n]*within {TIMEOUT} s [^\n]*the peer process \d+ is stopped",
    # kill_dem: nothing is left to name it. Open MPI's daemon, which loses its lifeline to LAMMPS,
    # SIGKILLs the solver within about a second, before the solver's own watch of the DEM
    # processes (every 0.1 s) reports: the check is that the solver is gone.
    "kill_dem": None,
}


def kill_all(d, proc=None):
    """SIGKILL what is left of a trial: LAMMPS's process group, then every process working in d."""
    if proc is not None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
    for pid, _ in trial_processes(d):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def trial(d, fault, delay):
    """One trial in the fresh folder d; returns a dict of the checks (True, False or None for n/a)
    and notes. Whatever happens, nothing of it is left running."""
    d.mkdir(parents=True)
    procs = []
    try:
        return _trial(d, fault, delay, procs)
    finally:
        for p in procs:
            kill_all(d, p)
        kill_all(d)


def _trial(d, fault, delay, procs):
    scene.make_case(d, U=(0.05, 0.02, 0))
    proc = start(d)
    procs.append(proc)
    res = {"fault": fault, "delay": delay}
    dat = d / "case" / "jkrflow.dat"
    deadline = time.time() + 120
    while time.time() < deadline and not (dat.exists() and dat.read_text().strip()):
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    cfd = solver_pid(d)
    if proc.poll() is not None or cfd is None:
        res["note"] = "the run did not start: " + (d / "screen.txt").read_text()[-500:]
        return res
    time.sleep(delay)
    seen = thermo_steps(d / "log.lammps")
    target = proc.pid if fault == "kill_dem" else cfd
    t0 = time.time()
    os.kill(target, signal.SIGSTOP if fault == "stall_cfd" else signal.SIGKILL)
    res["step"] = seen[-1] if seen else None
    # The end: LAMMPS's exit (CFD faults), the solver's (kill_dem).
    ended = None
    while time.time() - t0 < 30:
        if fault == "kill_dem":
            alive = [p for p, c in trial_processes(d) if c == "lesDemFoam"]
            if not alive:
                ended = time.time() - t0
                break
        elif proc.poll() is not None:
            ended = time.time() - t0
            break
        time.sleep(0.05)
    if proc.poll() is None and fault != "kill_dem":
        proc.kill()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass
    screen = (d / "screen.txt").read_text(errors="replace") + (d / "log.lammps").read_text(errors="replace") \
        if (d / "log.lammps").exists() else (d / "screen.txt").read_text(errors="replace")
    named = EXPECTED[fault] is None or re.search(EXPECTED[fault], screen) is not None
    res["ended_s"] = ended
    res["ended"] = ended is not None and named and (fault == "kill_dem" or proc.returncode not in (0, None))
    if not named:
        res["note"] = "no message naming the cause; last lines: " + " | ".join(screen.strip().splitlines()[-4:])
    # Orphans: 30 s after the fault at most.
    while time.time() - t0 < 30 and trial_processes(d):
        time.sleep(0.1)
    left = trial_processes(d)
    res["no_orphans"] = not left
    kill_all(d)   # clean up for the next trial
    if left:
        res["note"] = res.get("note", "") + f" left: {left}"
    # The HDF5 file: every record whose thermo line was printed (the thermo lines read now).
    seen = thermo_steps(d / "log.lammps")
    try:
        run = h5.load(d)
        steps = [int(s) for s in run.stats["step"]]
        res["h5"] = steps[:len(seen)] == seen and len(steps) >= len(seen)
        if not res["h5"]:
            res["note"] = res.get("note", "") + f" h5 steps {steps[-3:]} against thermo {seen[-3:]}"
    except Exception as exc:   # the file must open: any failure is the finding
        res["h5"] = False
        res["note"] = res.get("note", "") + f" h5: {exc}"
    # Restart from the last restart file (the solver starts from the fields written with it).
    files = sorted((p for p in d.glob("restart.*") if p.suffix[1:].isdigit()), key=lambda p: int(p.suffix[1:]))
    if not files:
        res["restart"] = None
    else:
        last = files[-1]
        r = start(d, h5name="restarted.h5", restart=last.name,
                  nsteps=2 * EVERY, timeout=60, screen="restart_screen.txt")
        procs.append(r)
        try:
            r.wait(timeout=120)
        except subprocess.TimeoutExpired:
            r.kill()
        out = (d / "restart_screen.txt").read_text(errors="replace") + (d / "restart.log").read_text(errors="replace")
        res["restart"] = r.returncode == 0
        res["restart_step"] = int(last.suffix[1:])
        if r.returncode != 0:
            res["note"] = res.get("note", "") + " restart: " + " | ".join(out.strip().splitlines()[-4:])
    return res


def campaign(trials, seed=2026, work=None, log=print):
    rng = random.Random(seed)
    results = []
    with tempfile.TemporaryDirectory(dir=work) as tmp:
        for k in range(trials):
            for fault in FAULTS:
                delay = rng.uniform(0.2, 6.0)
                d = pathlib.Path(tmp) / f"{fault}_{k}"
                res = trial(d, fault, delay)
                results.append(res)
                log(f"{fault:9s} trial {k + 1}/{trials}: delay {delay:.2f} s, step {res.get('step')}, "
                    f"ended {res.get('ended')} ({res.get('ended_s') and round(res['ended_s'], 1)} s), no orphans "
                    f"{res.get('no_orphans')}, h5 {res.get('h5')}, restart {res.get('restart')} "
                    f"{res.get('note', '')}")
                shutil.rmtree(d, ignore_errors=True)
    return results


def table(results):
    lines = ["| fault | trials | ended within 30 s, cause named | no process left | pipe.h5 complete | restarted (n/a) | "
             "time to the end (s): median, max |", "|---|---|---|---|---|---|---|"]
    for fault in FAULTS:
        rs = [r for r in results if r["fault"] == fault]
        if not rs:
            continue
        times = sorted(r["ended_s"] for r in rs if r.get("ended_s") is not None)
        med = times[len(times) // 2] if times else float("nan")
        na = sum(r.get("restart") is None for r in rs)
        lines.append(f"| {fault} | {len(rs)} | {sum(bool(r.get('ended')) for r in rs)} | "
                     f"{sum(bool(r.get('no_orphans')) for r in rs)} | {sum(bool(r.get('h5')) for r in rs)} | "
                     f"{sum(r.get('restart') is True for r in rs)} ({na}) | "
                     f"{med:.1f}, {max(times) if times else float('nan'):.1f} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=20, help="trials per fault (default 20)")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("-o", "--out", help="write the table (markdown) here")
    a = ap.parse_args(argv)
    t0 = time.time()
    results = campaign(a.trials, a.seed)
    text = (f"# Fault campaign: {a.trials} trials per fault (seed {a.seed}), {time.time() - t0:.0f} s\n\n"
            "Made by `PYTHONPATH=python /usr/bin/python3 tests/faults/campaign.py "
            f"--trials {a.trials} --seed {a.seed}` (its docstring: the scene and the checks).\n\n" + table(results) + "\n")
    notes = [f"- {r['fault']} at {r['delay']:.2f} s: {r['note']}" for r in results if r.get("note")]
    if notes:
        text += "\nNotes:\n" + "\n".join(notes) + "\n"
    print(text)
    if a.out:
        pathlib.Path(a.out).write_text(text)
    bad = [r for r in results if not (r.get("ended") and r.get("no_orphans") and r.get("h5") and r.get("restart") is not False)]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
