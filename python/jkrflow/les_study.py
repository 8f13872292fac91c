"""LES fidelity study of the single-phase pipe: a matrix of cases over mesh, convection scheme,
SGS model and time step, each run from the initial field through a spin-up and an averaging
window, with one table of accuracy against cost and the profiles overlaid.

    /usr/bin/python3 -m jkrflow.les_study MATRIX.json -o OUT [--dry-run]

MATRIX.json: {"defaults": {...}, "cases": [{"name": ..., ...}, ...]}; a case's keys override the
defaults: cells [N_theta, N_r, N_x], expansion (radial grading), length (L/D), scheme (LUST,
linear, limitedLinear: a TVD-bounded central scheme), sgs (WALE, none), steps_per_tplus (CFD steps
per D/U: 160 is the paper's time step), spinup and average (t+), Re, ncfd (CFD ranks).

Each case runs in OUT/runs/NAME and leaves OUT/summaries/NAME.json: its settings, the flow
statistics of jkrflow.pipe_stats (Re_tau from the wall shear stress with its batch-mean error,
U+ against Reichardt's profile, U_c/U_b, the peak u_x,rms+ and where it lies), the largest
Courant number, the wall time per t+ and the peak memory of the solver. A case whose summary
exists is skipped (resume after a stop: the summaries are small, commit them; the run folders
are not). Then OUT/table.md, OUT/table.csv and OUT/profiles.png are written from every summary.
"""
import argparse
import csv
import json
import os
import pathlib
import re
import subprocess
import sys
import time

from jkrflow import foam, pipe_case, pipe_flow, pipe_mesh

DEFAULTS = {"cells": [48, 12, 42], "expansion": 1.2, "length": 2.0, "scheme": "LUST", "sgs": "WALE",
            "steps_per_tplus": 160, "spinup": 20.0, "average": 30.0, "Re": 1.0e4, "ncfd": 1}
SCHEMES = {"LUST": "Gauss LUST grad(U)", "linear": "Gauss linear", "limitedLinear": "Gauss limitedLinearV 1"}
SGS = ("WALE", "none")


def settings(matrix):
    """The cases of a matrix with the defaults filled in, checked; a list of dicts."""
    defaults = dict(DEFAULTS, **matrix.get("defaults", {}))
    cases, names = [], set()
    for k, c in enumerate(matrix.get("cases", [])):
        s = dict(defaults, **c)
        unknown = set(s) - set(DEFAULTS) - {"name"}
        if unknown:
            raise ValueError(f"case {k}: unknown keys {sorted(unknown)} (known: {sorted(DEFAULTS)})")
        if "name" not in s or not re.fullmatch(r"[A-Za-z0-9_.+-]+", s["name"]):
            raise ValueError(f"case {k}: a 'name' of letters, digits and _.+- is required")
        if s["name"] in names:
            raise ValueError(f"case {k}: the name '{s['name']}' is used twice")
        names.add(s["name"])
        if s["scheme"] not in SCHEMES:
            raise ValueError(f"case {s['name']}: scheme '{s['scheme']}' is not one of {sorted(SCHEMES)}")
        if s["sgs"] not in SGS:
            raise ValueError(f"case {s['name']}: sgs '{s['sgs']}' is not one of {SGS}")
        if not (s["steps_per_tplus"] > 0 and s["average"] > 0 and s["spinup"] >= 0):
            raise ValueError(f"case {s['name']}: steps_per_tplus and average must be > 0, spinup >= 0")
        pipe_mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])   # checks the mesh
        cases.append(s)
    if not cases:
        raise ValueError("the matrix has no cases")
    return cases


def write_case(folder, s):
    """The pipe case of one study case: pipe_case's files with the case's scheme, SGS model and
    time step (the particles are not used)."""
    g = pipe_case.Groups(Re=s["Re"], phi=1e-5, length_over_d=s["length"])
    mesh = pipe_mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])
    p, _ = pipe_case.write_case(folder, g, mesh, ncfd=s["ncfd"], spinup_plus=s["spinup"], average_plus=s["average"])
    cfd = folder / "cfd"
    dt = p["D"] / (p["U"] * s["steps_per_tplus"])
    control = cfd / "system" / "controlDict"
    control.write_text(re.sub(r"^deltaT\s+[^;]+;", f"deltaT          {dt!r};", control.read_text(), flags=re.M))
    schemes = cfd / "system" / "fvSchemes"
    schemes.write_text(schemes.read_text().replace("Gauss LUST grad(U)", SCHEMES[s["scheme"]]))
    if s["sgs"] == "none":
        (cfd / "constant" / "turbulenceProperties").write_text(
            pipe_case.foam_header("dictionary", "turbulenceProperties") + "simulationType  laminar;\n")
    return p


def run_solver(cfd, ncfd, log):
    """Run lesDemFoam on the case (decomposed when ncfd > 1); returns (wall seconds, peak resident
    memory of the solver processes in MiB, the largest Courant number in the log)."""
    env = dict(foam.environment(), MALLOC_MMAP_MAX_="0", MALLOC_TRIM_THRESHOLD_="17179869184")
    cmd = [foam.solver_executable(), "-case", str(cfd)]
    if ncfd > 1:
        foam.run("decomposePar", cfd, ["-force"], log=cfd / "log.decomposePar")
        cmd = ["mpiexec", "-n", str(ncfd), "--oversubscribe"] + cmd + ["-parallel"]
    t0 = time.time()
    with open(log, "w") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=env)
        # wait4: this child's own resource use, its peak memory included (with mpiexec: the
        # largest of the ranks it waited for)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.time() - t0
    peak = usage.ru_maxrss / 1024
    text = pathlib.Path(log).read_text(errors="replace")
    if proc.returncode != 0:
        raise RuntimeError(f"lesDemFoam failed ({proc.returncode}) in {cfd}:\n{text[-2000:]}")
    courant = [float(m) for m in re.findall(r"^Courant Number mean: \S+ max: (\S+)", text, re.M)]
    return seconds, peak, max(courant) if courant else float("nan")


def run_case(out, s, log=print):
    """Run one case and write its summary; returns the summary."""
    folder = out / "runs" / s["name"]
    if folder.exists():
        import shutil
        shutil.rmtree(folder)   # an unfinished run: start it over
    p = write_case(folder, s)
    pipe_flow.write_initial_field(folder)
    seconds, mib, courant = run_solver(folder / "cfd", s["ncfd"], folder / "cfd" / "log.spinup")
    if s["ncfd"] > 1:
        foam.run("reconstructPar", folder / "cfd", ["-latestTime"], log=folder / "cfd" / "log.reconstructPar")
    proc = subprocess.run([sys.executable, "-m", "jkrflow.pipe_stats", str(folder)], capture_output=True, text=True,
                          env=dict(os.environ))
    if proc.returncode != 0:
        raise RuntimeError(f"pipe_stats failed on {folder}:\n{proc.stdout}{proc.stderr}")
    stats = json.loads((folder / "flow_stats.json").read_text())
    keep = ("re_tau", "re_tau_stderr", "re_tau_blasius", "u_tau_source", "window_t_plus", "wall_samples",
            "profile_max_rel_error", "profile_mean_rel_error", "log_law_max_rel_error", "sublayer_max_rel_error",
            "U_centre_over_U_bulk", "u_rms_plus_peak", "u_rms_plus_peak_y_plus", "y_plus", "U_plus", "u_rms_plus")
    mesh = pipe_mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])
    summary = {"settings": s, "cells": mesh.cells, "resolution_at_blasius": mesh.resolution(p["D"], stats["re_tau_blasius"]),
               "courant_max": courant, "wall_seconds": seconds,
               "seconds_per_tplus": seconds / (s["spinup"] + s["average"]), "memory_mib": mib,
               "command": f"python3 -m jkrflow.les_study MATRIX -o {out} (case {s['name']})",
               "stats": {k: stats.get(k) for k in keep}}
    dest = out / "summaries" / f"{s['name']}.json"
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_suffix(".tmp")
    tmp.write_text(json.dumps(summary, indent=1) + "\n")
    tmp.replace(dest)   # whole or not at all: a summary means a finished case
    return summary


COLUMNS = [("case", lambda s: s["settings"]["name"]),
           ("cells", lambda s: s["cells"]),
           ("N_theta N_r N_x", lambda s: " ".join(map(str, s["settings"]["cells"]))),
           ("L/D", lambda s: s["settings"]["length"]),
           ("scheme", lambda s: s["settings"]["scheme"]),
           ("SGS", lambda s: s["settings"]["sgs"]),
           ("Co max", lambda s: _f(s["courant_max"], ".2f")),
           ("Re_tau", lambda s: f"{_f(s['stats']['re_tau'], '.0f')} ± {_f(s['stats']['re_tau_stderr'], '.0f')}"),
           ("vs Blasius", lambda s: _f(100 * (s["stats"]["re_tau"] / s["stats"]["re_tau_blasius"] - 1), "+.1f") + " %"),
           ("U+ max err", lambda s: _f(100 * _n(s["stats"]["profile_max_rel_error"]), ".1f") + " %"),
           ("U+ mean err", lambda s: _f(100 * _n(s["stats"]["profile_mean_rel_error"]), ".1f") + " %"),
           ("U_c/U_b", lambda s: _f(s["stats"]["U_centre_over_U_bulk"], ".3f")),
           ("u_rms+ peak (y+)", lambda s: f"{_f(s['stats']['u_rms_plus_peak'], '.2f')} ({_f(s['stats']['u_rms_plus_peak_y_plus'], '.0f')})"),
           ("s per t+", lambda s: _f(s["seconds_per_tplus"], ".1f")),
           ("MiB", lambda s: _f(s["memory_mib"], ".0f"))]


def _n(x):
    return float("nan") if x is None else x


def _f(x, fmt):
    x = _n(x)
    return "n/a" if x != x else format(x, fmt)


def write_table(out, summaries):
    """table.md and table.csv, one row per finished case, in the matrix's order."""
    rows = [[str(f(s)) for _, f in COLUMNS] for s in summaries]
    head = [c for c, _ in COLUMNS]
    md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(r) + " |" for r in rows]
    (out / "table.md").write_text("\n".join(md) + "\n\nU+ errors against Reichardt's profile over 5 < y+ < 0.8 Re_tau; "
                                  "Re_tau from the wall shear stress ± its batch-mean error.\n")
    with open(out / "table.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)


def write_figure(out, summaries):
    """profiles.png: U+ (and u_x,rms+ where measured) of every case against Reichardt's profile."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from jkrflow import pipe_stats
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    for s in summaries:
        y = np.asarray(s["stats"]["y_plus"] or [])
        if len(y):
            a.semilogx(y, s["stats"]["U_plus"], "-", label=s["settings"]["name"])
        if s["stats"].get("u_rms_plus"):
            b.semilogx(y, s["stats"]["u_rms_plus"], "-", label=s["settings"]["name"])
    yl = np.geomspace(1, 1000, 200)
    a.semilogx(yl, pipe_stats.reichardt(yl), "k:", label="Reichardt (1951)")
    a.set_xlabel("$y^+$")
    a.set_ylabel("$U^+$")
    b.set_xlabel("$y^+$")
    b.set_ylabel("$u_{x,rms}^+$")
    a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "profiles.png", dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.les_study", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("matrix", help="the matrix (JSON)")
    ap.add_argument("-o", "--out", required=True, help="output folder (runs/, summaries/, table, figure)")
    ap.add_argument("--dry-run", action="store_true", help="list the cases and which are done, run nothing")
    a = ap.parse_args(argv)
    out = pathlib.Path(a.out)
    try:
        cases = settings(json.loads(pathlib.Path(a.matrix).read_text()))
    except (OSError, ValueError) as err:
        raise SystemExit(f"jkrflow.les_study: {a.matrix}: {err}")
    done = {s["name"] for s in cases if (out / "summaries" / f"{s['name']}.json").exists()}
    todo = [s for s in cases if s["name"] not in done]
    print(f"les_study: {len(cases)} cases, {len(done)} done (skipped), {len(todo)} to run", flush=True)
    if a.dry_run:
        for s in cases:
            print(f"  {'done' if s['name'] in done else 'todo'}  {s['name']}: {s}")
        return
    t0 = time.time()
    for k, s in enumerate(todo, 1):
        print(f"[{time.time() - t0:7.0f} s] case {k}/{len(todo)}: {s['name']} ({s['cells']}, {s['scheme']}, {s['sgs']}, "
              f"{s['steps_per_tplus']} steps per t+, {s['spinup']} + {s['average']} t+)", flush=True)
        try:
            summary = run_case(out, s)
        except (RuntimeError, FileNotFoundError) as err:
            raise SystemExit(f"jkrflow.les_study: case {s['name']} failed: {err}")
        st = summary["stats"]
        print(f"          Re_tau {_f(st['re_tau'], '.1f')}, U+ max error {_f(100 * _n(st['profile_max_rel_error']), '.1f')} %, "
              f"{summary['seconds_per_tplus']:.1f} s per t+, {summary['memory_mib']:.0f} MiB", flush=True)
    summaries = [json.loads((out / "summaries" / f"{s['name']}.json").read_text()) for s in cases]
    write_table(out, summaries)
    write_figure(out, summaries)
    print(f"les_study: {out / 'table.md'}, {out / 'table.csv'}, {out / 'profiles.png'}")


if __name__ == "__main__":
    main()
