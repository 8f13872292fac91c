"""Sweeps of the coupled pipe: Table 2 rows or a grid of groups, at a chosen scale, one folder per
run, resumed after a stop; the paper's overlay figures and a CSV of the headline numbers.

    /usr/bin/python3 -m jkrflow.sweep SWEEP.json -o OUT [--only NAME ...] [--dry-run | --report]

SWEEP.json (examples/pipe/sweeps/ holds the reproduction's):
  "scale":    what every run shares unless it says otherwise: mesh (a jkrflow.pipe.mesh preset, or
              [N_theta, N_r, N_x]), expansion, length (L/D), eps, phi, tplus (the coupled run, t+),
              spinup (single phase, t+), dem and cfd (MPI ranks), solvers (pipe.case.SOLVERS), seed;
  "defaults": groups every run starts from (any jkrflow.pipe.case.Groups field: Re, St_e, lam, Ad, e, ...);
  "runs":     [{"name": ..., "row": N (a Table 2 row's groups), <group or scale keys>, <knobs>}, ...], the
              knobs of jkrflow.pipe.case.write_case: lift (true), cfd_per_tplus (160), dem_per_cfd (500),
              flow_seed (2018: the initial perturbation of the spin-up, i.e. the flow realisation),
              coupling (implicit | explicit), volume_fraction (divided | centred), damping (hertz | contact);
  "grid":     {"KEY": [v1, v2, ...], ...}: the runs of every combination (named KEY=v,...), after "runs";
  "times":    the t+ of the headline numbers (default [25, 50, 75, 100], those within tplus);
  "label":    the group that labels the overlays (default: the one the runs vary);
  "figures":  {"NAME": [run names] | {"runs": [run names], "style": GROUP}}: overlay sets (default:
              one, "all", of every run); with "style", a paired overlay: a line style per value
              of GROUP and a colour per value of the other group the runs vary (Fig. 8: lam, St_e);
  "reference", "seeds": a run and its realisations (the reference and other seeds or flows):
              table.md then compares every run with the realisations' mean at the last time, against a
              95 % prediction interval of one more realisation, and with the reference in cost;
  "findings": the paper's findings checked on the summaries, into OUT/findings.md (jkrflow.findings);
  "restart_plus": t+ between each run's restart files (default 5; 0: none), below.

"defaults" are for the runs without a row (a row sets every group); the scale's eps, phi, length
and mesh replace a row's (a scaled case keeps the row's Re, St_e, lambda, Ad and e). Runs of the same flow (Re, mesh, L/D, CFD solvers, spin-up) share one
single-phase spin-up (OUT/spinups/KEY), done once.

Each run goes in OUT/runs/NAME (the case, pipe.h5, the logs: bulky, not for committing) and
leaves OUT/summaries/NAME.json: its settings, the statistics series of compute agglomerate
(thinned to at most MAX_RECORDS records), the radial C_r/C at those records, and its wall and CPU
time. A run whose summary exists is skipped: the summaries are small, commit them, and a sweep
that was stopped (or killed) resumes with the unfinished runs. A run writes restart files every
"restart_plus" t+ (default 5; 0: none) and continues from its latest complete one (pipe.in's
resume: pipe.h5's series go on from it), else starts over; its summary lists the segments and
their commits, and its wall time is theirs together. A summary whose
settings differ from its sweep entry stops the sweep naming the keys. From the summaries: OUT/headline.csv
(per run and time: fraction in agglomerates, mean and largest size, fraction deposited),
OUT/figures/SET/*.png (jkrflow.plot's figures, overlaid), OUT/table.md. --report writes those from the
summaries alone; --dry-run lists the runs, their particle counts and the estimated cost. To stop
a sweep between runs (its current run finishes and is summarised), create the file OUT/STOP.
"""
import argparse
import csv
import ctypes
import dataclasses
import datetime
import itertools
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from jkrflow import foam, h5, lammps, pipe

SCALE_KEYS = {"mesh": "demo", "expansion": None, "length": None, "eps": None, "phi": None, "tplus": 10.0,
              "spinup": 8.0, "dem": 1, "cfd": 1, "solvers": "fast", "seed": 2018}
RUN_KEYS = {"lift": True, "flow_seed": 2018, "cfd_per_tplus": pipe.case.CFD_PER_D_OVER_U, "dem_per_cfd": pipe.case.DEM_PER_CFD,
            "coupling": "implicit", "volume_fraction": "divided", "damping": "hertz"}   # the coupled knobs (pipe.case.write_case)
GROUP_KEYS = {f.name for f in dataclasses.fields(pipe.case.Groups)}
MESHES = dict(pipe.mesh.PRESETS, demo=pipe.demo.DEMO_MESH)
HEADLINE = ("fraction_in_agglomerates", "mean_size", "max_size", "fraction_deposited")
MAX_RECORDS = 401
RESTART_PLUS = 5.0   # t+ between a run's restart files (sweep key "restart_plus"; 0: none)


class SweepError(RuntimeError):
    pass


class RunFailed(SweepError):
    """A coupled run that stopped with an error of its own (an unstable setting, say): recorded in
    its summary, and the sweep goes on."""


def _name_value(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def set_members(members):
    """The run names of a "figures" set (a list, or a dict with "runs")."""
    return members["runs"] if isinstance(members, dict) else members


def expand(sweep):
    """The runs of a sweep: a list of dicts, each with every scale, group and run key resolved."""
    unknown = set(sweep) - {"scale", "defaults", "runs", "grid", "times", "label", "figures", "title", "about",
                            "reference", "seeds", "findings", "restart_plus"}
    if unknown:
        raise SweepError(f"unknown sweep keys: {sorted(unknown)}")
    scale = dict(SCALE_KEYS)
    for k, v in sweep.get("scale", {}).items():
        if k not in SCALE_KEYS:
            raise SweepError(f"scale: unknown key '{k}' (known: {sorted(SCALE_KEYS)})")
        scale[k] = v
    entries = [dict(r) for r in sweep.get("runs", [])]
    grid = sweep.get("grid", {})
    if grid:
        keys = list(grid)
        for values in itertools.product(*(grid[k] for k in keys)):
            entries.append(dict(zip(keys, values), name=",".join(f"{k}={_name_value(v)}" for k, v in zip(keys, values))))
    if not entries:
        raise SweepError("the sweep has no runs (give 'runs' or 'grid')")
    named = {e.get("name") for e in entries}
    for set_name, members in sweep.get("figures", {}).items():
        if isinstance(members, dict):
            if set(members) - {"runs", "style"} or not isinstance(members.get("runs"), list):
                raise SweepError(f"figures: set {set_name} must be a list of runs or {{\"runs\": [...], \"style\": GROUP}}")
            if members.get("style") is not None and members["style"] not in GROUP_KEYS:
                raise SweepError(f"figures: set {set_name}: style '{members['style']}' is not a group "
                                 f"(one of {sorted(GROUP_KEYS)})")
        missing = [n for n in set_members(members) if n not in named]
        if missing:
            raise SweepError(f"figures: set {set_name} names runs that are not in the sweep: {missing}")
    runs, names = [], set()
    for e in entries:
        name = e.pop("name", None)
        if not name or not re.fullmatch(r"[A-Za-z0-9_.,=+-]+", name):
            raise SweepError(f"run {name!r}: a name of letters, digits and _.,=+- is needed")
        if name in names:
            raise SweepError(f"run {name}: named twice")
        names.add(name)
        bad = set(e) - set(SCALE_KEYS) - GROUP_KEYS - set(RUN_KEYS) - {"row"}
        if bad:
            raise SweepError(f"run {name}: unknown keys {sorted(bad)}")
        s = dict(scale, **RUN_KEYS)
        s.update({k: v for k, v in e.items() if k in SCALE_KEYS or k in RUN_KEYS})
        if s["solvers"] not in pipe.case.SOLVERS:
            raise SweepError(f"run {name}: solvers must be one of {sorted(pipe.case.SOLVERS)} (got {s['solvers']!r})")
        if set(sweep.get("defaults", {})) - GROUP_KEYS:
            raise SweepError(f"defaults: unknown groups {sorted(set(sweep['defaults']) - GROUP_KEYS)}")
        # A row sets every group itself (the defaults are for the runs without one); the scale and
        # the entry's own keys then replace what they name.
        groups = dict(dataclasses.asdict(pipe.case.Groups()), **sweep.get("defaults", {}))
        if "row" in e:
            rows = pipe.case.table2()
            if e["row"] not in rows:
                raise SweepError(f"run {name}: row must be one of 1..{max(rows)} (got {e['row']})")
            groups = dataclasses.asdict(rows[e["row"]][0])
        for k, sk in (("eps", "eps"), ("phi", "phi"), ("length_over_d", "length")):
            if s[sk] is not None:
                groups[k] = float(s[sk])
        groups.update({k: v for k, v in e.items() if k in GROUP_KEYS})
        try:
            g = pipe.case.Groups(**{k: float(v) for k, v in groups.items()})
            g.check()
        except (TypeError, ValueError) as err:
            raise SweepError(f"run {name}: {err}")
        if not isinstance(s["lift"], bool):
            raise SweepError(f"run {name}: lift must be true or false (got {s['lift']!r})")
        for key in ("cfd_per_tplus", "dem_per_cfd", "flow_seed", "seed", "dem", "cfd", "tplus", "spinup"):
            if isinstance(s[key], bool) or not isinstance(s[key], (int, float)):
                raise SweepError(f"run {name}: {key} must be a number (got {s[key]!r})")
        for key, allowed in (("coupling", ("implicit", "explicit")), ("volume_fraction", ("divided", "centred")),
                             ("damping", tuple(sorted(pipe.case.DAMPING)))):
            if s[key] not in allowed:
                raise SweepError(f"run {name}: {key} must be one of {', '.join(allowed)} (got {s[key]!r})")
        try:
            pipe.case.physical(g, cfd_per_tplus=s["cfd_per_tplus"], dem_per_cfd=s["dem_per_cfd"])
        except ValueError as err:
            raise SweepError(f"run {name}: {err}")
        s["name"], s["row"], s["groups"] = name, e.get("row"), dataclasses.asdict(g)
        runs.append(s)
    return runs


def mesh_of(s):
    m = s["mesh"]
    if isinstance(m, str):
        if m not in MESHES:
            raise SweepError(f"run {s['name']}: mesh '{m}' is not one of {sorted(MESHES)}")
        mesh = MESHES[m]
    else:
        mesh = pipe.mesh.PipeMesh(*[int(n) for n in m])
    mesh = dataclasses.replace(mesh, length_over_d=s["groups"]["length_over_d"])
    return dataclasses.replace(mesh, expansion=float(s["expansion"])) if s["expansion"] else mesh


def flow_key(s):
    """The spin-up a run starts from: one per flow (Re, mesh, L/D, solvers and their fingerprint,
    spin-up length, the seed of the initial perturbation). It is spun up at the paper's CFD step, also for a run with
    another: the run's controlDict sets its own step, and backward takes the change (the old step
    is in uniform/time), so that runs of several CFD steps start from the same realisation."""
    m = mesh_of(s)
    seed = "" if s["flow_seed"] == RUN_KEYS["flow_seed"] else f"_seed{s['flow_seed']}"
    return (f"Re{s['groups']['Re']:g}_{m.n_theta}x{m.n_r}x{m.n_x}_q{m.expansion:g}_L{m.length_over_d:g}"
            f"_{pipe.case.solvers_id(s['solvers'])}_t{s['spinup']:g}{seed}")


def settings_of(s):
    """What a summary records of its run's settings (and compares on resume), the solvers'
    fingerprint among them."""
    out = {k: s[k] for k in sorted(s) if k != "name"}
    out["solvers_id"] = pipe.case.solvers_id(s["solvers"])
    out["decomposition"] = list(pipe.case.split(s["cfd"]))
    return out


def differences(summary, s):
    want, have = settings_of(s), summary.get("settings", {})
    return sorted(k for k in set(want) | set(have) if json.dumps(want.get(k)) != json.dumps(have.get(k)))


def env():
    return dict(foam.environment(), **lammps.MPI_ENV)


def _decompose(cfd, n, latest=False):
    pipe.case.decompose(cfd, n, latest=latest)


def spinup_cost(out, s):
    """The wall time (s) the run's spin-up took and its CFD ranks (written when it was done)."""
    f = out / "spinups" / flow_key(s) / "done"
    w = f.read_text().split() if f.exists() else []
    return (float(w[0]), int(w[3])) if len(w) >= 4 else (0.0, 1)


def spinup(out, s, log):
    """The spun-up single-phase case of the run's flow (done once per flow); returns its folder."""
    key = flow_key(s)
    folder = out / "spinups" / key
    if (folder / "done").exists():
        return folder
    if folder.exists():
        shutil.rmtree(folder)
    log(f"spin-up {key}: single phase to t+ = {s['spinup']:g} on {s['cfd']} CFD rank(s)")
    t0 = time.time()
    pipe.case.write_case(folder, pipe.case.Groups(**s["groups"]), mesh_of(s), ncfd=s["cfd"], tplus=0.0,
                         spinup_plus=s["spinup"], solvers=s["solvers"])
    pipe.flow.write_initial_field(folder, seed=int(s["flow_seed"]))
    cfd = folder / "cfd"
    solver = foam.solver_executable()
    if s["spinup"] > 0:
        _decompose(cfd, s["cfd"])
        cmd = [solver, "-case", str(cfd)] if s["cfd"] == 1 else \
            ["mpiexec", "-n", str(s["cfd"]), solver, "-case", str(cfd), "-parallel"]
        with open(cfd / "log.spinup", "w") as f:
            if subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=env()).returncode != 0:
                raise SweepError(f"the spin-up of {key} failed: see {cfd / 'log.spinup'}")
        if s["cfd"] > 1:
            foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar", timeout=3600)
            for p in cfd.glob("processor*"):
                shutil.rmtree(p)
    (folder / "done").write_text(f"{time.time() - t0:.1f} s on {s['cfd']} CFD rank(s)\n")
    log(f"spin-up {key}: done in {time.time() - t0:.0f} s")
    return folder


def _write_json(path, data):
    tmp = path.with_name(f".{path.name}")
    tmp.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n")
    tmp.replace(path)   # whole or absent


@dataclasses.dataclass
class Start:
    """Where a run starts: a fresh start (restart None) or the restart file it continues from, its
    step, and the run's progress record (resume.json: its settings and one entry per segment, a
    start of LAMMPS, with the last step it printed and its wall time)."""
    restart: object
    step: int
    state: dict
    finished: bool = False   # its last segment reached the end (the sweep stopped before its summary)


def total_steps(s, p):
    """The DEM steps of a run's whole length (pipe.in's nsteps)."""
    every = p["steps_per_exchange"]
    return round(s["tplus"] * p["D"] / (p["U"] * p["dt_dem"]) / every) * every


def resume_point(run, s):
    """The Start of an unfinished run that can continue, or None: the latest restart file before
    the last step its progress record saw, the record made with the run's settings. A restart file
    is known whole only once a later step's thermo line was printed: LAMMPS 2025 prints a step's
    line before it writes that step's restart file (LAMMPS 2021 after), so a run killed at that
    line leaves the file cut short. fix cfd/couple has the fluid's fields written before LAMMPS
    opens the file (at end_of_step)."""
    try:
        state = json.loads((run / "resume.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if json.dumps(state.get("settings")) != json.dumps(settings_of(s)) or not (run / "params.json").exists():
        return None
    seen = max((g.get("last_step", -1) for g in state.get("segments", [])), default=-1)
    p = json.loads((run / "params.json").read_text())["physical"]
    if seen >= total_steps(s, p) and (run / "pipe.h5").exists():
        return Start(None, seen, state, finished=True)
    steps = sorted((int(m.group(1)) for m in (re.fullmatch(r"restart\.(\d+)", f.name) for f in run.glob("restart.*"))
                    if m), reverse=True)
    for step in steps:
        if 0 < step < seen:
            return Start(run / f"restart.{step}", step, state)
    return None


def prepare(out, s, log, restart_plus=RESTART_PLUS):
    """The run's case folder and where it starts: an unfinished run with a restart file continues
    from its latest one (resume_point); any other starts over in a new folder (its own pipe.in and
    particles, the spin-up's mesh and latest fields). Returns (folder, physical values, Start)."""
    base = spinup(out, s, log)
    run = out / "runs" / s["name"]
    start = resume_point(run, s) if run.exists() else None
    if start:
        p = json.loads((run / "params.json").read_text())["physical"]
        return run, p, start
    if run.exists():
        shutil.rmtree(run)   # an unfinished run without a restart file starts over
    p, _ = pipe.case.write_case(run, pipe.case.Groups(**s["groups"]), mesh_of(s), ncfd=s["cfd"], tplus=s["tplus"],
                                seed=int(s["seed"]), lift=bool(s["lift"]), title=f"sweep run {s['name']}",
                                spinup_plus=s["spinup"], solvers=s["solvers"], cfd_per_tplus=s["cfd_per_tplus"],
                                dem_per_cfd=s["dem_per_cfd"], coupling=s["coupling"], damping=s["damping"],
                                volume_fraction=s["volume_fraction"], restart_plus=restart_plus)
    cfd, src = run / "cfd", base / "cfd"
    shutil.rmtree(cfd / "constant" / "polyMesh", ignore_errors=True)
    shutil.copytree(src / "constant" / "polyMesh", cfd / "constant" / "polyMesh")
    latest = foam.time_folders(src)[-1]
    shutil.rmtree(cfd / "0", ignore_errors=True)
    shutil.copytree(latest, cfd / latest.name)
    _decompose(cfd, s["cfd"], latest=True)
    return run, p, Start(None, 0, {"settings": settings_of(s), "segments": []})


INTERRUPTING = (signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP)   # an operator or the OOM killer


def _die_with_parent():
    """In the child before exec: end it (SIGTERM) when the sweep's process ends, also by SIGKILL, so
    that no run goes on writing into a folder a resumed sweep starts over."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, int(signal.SIGTERM))   # PR_SET_PDEATHSIG


def interrupted(code, text):
    """Whether a coupled run's end was an interruption (a signal from outside) rather than a
    failure of the run: its own exit by such a signal, or a rank or solver rank killed by one."""
    sig = -code if code < 0 else (code - 128 if code > 128 else 0)
    if sig in INTERRUPTING:
        return True
    names = "|".join(str(int(x)) for x in INTERRUPTING)
    return bool(re.search(rf"(exited on signal|killed by signal) ({names})\b", text))


def thermo_line(w, p):
    """Whether the words of an output line are pipe.in's thermo line (step, t+, agglomerates,
    fraction, size, deposited, time left): its step a whole number of exchanges and its t+ that
    step's. The last step it shows bounds the restart files a resumed run may use."""
    if len(w) != 7 or not w[0].isdigit():
        return False
    try:
        tp = float(w[1])
    except ValueError:
        return False
    step = int(w[0])
    return step % p["steps_per_exchange"] == 0 and abs(tp - step * p["dt_dem"] * p["U"] / p["D"]) <= 1e-6 * max(1.0, tp)


def run_coupled(run, s, p, log, progress, start):
    """The coupled run (LAMMPS on s['dem'] ranks spawning lesDemFoam on s['cfd']), from its Start;
    returns this segment's wall time (s). The progress record (run/resume.json) is written at the
    segment's start and end, at each restart step's thermo line and the line after it (that file
    is whole then: resume_point), and every 10 s; the logs of earlier segments are kept as
    log.lammps.K, log.run.K."""
    variables = {"plugin": lammps.plugin_path(), "solver": foam.solver_executable()}
    segments = start.state["segments"]
    if start.restart is not None:
        variables["resume"] = start.step
        for name in ("log.lammps", "log.run"):
            if (run / name).exists():
                (run / name).replace(run / f"{name}.{len(segments) - 1}")
    cmd = lammps.command("pipe.in", variables, nprocs=int(s["dem"]))
    every = int(json.loads((run / "params.json").read_text()).get("restart_every", 0))
    seg = {"from_step": start.step, "last_step": start.step, "wall_s": 0.0, "commit": code_version()["commit"],
           "started": datetime.datetime.now().isoformat(timespec="seconds")}
    segments.append(seg)
    _write_json(run / "resume.json", start.state)
    t0 = written = time.time()
    with open(run / "log.run", "w") as f:
        proc = subprocess.Popen(cmd, cwd=run, env=env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                preexec_fn=_die_with_parent)
        shown, restart_before = -1.0, False
        for line in proc.stdout:
            f.write(line)
            w = line.split()
            if thermo_line(w, p):   # thermo: step t+ agglomerates fraction size deposited left
                step, tp, now = int(w[0]), float(w[1]), time.time()
                seg["last_step"], seg["wall_s"] = step, now - t0
                at_restart = bool(every) and step % every == 0 and step > start.step
                if at_restart or restart_before or now - written > 10:   # (the last step's line: finished)
                    _write_json(run / "resume.json", start.state)
                    written = now
                restart_before = at_restart
                if tp - shown >= 0.1 * max(1.0, s["tplus"] / 10) - 1e-9 or tp >= s["tplus"] - 1e-9:
                    shown = tp
                    progress(tp, now - t0, float(w[3]), float(w[4]))
        code = proc.wait()
    wall = time.time() - t0
    seg["wall_s"] = wall
    _write_json(run / "resume.json", start.state)
    text = (run / "log.run").read_text() if code != 0 else ""
    if code != 0 and interrupted(code, text):   # the sweep was interrupted, the run did not fail
        raise SweepError(f"run {s['name']}: the coupled run was interrupted (exit {code}); rerun the sweep to resume it")
    if code != 0:
        errors = [l.strip() for l in text.splitlines() if "ERROR" in l or "FOAM FATAL" in l]
        raise RunFailed(f"the coupled run failed ({code}): {errors[0] if errors else text[-300:].strip()} "
                        f"(see {run / 'log.run'})")
    return wall


def thin(n, keep):
    """At most MAX_RECORDS record indices out of n, evenly spaced, the first, last and `keep` included."""
    idx = set(np.linspace(0, n - 1, min(n, MAX_RECORDS - len(keep))).round().astype(int).tolist()) | set(keep)
    return sorted(i for i in idx if 0 <= i < n)


def core_seconds(s, wall):
    """The CPU time a run takes of the machine: its wall time on the cores its ranks occupy."""
    return wall * min(int(s["dem"]) + int(s["cfd"]), os.cpu_count() or 1)


def headline(stats, times):
    """The headline numbers at the records nearest to `times` (those within the run)."""
    tp = np.asarray(stats["t_plus"])
    out = []
    for t in times:
        if t <= tp[-1] * (1 + 1e-9):
            i = int(np.argmin(np.abs(tp - t)))
            out.append(dict({"t_plus": float(tp[i])}, **{k: float(stats[k][i]) for k in HEADLINE}))
    return out


def coupling_wait(run):
    """The seconds LAMMPS waited for the CFD side (its closing 'jkrflow coupling' line), or None."""
    log = run / "log.lammps"
    m = re.search(r"of which ([0-9.eE+-]+) s waiting for the CFD side", log.read_text()) if log.exists() else None
    return float(m.group(1)) if m else None


def code_version():
    """The code a run ran with: the repository's commit (git describe; '-dirty' with uncommitted
    changes) and the plugin and lmp it loaded, so that a summary says which version made it."""
    repo = pathlib.Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(["git", "-C", str(repo), "describe", "--always", "--dirty", "--abbrev=12"],
                                capture_output=True, text=True, timeout=30).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    return {"commit": commit, "plugin": lammps.plugin_path(), "lmp": lammps.lmp_executable()}


def summarise(run, s, p, wall, times, segments=None):
    """The run's summary. segments: its progress record's (a run continued from restart files has
    several): the wall time is theirs together, work lost after the last restart file included
    (so wall_s_per_tplus and the table's cost ratios count that work too); cfd_wait_s is the last
    segment's (only a LAMMPS that ends prints it), and the cost model takes that segment's wall
    time over its t+ (cost_wall_s, cost_tplus)."""
    segments = segments or [{"from_step": 0, "wall_s": wall, "commit": code_version()["commit"]}]
    to_tplus = lambda step: step * p["dt_dem"] * p["U"] / p["D"]
    wall = sum(g["wall_s"] for g in segments)
    r = h5.load(run / "pipe.h5")
    tp = r.t_plus()
    keep = [int(np.argmin(np.abs(tp - t))) for t in times if t <= tp[-1] * (1 + 1e-9)]
    idx = thin(len(tp), keep)
    stats = {"t_plus": tp[idx].tolist()}
    for k in h5.SCALARS:
        if k in r.stats:
            stats[k] = r.stats[k][idx].tolist()
    radial = {k: r.radial[k][idx].tolist() for k in ("C_particles", "C_agglomerates") if k in r.radial}
    spin_wall, spin_ranks = spinup_cost(run.parent.parent, s)
    return {"name": s["name"], "settings": settings_of(s), "n_p": p["n_p"], "cells": mesh_of(s).cells,
            "physical": {k: p[k] for k in ("U", "D", "d_p", "rho_p", "E_eff", "gamma", "dt_dem", "dt_cfd")},
            "params": {k: v for k, v in r.params.items() if isinstance(v, (int, float, str))},
            "stats": stats, "radial": radial, "r_edges": r.r_edges().tolist() if r.radial else [],
            "spinup": {"key": flow_key(s), "wall_s": spin_wall, "cpu_s": spin_wall * min(spin_ranks, os.cpu_count() or 1)},
            "headline": headline(stats, times), "wall_s": wall, "cpu_s": core_seconds(s, wall),
            "wall_s_per_tplus": wall / s["tplus"], "cfd_wait_s": coupling_wait(run),
            "cost_wall_s": segments[-1]["wall_s"], "cost_tplus": s["tplus"] - to_tplus(segments[-1]["from_step"]),
            "segments": [{"from_tplus": to_tplus(g["from_step"]), "to_tplus": to_tplus(g.get("last_step", 0)) if i < len(segments) - 1
                          else s["tplus"], "wall_s": g["wall_s"], "commit": g["commit"]} for i, g in enumerate(segments)],
            "code": code_version(), "finished": datetime.datetime.now().isoformat(timespec="seconds")}


class SummaryRun:
    """A summary seen as a jkrflow.h5.Run (what jkrflow.plot reads)."""

    def __init__(self, summary):
        self.summary = summary
        self.params = dict(summary["params"])
        self.params.update({k: v for k, v in summary["settings"]["groups"].items()})
        self.params["lambda"] = self.params.get("lam")
        self.stats = {k: np.asarray(v) for k, v in summary["stats"].items()}
        self.radial = {k: np.asarray(v) for k, v in summary["radial"].items()}
        self.radial_attrs = {"r_edges": summary["r_edges"]}
        self.path = pathlib.Path(summary["name"]) / "summary"

    @property
    def name(self):
        return self.summary["name"]

    def t_plus(self):
        return self.stats["t_plus"]

    def time_axis(self):
        return self.stats["t_plus"], r"$t^+ = tU/D$"

    def r_edges(self):
        return np.asarray(self.radial_attrs["r_edges"])


def times_of(sweep):
    return [float(t) for t in sweep.get("times", [25, 50, 75, 100])]


def varied(runs):
    """The groups that differ between runs, in Groups' order."""
    return [k for k in (f.name for f in dataclasses.fields(pipe.case.Groups))
            if len({r["groups"][k] for r in runs}) > 1]


def report(out, sweep, runs, log=print, base=None):
    """headline.csv, table.md and the figures from the summaries there are, and findings.md when
    the sweep has a "findings" entry (its paths relative to base, the sweep file's folder);
    returns their count."""
    from jkrflow import plot
    summaries = {}
    for s in runs:
        f = out / "summaries" / f"{s['name']}.json"
        if f.exists():
            summaries[s["name"]] = json.loads(f.read_text())
    failed = {n: sm["failed"] for n, sm in summaries.items() if "failed" in sm}
    summaries = {n: sm for n, sm in summaries.items() if "failed" not in sm}
    if not summaries and not failed:
        log("no finished runs yet")
        return 0
    times = times_of(sweep)
    for sm in summaries.values():   # at the sweep's times now (they may have been edited since the run)
        sm["headline"] = headline(sm["stats"], times)
    keys = varied(runs)
    with open(out / "headline.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run"] + [f.name for f in dataclasses.fields(pipe.case.Groups)] +
                   ["mesh", "cells", "n_p", "seed", "lift", "t_plus"] + list(HEADLINE) + ["wall_s", "cpu_s"])
        for s in runs:
            sm = summaries.get(s["name"])
            if not sm:
                continue
            m = s["mesh"] if isinstance(s["mesh"], str) else "x".join(map(str, s["mesh"]))
            for h in sm["headline"]:
                w.writerow([s["name"]] + [s["groups"][k.name] for k in dataclasses.fields(pipe.case.Groups)] +
                           [m, sm["cells"], sm["n_p"], s["seed"], s["lift"], f"{h['t_plus']:.4g}"] +
                           [f"{h[k]:.6g}" for k in HEADLINE] + [f"{sm['wall_s']:.0f}", f"{sm['cpu_s']:.0f}"])
    lines = [f"# Sweep {sweep.get('title', out.name)} ({len(summaries)} of {len(runs)} runs finished"
             + (f", {len(failed)} failed" if failed else "") + ")", "",
             "| run | " + " | ".join(keys) + " | t+ | in agglomerates | mean size | largest | deposited | wall (s) |",
             "|---|" + "---|" * (len(keys) + 6)]
    for s in runs:
        sm = summaries.get(s["name"])
        if not sm or not sm["headline"]:
            continue
        h = sm["headline"][-1]
        lines.append(f"| {s['name']} | " + " | ".join(f"{s['groups'][k]:g}" for k in keys) +
                     f" | {h['t_plus']:.3g} | {h['fraction_in_agglomerates']:.4f} | {h['mean_size']:.3f} | "
                     f"{h['max_size']:.0f} | {h['fraction_deposited']:.4f} | {sm['wall_s']:.0f} |")
    for n, why in failed.items():
        lines.append(f"| {n} | " + " | ".join("" for _ in keys) + f" | failed: {why} | | | | | |")
    spinups = {sm["spinup"]["key"]: sm["spinup"]["cpu_s"] for sm in summaries.values()}
    cpu = sum(sm["cpu_s"] for sm in summaries.values()) + sum(spinups.values())
    lines += ["", f"CPU time of the finished runs and their {len(spinups)} spin-up(s): {cpu / 3600:.2f} core-hours "
              f"(wall time on the cores the ranks occupy; the coupled runs' wall time "
              f"{sum(sm['wall_s'] for sm in summaries.values()) / 3600:.2f} h)"]
    if sweep.get("reference"):
        lines += [""] + compare(sweep, runs, summaries, failed)
    (out / "table.md").write_text("\n".join(lines) + "\n")
    sets = sweep.get("figures") or {"all": [s["name"] for s in runs]}
    by_name = {s["name"]: s for s in runs}
    lam = {"lam": "lambda"}   # the name jkrflow.plot knows the group by
    for set_name, members in sets.items():
        names = set_members(members)
        style = members.get("style") if isinstance(members, dict) else None
        have = [SummaryRun(summaries[n]) for n in names if n in summaries]
        if have:
            # The legend: the sweep's label if it varies within the set, else the first group that
            # does (other than a paired set's style), else the run names.
            inside = [k for k in varied([by_name[n] for n in names]) if k != style]
            label = sweep.get("label") if sweep.get("label") in inside else (inside[0] if inside else None)
            plot.write_figures(have, out / "figures" / set_name, label_key=lam.get(label, label),
                               times=[t for t in times if t <= min(r.t_plus()[-1] for r in have) * (1 + 1e-9)],
                               style_key=lam.get(style, style))
    if sweep.get("findings"):
        from jkrflow import findings
        try:
            findings.write(sweep, base or pathlib.Path("."), out, runs)
        except (findings.FindingsError, KeyError, ValueError, TypeError, ArithmeticError) as err:
            # the runs and the rest of the report stand
            print(f"jkrflow.sweep: findings.md not written: {err}", file=sys.stderr, flush=True)
    return len(summaries)


def compare(sweep, runs, summaries, failed):
    """The error-against-cost table of a sweep with a "reference" run and "seeds" (realisations of
    it, the reference among them): each run's headline numbers at the last time against the
    realisations' mean, whether the difference exceeds what one more realisation would show (the
    95 % prediction interval t(0.975, n-1) s sqrt(1 + 1/n), s their sample standard deviation), and
    the cost against the reference."""
    from scipy import stats as sps
    ref = summaries.get(sweep["reference"])
    if not ref or not ref["headline"]:
        return [f"(the reference run {sweep['reference']} has not finished: no comparison yet)"]
    t = ref["headline"][-1]["t_plus"]
    keys = ("fraction_in_agglomerates", "mean_size", "fraction_deposited")
    names = [n for n in sweep.get("seeds", []) if n in summaries and summaries[n]["headline"]]
    seeds = [summaries[n]["headline"][-1] for n in names]
    n = len(seeds)
    mean = {k: float(np.mean([h[k] for h in seeds])) for k in keys} if seeds else {k: ref["headline"][-1][k] for k in keys}
    sd = {k: float(np.std([h[k] for h in seeds], ddof=1)) if n > 1 else None for k in keys}
    lim = {k: float(sps.t.ppf(0.975, n - 1)) * sd[k] * (1 + 1 / n) ** 0.5 if n > 1 else None for k in keys}

    def cells(values):
        return " | ".join(("" if values[k] is None else f"{values[k]:.3g}") + " | " for k in keys)
    lines = [f"## Against the realisations of the reference ({sweep['reference']}) at t+ = {t:.3g}", "",
             f"Scatter: {n} realisations (" + ", ".join(names) + "): their mean, their standard deviation s, "
             "and the limit t(0.975, n-1) s sqrt(1 + 1/n) of one more realisation's difference from their mean "
             "(a 95 % prediction interval); Δ is a run's difference from the mean, '*' marks one beyond the limit.",
             "", "| run | in agglomerates | Δ | mean size | Δ | deposited | Δ | wall per t+ (s) | cost vs reference |",
             "|---|---|---|---|---|---|---|---|---|",
             "| realisations' mean | " + " | ".join(f"{mean[k]:.4g} | " for k in keys) + " | |",
             "| s | | " + cells(sd) + " | |", "| limit | | " + cells(lim) + " | |"]
    for s in runs:
        sm = summaries.get(s["name"])
        if s["name"] in failed:
            lines.append(f"| {s['name']} | failed: {failed[s['name']]} | | | | | | | |")
            continue
        if not sm or not sm["headline"] or abs(sm["headline"][-1]["t_plus"] - t) > 1e-6 * t:
            continue
        h = sm["headline"][-1]
        row = []
        for k in keys:
            d = h[k] - mean[k]
            mark = "*" if lim[k] is not None and abs(d) > lim[k] else ""
            row.append(f"{h[k]:.4g} | {d:+.3g}{mark}")
        lines.append(f"| {s['name']} | " + " | ".join(row) +
                     f" | {sm['wall_s_per_tplus']:.1f} | {sm['wall_s_per_tplus'] / ref['wall_s_per_tplus']:.2f} |")
    return lines


def cost_model(summaries):
    """Seconds per CFD cell-step and per DEM particle-step, the medians over the finished runs (the
    CFD part is the time LAMMPS waited for the solver), or None before any run has finished."""
    cfd, dem = [], []
    for sm in summaries:
        if "failed" in sm or sm.get("cfd_wait_s") is None or sm.get("cost_tplus", 1.0) <= 0:
            continue
        st = sm["settings"]
        steps = sm.get("cost_tplus", st["tplus"]) * st["cfd_per_tplus"]   # the last segment's (a continued run)
        wall = sm.get("cost_wall_s", sm["wall_s"])
        cfd.append(sm["cfd_wait_s"] / (sm["cells"] * steps))
        dem.append(max(wall - sm["cfd_wait_s"], 0.0) / (sm["n_p"] * steps * st["dem_per_cfd"]))
    return (float(np.median(cfd)), float(np.median(dem))) if cfd else None


def predict(model, s, out):
    """The wall seconds a run is expected to take (its spin-up included if not yet done), or None."""
    if model is None:
        return None
    cells = mesh_of(s).cells
    p = pipe.case.physical(pipe.case.Groups(**s["groups"]), cfd_per_tplus=s["cfd_per_tplus"], dem_per_cfd=s["dem_per_cfd"])
    steps = s["tplus"] * s["cfd_per_tplus"]
    t = model[0] * cells * steps + model[1] * p["n_p"] * steps * s["dem_per_cfd"]
    if not (out / "spinups" / flow_key(s) / "done").exists():
        t += model[0] * cells * s["spinup"] * pipe.case.CFD_PER_D_OVER_U
    return t


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m jkrflow.sweep", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 2)[2])
    ap.add_argument("sweep", type=pathlib.Path, help="the sweep's JSON file")
    ap.add_argument("-o", "--out", type=pathlib.Path, required=True, help="the sweep's folder")
    ap.add_argument("--only", nargs="+", help="these runs only")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--dry-run", action="store_true", help="list the runs and stop")
    g.add_argument("--report", action="store_true", help="the CSV, table and figures from the summaries alone")
    a = ap.parse_args(argv)
    try:
        sweep = json.loads(a.sweep.read_text())
        runs = expand(sweep)
        if a.only:
            unknown = set(a.only) - {s["name"] for s in runs}
            if unknown:
                raise SweepError(f"--only: no runs named {sorted(unknown)}")
        todo = [s for s in runs if not a.only or s["name"] in a.only]
        out = a.out
        (out / "summaries").mkdir(parents=True, exist_ok=True)
        times = times_of(sweep)
        done = {}
        for s in runs:
            f = out / "summaries" / f"{s['name']}.json"
            if f.exists():
                sm = json.loads(f.read_text())
                diff = differences(sm, s)
                if diff:
                    raise SweepError(f"run {s['name']}: its summary {f} was made with other settings ({', '.join(diff)}): "
                                     "delete it to rerun, or restore the entry")
                done[s["name"]] = sm
        if a.report:
            report(out, sweep, runs, base=a.sweep.parent)
            return 0
        pending = [s for s in todo if s["name"] not in done]
        model = cost_model(done.values())
        if a.dry_run:
            for s in todo:
                g_ = pipe.case.Groups(**s["groups"])
                p = pipe.case.physical(g_, cfd_per_tplus=s["cfd_per_tplus"], dem_per_cfd=s["dem_per_cfd"])
                state = "done" if s["name"] in done else "to run"
                t = predict(model, s, out)
                cost = "" if state == "done" else (f", about {t / 60:.0f} min" if t else ", cost unknown")
                print(f"{s['name']:24s} {state:7s} St_e {g_.St_e:<6g} Ad {g_.Ad:<8g} lambda {g_.lam:<7g} n_p {p['n_p']:6d} "
                      f"{mesh_of(s).cells} cells, t+ {s['tplus']:g}{cost}, spin-up {flow_key(s)}")
            if pending and model:
                print(f"to run: about {sum(predict(model, s, out) for s in pending) / 3600:.1f} h (the finished runs' "
                      "seconds per CFD cell-step and per DEM particle-step, scaled to each run)")
            return 0
        print(f"jkrflow sweep {a.sweep}: {len(todo)} runs, {len(todo) - len(pending)} already done, {len(pending)} to run",
              flush=True)
        t_sweep = time.time()
        stop = out / "STOP"
        stop.unlink(missing_ok=True)
        for n, s in enumerate(pending, start=1):
            if stop.exists():
                stop.unlink()
                print(f"jkrflow sweep: stopped before run {n}/{len(pending)} ({stop} was created)", flush=True)
                break
            def log(text, n=n, s=s):
                print(f"[{time.time() - t_sweep:7.0f} s] run {n}/{len(pending)} {s['name']}: {text}", flush=True)

            def left_after(s_now):
                rest = pending[pending.index(s_now) + 1:]
                return None if model is None else sum(predict(model, r, out) for r in rest)

            run, p, begin = prepare(out, s, log, float(sweep.get("restart_plus", RESTART_PLUS)))
            tp0 = begin.step * p["dt_dem"] * p["U"] / p["D"]
            log(f"{p['n_p']} particles, {mesh_of(s).cells} cells, t+ = {s['tplus']:g} on {s['dem']} DEM + {s['cfd']} CFD ranks"
                + (f", continued from {begin.restart.name} (t+ = {tp0:.4g})" if begin.restart else ""))

            def progress(tp, elapsed, frac, size, s=s, log=log, tp0=tp0):
                if tp <= tp0:
                    log(f"t+ = {tp:7.3f}/{s['tplus']:g}")
                    return
                mine = elapsed * (s["tplus"] - tp) / (tp - tp0)
                rest = left_after(s)
                if rest is None:   # before any run has finished: at this run's pace
                    rest = sum(elapsed / (tp - tp0) * r["tplus"] for r in pending[pending.index(s) + 1:])
                log(f"t+ = {tp:7.3f}/{s['tplus']:g}  in agglomerates {frac:.4f}  mean size {size:.2f}  "
                    f"run left {mine / 60:5.1f} min  sweep left {(mine + rest) / 3600:5.2f} h")

            try:
                if begin.finished:   # the sweep stopped after the run's end, before its summary
                    log("its run had reached its end: summarised from its folder")
                    wall = begin.state["segments"][-1]["wall_s"]
                else:
                    wall = run_coupled(run, s, p, log, progress, begin)
                sm = summarise(run, s, p, wall, times, begin.state["segments"])
            except RunFailed as err:
                sm = {"name": s["name"], "settings": settings_of(s), "failed": str(err),
                      "code": code_version(), "finished": datetime.datetime.now().isoformat(timespec="seconds")}
                log(f"{err}: recorded in its summary (delete it to retry), the sweep goes on")
            _write_json(out / "summaries" / f"{s['name']}.json", sm)
            if "failed" not in sm:   # (a failed run keeps it: a retry continues from its last restart file)
                (run / "resume.json").unlink(missing_ok=True)   # deleting the summary reruns it from the start
            done[s["name"]] = sm
            model = cost_model(done.values())
            if "failed" not in sm:
                log(f"done in {sm['wall_s']:.0f} s ({sm['cpu_s'] / 3600:.2f} core-hours)")
            report(out, sweep, runs, log=lambda t: None, base=a.sweep.parent)
        n = report(out, sweep, runs, base=a.sweep.parent)
        print(f"jkrflow sweep: {n} of {len(runs)} runs finished; {out / 'headline.csv'}, {out / 'table.md'}, "
              f"{out / 'figures'}", flush=True)
        return 0
    except SweepError as err:
        print(f"jkrflow.sweep: {err}", file=sys.stderr)
        return 2
    except (FileNotFoundError, json.JSONDecodeError) as err:
        print(f"jkrflow.sweep: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
