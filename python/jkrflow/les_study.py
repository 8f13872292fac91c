"""LES fidelity study of the single-phase pipe: a matrix of cases over mesh, convection scheme,
SGS model and time step, each run from the initial field through a spin-up and an averaging
window, with one table of accuracy against cost and the profiles overlaid.

    /usr/bin/python3 -m jkrflow.les_study MATRIX.json -o OUT [--only NAME ...] [--dry-run | --report | --restat] [--readme FILE]

MATRIX.json: {"defaults": {...}, "cases": [{"name": ..., ...}, ...]}; a case's keys override the
defaults: cells [N_theta, N_r, N_x], expansion (radial grading), length (L/D), scheme (LUST,
linear, limitedLinear: a TVD-bounded central scheme), sgs (WALE, none), steps_per_tplus (CFD steps
per D/U: 160 is the paper's time step), spinup and average (t+), Re, ncfd (CFD ranks), solvers
(pipe.case.SOLVERS: "study", the default here, which every summary before the key ran, "fast",
pipe.case's default, or "fast_pfinal0.05"), series ("mesh" marks the cases of one refinement path: the table fits and
extrapolates the error over them).

Each case runs in OUT/runs/NAME and leaves OUT/summaries/NAME.json: its settings, the flow
statistics of jkrflow.pipe.stats (Re_tau from the wall shear stress with its correlated error,
the U+ and u_x,rms+ profiles, U_c/U_b), the largest Courant number, the wall time per t+ and the
peak memory of the solver and the decomposition (several ranks: the cross-section cut,
pipe.case.decompose). A case whose summary exists is skipped (resume after a stop: the
summaries are small, commit them; the run folders are not), except a case on several ranks whose
summary records no decomposition: it was cut across the pipe's axis, which OpenFOAM v1912 does not
solve as the serial case, and is rerun. --only runs only the cases named (its summary replaced only
when it is such a stale one); a summary whose settings differ from
its matrix entry (an edited case) stops the study with the keys that differ. A case whose solver stops with an error (an unstable setting) leaves a summary that
says so, and the study goes on; delete that summary to retry it. Then OUT/table.md, OUT/table.csv,
OUT/profiles.png and, for a mesh series, OUT/trend.png are written from every summary, with the
errors against the pipe DNS (jkrflow.pipe.dns) at the case's Re_b recomputed from the stored
profiles; --report writes them from the finished cases alone.
"""
import argparse
import csv
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import time

from jkrflow import foam, lammps, pipe

DEFAULTS = {"cells": [48, 12, 42], "expansion": 1.2, "length": 2.0, "scheme": "LUST", "sgs": "WALE",
            "steps_per_tplus": 160, "spinup": 20.0, "average": 30.0, "Re": 1.0e4, "ncfd": 1, "series": "",
            "solvers": "study"}   # pipe.case.SOLVERS: the summaries before the key existed ran "study"
SCHEMES = {"LUST": "Gauss LUST grad(U)", "linear": "Gauss linear", "limitedLinear": "Gauss limitedLinearV 1"}
SGS = ("WALE", "none")
SERIES = ("", "mesh")
# What the cases of one mesh series share (the trend is over the mesh alone)
SERIES_SAME = ("scheme", "sgs", "steps_per_tplus", "spinup", "average", "length", "Re", "solvers")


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
        for key in ("steps_per_tplus", "average", "spinup", "expansion", "length", "Re"):
            if isinstance(s[key], bool) or not isinstance(s[key], (int, float)):
                raise ValueError(f"case {s['name']}: {key} must be a number (got {s[key]!r})")
        if isinstance(s["ncfd"], bool) or not isinstance(s["ncfd"], int) or s["ncfd"] < 1:
            raise ValueError(f"case {s['name']}: ncfd (CFD ranks) must be an integer >= 1 (got {s['ncfd']!r})")
        if (not isinstance(s["cells"], list) or len(s["cells"]) != 3
                or not all(isinstance(c, int) and not isinstance(c, bool) for c in s["cells"])):
            raise ValueError(f"case {s['name']}: cells must be [N_theta, N_r, N_x], three integers (got {s['cells']!r})")
        if s["series"] not in SERIES:
            raise ValueError(f"case {s['name']}: series '{s['series']}' is not one of {SERIES}")
        if s["scheme"] not in SCHEMES:
            raise ValueError(f"case {s['name']}: scheme '{s['scheme']}' is not one of {sorted(SCHEMES)}")
        if s["sgs"] not in SGS:
            raise ValueError(f"case {s['name']}: sgs '{s['sgs']}' is not one of {SGS}")
        if s["solvers"] not in pipe.case.SOLVERS:
            raise ValueError(f"case {s['name']}: solvers '{s['solvers']}' is not one of {sorted(pipe.case.SOLVERS)}")
        if not (s["steps_per_tplus"] > 0 and s["average"] > 0 and s["spinup"] >= 0):
            raise ValueError(f"case {s['name']}: steps_per_tplus and average must be > 0, spinup >= 0")
        pipe.mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])   # checks the mesh
        cases.append(s)
    if not cases:
        raise ValueError("the matrix has no cases")
    series = [c for c in cases if c["series"] == "mesh"]
    for c in series[1:]:
        differ = [k for k in SERIES_SAME if c[k] != series[0][k]]
        if differ:
            raise ValueError(f"case {c['name']}: a mesh-series case differs from {series[0]['name']} in {differ} "
                             "(a series varies the mesh only)")
    return cases


def settings_differ(summary, s):
    """The keys in which a finished case's summary differs from its matrix entry (the series
    excepted: it only says how the case is read); empty when the summary is the entry's."""
    old = summary.get("settings", {})
    return sorted(k for k in s if k != "series" and old.get(k, DEFAULTS.get(k)) != s[k])


def write_case(folder, s):
    """The pipe case of one study case: pipe.case's files with the case's scheme, SGS model and
    time step (the particles are not used)."""
    g = pipe.case.Groups(Re=s["Re"], phi=1e-5, length_over_d=s["length"])
    mesh = pipe.mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])
    p, _ = pipe.case.write_case(folder, g, mesh, ncfd=s["ncfd"], spinup_plus=s["spinup"], average_plus=s["average"],
                                solvers=s["solvers"])
    cfd = folder / "cfd"
    dt = p["D"] / (p["U"] * s["steps_per_tplus"])
    control = cfd / "system" / "controlDict"
    text, n = re.subn(r"^deltaT\s+[^;]+;", f"deltaT          {dt!r};", control.read_text(), flags=re.M)
    if n != 1:
        raise RuntimeError(f"{control}: no single deltaT entry to set (pipe.case's controlDict changed?)")
    control.write_text(text)
    schemes = cfd / "system" / "fvSchemes"
    text = schemes.read_text()
    if not re.search(r"^\s*div\(phi,U\)\s+" + re.escape(SCHEMES["LUST"]), text, re.M):   # and div(alphaPhi,U)
        raise RuntimeError(f"{schemes}: no 'div(phi,U) {SCHEMES['LUST']}' to replace (pipe.case's fvSchemes changed?)")
    schemes.write_text(text.replace(SCHEMES["LUST"], SCHEMES[s["scheme"]]))
    params = folder / "params.json"   # the run folder's record says the time step it ran
    record = json.loads(params.read_text())
    record["physical"]["dt_cfd"] = dt
    params.write_text(json.dumps(record, indent=1) + "\n")
    if s["sgs"] == "none":
        (cfd / "constant" / "turbulenceProperties").write_text(
            pipe.case.foam_header("dictionary", "turbulenceProperties") + "simulationType  laminar;\n")
    return p


class SolverFailed(RuntimeError):
    """The solver stopped with an error after it had completed a time step: a result of the case's
    setting (an unstable time step, a diverging scheme), recorded in its summary rather than ending
    the study. A solver that never completes a step (MPI, the environment, a dictionary) or is
    killed by a signal ends the study."""


def run_solver(cfd, ncfd, log):
    """Run lesDemFoam on the case (decomposed when ncfd > 1); returns (wall seconds, peak resident
    memory of the solver processes in MiB, the largest Courant number in the log)."""
    env = dict(foam.environment(), **lammps.MPI_ENV, MALLOC_MMAP_MAX_="0", MALLOC_TRIM_THRESHOLD_="17179869184")
    cmd = [foam.solver_executable(), "-case", str(cfd)]
    if ncfd > 1:
        pipe.case.decompose(cfd, ncfd)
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
    # a signal from outside (the OOM killer, a stop, ^C) ends the study; a floating-point
    # exception or a segmentation fault (OpenFOAM re-raises SIGFPE) is the solver's own failure
    killed = proc.returncode in (-9, -15, -2, 137, 143, 130)
    if proc.returncode != 0 and (killed or not re.search(r"^ExecutionTime = ", text, re.M)):
        # it never finished a step (the set-up: MPI, the environment, a dictionary), or was killed
        raise RuntimeError(f"lesDemFoam did not run ({proc.returncode}) in {cfd}:\n{text[-2000:]}")
    if proc.returncode != 0:
        raise SolverFailed(f"lesDemFoam failed ({proc.returncode}) in {cfd}:\n{text[-2000:]}")
    courant = [float(m) for m in re.findall(r"^Courant Number mean: \S+ max: (\S+)", text, re.M)]
    return seconds, peak, max(courant) if courant else float("nan")


def failure_reason(text):
    """The line that says why the solver stopped: OpenFOAM's FATAL ERROR with the line after it,
    a floating-point exception, or the last line that is not a per-step report or MPI's banner."""
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    for k in range(len(lines) - 1, -1, -1):
        if "FOAM FATAL" in lines[k]:
            return " ".join(lines[k:k + 2])
        if re.search(r"Floating point exception|sigFpe|\bnan\b", lines[k], re.I):
            return lines[k]
    skip = re.compile(r"continuity errors|^-+$|MPI_ABORT|errorcode|^Time = |^Courant|Solving for|^ExecutionTime")
    rest = [l for l in lines if not skip.search(l)]
    return rest[-1] if rest else "no output"


def axis_cut(summary):
    """Whether a finished case ran on several ranks cut across the pipe's axis (its summary, from
    before the cross-section decomposition, records none)."""
    return "failed" not in summary and summary.get("settings", {}).get("ncfd", 1) > 1 and "decomposition" not in summary


def run_case(out, s, log=print, matrix="MATRIX"):
    """Run one case and write its summary; returns the summary."""
    folder = out / "runs" / s["name"]
    if folder.exists():
        import shutil
        shutil.rmtree(folder)   # an unfinished run: start it over
    p = write_case(folder, s)
    pipe.flow.write_initial_field(folder)
    mesh = pipe.mesh.PipeMesh(*s["cells"], length_over_d=s["length"], expansion=s["expansion"])
    try:
        seconds, mib, courant = run_solver(folder / "cfd", s["ncfd"], folder / "cfd" / "log.spinup")
    except SolverFailed as err:
        why = failure_reason(str(err))
        summary = {"settings": s, "cells": mesh.cells,
                   "resolution_at_blasius": mesh.resolution(p["D"], pipe.case.blasius_re_tau(s["Re"])),
                   "failed": f"lesDemFoam stopped: {why[:200]} (log: {folder / 'cfd' / 'log.spinup'})",
                   "command": f"python3 -m jkrflow.les_study {matrix} -o {out} (case {s['name']})"}
        write_summary(out / "summaries" / f"{s['name']}.json", summary)
        return summary
    if s["ncfd"] > 1:
        foam.run("reconstructPar", folder / "cfd", ["-latestTime"], log=folder / "cfd" / "log.reconstructPar")
    stats = flow_stats(folder)
    summary = {"settings": s, "cells": mesh.cells, "resolution_at_blasius": mesh.resolution(p["D"], stats["re_tau_blasius"]),
               "courant_max": courant, "wall_seconds": seconds,
               "seconds_per_tplus": seconds / (s["spinup"] + s["average"]), "memory_mib": mib,
               "command": f"python3 -m jkrflow.les_study {matrix} -o {out} (case {s['name']})",
               "decomposition": list(pipe.case.split(s["ncfd"])), "stats": stats}
    write_summary(out / "summaries" / f"{s['name']}.json", summary)
    return summary


STATS_KEPT = ("re_tau", "re_tau_stderr", "re_tau_stderr_correlated", "wall_shear_n_eff", "wall_shear_tau_int_t_plus",
              "re_tau_halves", "re_tau_history_gradient", "re_tau_blasius", "u_tau_source", "window_t_plus",
              "wall_samples", "profile_max_rel_error", "profile_mean_rel_error", "log_law_max_rel_error",
              "sublayer_max_rel_error", "U_centre_over_U_bulk", "u_rms_plus_peak", "u_rms_plus_peak_y_plus",
              "y_plus", "U_plus", "u_rms_plus")


def flow_stats(folder):
    """jkrflow.pipe.stats on a finished run: the statistics a summary keeps."""
    proc = subprocess.run([sys.executable, "-m", "jkrflow.pipe.stats", str(folder)], capture_output=True, text=True,
                          env=dict(os.environ))
    if proc.returncode != 0:
        raise RuntimeError(f"pipe.stats failed on {folder}:\n{proc.stdout}{proc.stderr}")
    stats = json.loads((folder / "flow_stats.json").read_text())
    return {k: stats.get(k) for k in STATS_KEPT}


def write_summary(dest, summary):
    from jkrflow.pipe.stats import _json_safe
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_suffix(".tmp")
    tmp.write_text(json.dumps(_json_safe(summary), indent=1, allow_nan=False) + "\n")
    tmp.replace(dest)   # whole or not at all: a summary means a finished case


STUDY = pathlib.Path(__file__).resolve().parents[2] / "bench" / "les_study"   # this repository's study


def measured(mesh, Re, steps_per_tplus=DEFAULTS["steps_per_tplus"], study=STUDY):
    """The finished study case of this mesh (a jkrflow.pipe.mesh.PipeMesh) at Re with pipe.case's
    own settings (LUST, WALE, the time step), or None: what a case's mesh is known to be worth.
    Of several realisations the one with the longest window (spin-up + averaging), then the first
    by name; its "others" lists the other realisations' Re_tau."""
    found = []
    for f in sorted((pathlib.Path(study) / "summaries").glob("*.json")):
        try:
            s = json.loads(f.read_text())
            st = s["settings"]
            same = (list(st["cells"]) == [mesh.n_theta, mesh.n_r, mesh.n_x] and st["expansion"] == mesh.expansion
                    and st["length"] == mesh.length_over_d and st["Re"] == Re and st["scheme"] == "LUST"
                    and st["sgs"] == "WALE" and st["steps_per_tplus"] == steps_per_tplus)
        except (OSError, ValueError, KeyError):
            continue
        if same and "failed" not in s and s.get("stats"):
            found.append(s)
    if not found:
        return None
    best = max(found, key=lambda s: s["settings"]["spinup"] + s["settings"]["average"])   # first of equals
    return dict(best, others=[s["stats"]["re_tau"] for s in found if s is not best])


def fidelity_text(mesh, Re, steps_per_tplus=DEFAULTS["steps_per_tplus"], study=STUDY):
    """One line on the LES fidelity of `mesh` measured by the study, or that it is not measured."""
    s = measured(mesh, Re, steps_per_tplus, study)
    d = s and fidelity(s)
    if not d:
        return ("this mesh's LES fidelity is not measured (no case of it in bench/les_study: add one to "
                "bench/les_study/matrix.json and run jkrflow.les_study)")
    st = s["settings"]
    others = "".join(f", {r:.0f}" for r in s["others"] if r is not None)
    return (f"measured for this mesh (bench/les_study, case {st['name']}, {st['spinup']:g} + {st['average']:g} t+ "
            f"single phase): Re_tau = {s['stats']['re_tau']:.0f}"
            + (f" (other runs: {others[2:]})" if others else "")
            + f" ({_pct(d['re_tau_rel_error'], '+.0f')} against the "
            f"pipe DNS's {d['ref_re_tau']:.0f}), U+ within {_pct(d['U_plus_log_band_max_rel_error'], '.0f')} of it "
            "over 30 < y+ < 0.3 Re_tau")


# The issue's targets for the flow (against the DNS reference at the case's Re_b): Re_tau within
# 5 %, U+ within 5 % over the log band, the u_x,rms+ peak within 10 % and near y+ = 15.
TARGETS = {"re_tau": 0.05, "U_plus_log_band": 0.05, "u_rms_peak": 0.10, "u_rms_peak_y_plus": (10.0, 20.0)}


def targets_text():
    lo, hi = TARGETS["u_rms_peak_y_plus"]
    return (f"targets: Re_tau within {100 * TARGETS['re_tau']:g} %, U+ within {100 * TARGETS['U_plus_log_band']:g} % "
            f"over 30 < y+ < 0.3 Re_tau, the u_x,rms+ peak within {100 * TARGETS['u_rms_peak']:g} % at "
            f"{lo:g} <= y+ <= {hi:g}")


def fidelity(s):
    """A summary's flow against the pipe DNS at its Re_b (jkrflow.pipe.dns), from its stored
    profiles (so the table can be remade without rerunning a case); None outside the DNS range."""
    st = s.get("stats")
    if not st:
        return None   # a failed case
    try:
        ref = pipe.dns.at_bulk_reynolds(s["settings"]["Re"])
    except ValueError:
        return None
    if not st.get("y_plus") or st.get("re_tau") is None:
        return None
    return pipe.dns.fidelity(st["y_plus"], st["U_plus"], st["re_tau"], ref, st.get("u_rms_plus"),
                             st.get("U_centre_over_U_bulk"))


def meets_targets(d):
    """Which of the targets the case meets: a short text ('all', or the ones it misses)."""
    if d is None:
        return "n/a"
    miss = []
    if not abs(d["re_tau_rel_error"]) <= TARGETS["re_tau"]:
        miss.append("Re_tau")
    if not _n(d["U_plus_log_band_max_rel_error"]) <= TARGETS["U_plus_log_band"]:
        miss.append("U+")
    lo, hi = TARGETS["u_rms_peak_y_plus"]
    if "u_rms_plus_peak_rel_error" not in d or not (abs(d["u_rms_plus_peak_rel_error"]) <= TARGETS["u_rms_peak"]
                                                    and lo <= d["u_rms_plus_peak_y_plus"] <= hi):
        miss.append("u_rms peak")
    return "all" if not miss else "misses " + ", ".join(miss)


def _pct(x, fmt=".1f"):
    text = _f(None if x is None else 100 * x, fmt)
    return text if text == "n/a" else text + " %"


def _res(s, d=None):
    r = s["resolution_at_blasius"]
    return f"{r['dr_wall+']:.1f} {r['dtheta+']:.0f} {r['dx+']:.0f}"


COLUMNS = [("case", lambda s, d: s["settings"]["name"]),
           ("cells", lambda s, d: s["cells"]),
           ("N_theta N_r N_x", lambda s, d: " ".join(map(str, s["settings"]["cells"]))),
           ("L/D", lambda s, d: s["settings"]["length"]),
           ("dr_w+ RdTheta+ dx+", _res),
           ("scheme", lambda s, d: s["settings"]["scheme"]),
           ("SGS", lambda s, d: s["settings"]["sgs"]),
           ("steps per t+", lambda s, d: s["settings"]["steps_per_tplus"]),
           ("Co max", lambda s, d: _f(s["courant_max"], ".2f")),
           ("Re_tau", lambda s, d: f"{_f(s['stats']['re_tau'], '.0f')} ± {_f(re_tau_uncertainty(s), '.1f')}"),
           ("N_eff", lambda s, d: _f(s["stats"].get("wall_shear_n_eff"), ".1f")),
           ("halves", lambda s, d: " / ".join(_f(x, ".0f") for x in s["stats"].get("re_tau_halves") or [None, None])),
           ("vs DNS", lambda s, d: _pct(d and d["re_tau_rel_error"], "+.1f")),
           ("U+ max err, 30<y+<0.3Re_tau", lambda s, d: _pct(d and d["U_plus_log_band_max_rel_error"])),
           ("U+ max / mean err, 5<y+<0.8Re_tau", lambda s, d: _pct(d and d["U_plus_max_rel_error"]) + " / "
            + _pct(d and d["U_plus_mean_rel_error"])),
           ("U_c/U_b", lambda s, d: _f(s["stats"]["U_centre_over_U_bulk"], ".3f")),
           ("u_rms+ peak (y+)", lambda s, d: f"{_f(s['stats']['u_rms_plus_peak'], '.2f')} ({_f(s['stats']['u_rms_plus_peak_y_plus'], '.0f')})"),
           ("ranks", lambda s, d: s["settings"]["ncfd"]),
           ("s per t+", lambda s, d: _f(s["seconds_per_tplus"], ".1f")),
           ("core-s per t+", lambda s, d: _f(s["seconds_per_tplus"] * s["settings"]["ncfd"], ".1f")),
           ("MiB", lambda s, d: _f(s["memory_mib"], ".0f")),
           ("targets", lambda s, d: meets_targets(d))]


def re_tau_uncertainty(s):
    """What a case's Re_tau is good to: the larger of its error allowing for the wall shear's
    correlation time and half the difference of its window's halves (on records of a few
    correlation times the first is biased low); the batch-mean error where neither was measured."""
    st = s["stats"]
    h = st.get("re_tau_halves") or [None, None]
    cands = [st.get("re_tau_stderr_correlated"), None if None in h else abs(h[1] - h[0]) / 2]
    cands = [c for c in cands if c is not None and c == c]
    return max(cands) if cands else st.get("re_tau_stderr")


def _n(x):
    return float("nan") if x is None else x


def _f(x, fmt):
    x = _n(x)
    return "n/a" if x != x else format(x, fmt)


def reference_line(summaries):
    """The DNS reference's own values, under the table."""
    res = {s["settings"]["Re"] for s in summaries}
    lines = []
    for re_b in sorted(res):
        try:
            ref = pipe.dns.at_bulk_reynolds(re_b)
        except ValueError:
            lines.append(f"Re_b = {re_b:g}: outside the DNS range, no reference.")
            continue
        peak, y = ref.u_rms_peak()
        lines.append(f"Reference at Re_b = {re_b:g}: {ref.source}: Re_tau = {ref.re_tau:.0f}, U_c/U_b = "
                     f"{ref.U_centre_over_U_bulk():.3f}, peak u_x,rms+ = {peak:.2f} at y+ = {y:.1f}.")
    return " ".join(lines)


CO_TARGET = 0.5   # the Courant number an extrapolated mesh is given steps for


def trend(summaries):
    """The mesh series (the cases marked "series": "mesh" in the matrix: one refinement path at one
    scheme, SGS model, time step and window): the power laws |error| = a N^-q of Re_tau and of the
    log-band U+ error fitted over the cells N, the N at which each reaches its 5 % target, and the
    cost there. Cost model (an assumption, stated in the table): seconds per cell-step k fitted to
    the series, steps per t+ raised from the series' where needed to keep the Courant number at
    CO_TARGET with the smallest cells shrinking as N^(-1/3) from the finest mesh's measured
    Co max. No extrapolation where the exponent is below 0.1, the error changes sign along the
    series, or N would exceed 1e9. None with fewer than two meshes."""
    import numpy as np
    series = [s for s in summaries if s["settings"].get("series") == "mesh"]
    rows = sorted(((s["cells"], d, s) for s, d in ((s, fidelity(s)) for s in series) if d is not None),
                  key=lambda r: r[0])
    if len({r[0] for r in rows}) < 2:
        return None
    n = np.array([r[0] for r in rows], dtype=float)
    steps = np.array([r[2]["settings"]["steps_per_tplus"] for r in rows], dtype=float)
    core_s = np.array([r[2]["seconds_per_tplus"] * r[2]["settings"]["ncfd"] for r in rows])
    k = float(np.exp(np.mean(np.log(core_s / (n * steps)))))   # core-seconds per cell-step
    finest = rows[-1][2]
    out = {"cases": [r[2]["settings"]["name"] for r in rows], "cells": n.tolist(), "seconds_per_cell_step": k,
           "window": max(r[2]["settings"]["spinup"] + r[2]["settings"]["average"] for r in rows),
           "finest_courant": finest["courant_max"], "finest_steps": finest["settings"]["steps_per_tplus"], "fits": {}}
    for key, name in (("re_tau_rel_error", "Re_tau"), ("U_plus_log_band_max_rel_error", "U+ (log band)")):
        signed = np.array([_n(r[1][key]) for r in rows])
        e = np.abs(signed)
        ok = np.isfinite(e) & (e > 0)
        if ok.sum() < 2:
            continue
        q, log_a = np.polyfit(np.log(n[ok]), np.log(e[ok]), 1)
        resid = np.log(e[ok]) - (q * np.log(n[ok]) + log_a)
        fit = {"errors": signed.tolist(), "exponent": float(-q), "a": float(np.exp(log_a)), "points": int(ok.sum()),
               "log_residual_rms": float(np.sqrt(np.mean(resid ** 2)))}
        n5 = float((0.05 / np.exp(log_a)) ** (1 / q)) if q < 0 else math.inf
        if np.any(np.sign(signed[ok]) != np.sign(signed[ok][0])):
            fit["no_extrapolation"] = "the error changes sign along the series"
        elif -q < 0.1:
            fit["no_extrapolation"] = f"the error hardly falls with the cells (exponent {-q:.2f} < 0.1)"
        elif n5 > 1e9:
            fit["no_extrapolation"] = f"5 % would need N ~ {n5:.1g} cells, beyond 1e9"
        else:
            co = finest.get("courant_max")
            co = CO_TARGET if co is None or co != co else co   # no Courant number logged: assume the target
            steps5 = finest["settings"]["steps_per_tplus"] * max(1.0, co * (n5 / finest["cells"]) ** (1 / 3) / CO_TARGET)
            fit.update(cells_at_5_percent=n5, steps_per_tplus_at_5_percent=steps5,
                       seconds_per_tplus_at_5_percent=k * n5 * steps5)   # core-seconds
        out["fits"][name] = fit
    return out


def trend_text(t, hours_window):
    if t is None:
        return ""
    lines = [f"\nMesh trend over the series {', '.join(t['cases'])} (cells {', '.join(f'{c:.0f}' for c in t['cells'])}); "
             f"cost model: {1e6 * t['seconds_per_cell_step']:.2f} core-us per cell-step (fitted to the series), steps per t+ "
             f"raised to keep Co max at {CO_TARGET} from the finest mesh's {_f(t['finest_courant'], '.2f')} at "
             f"{t['finest_steps']} steps, with the smallest cells shrinking as N^(-1/3) (an assumption: a refinement "
             "mainly along x or theta raises the Courant number faster):"]
    for name, f in t["fits"].items():
        fit = (f"{name} error ~ {f['a']:.3g} N^-{f['exponent']:.2f} ({f['points']} points, rms log residual "
               f"{f['log_residual_rms']:.2f})")
        if "cells_at_5_percent" in f:
            h = f["seconds_per_tplus_at_5_percent"] * hours_window / 3600
            lines.append(f"- {fit}: 5 % at N ~ {f['cells_at_5_percent']:.2g} cells, {f['steps_per_tplus_at_5_percent']:.0f} "
                         f"steps and {f['seconds_per_tplus_at_5_percent']:.0f} core-s per t+ on this machine ({h:.1f} core-hours "
                         f"for {hours_window:g} t+ of spin-up and averaging).")
        else:
            lines.append(f"- {fit}: no extrapolation: {f['no_extrapolation']}.")
    return "\n".join(lines) + "\n"


SETTINGS_COLUMNS = ("case", "cells", "N_theta N_r N_x", "L/D", "dr_w+ RdTheta+ dx+", "scheme", "SGS", "steps per t+",
                    "ranks")


def _row(s, d, columns):
    """A table row; a failed case has its settings and 'failed' in every measured column."""
    if "failed" in s:
        return [str(f(s, d)) if c in SETTINGS_COLUMNS else "failed" for c, f in columns]
    return [str(f(s, d)) for _, f in columns]


def write_table(out, summaries):
    """table.md and table.csv, one row per finished case, in the matrix's order."""
    dns = [fidelity(s) for s in summaries]
    rows = [_row(s, d, COLUMNS) for s, d in zip(summaries, dns)]
    head = [c for c, _ in COLUMNS]
    md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(r) + " |" for r in rows]
    t = trend(summaries)
    window = t["window"] if t else 0.0
    failed = [f"{s['settings']['name']}: {s['failed']}" for s in summaries if "failed" in s]
    (out / "table.md").write_text(
        "\n".join(md) + "\n\nRe_tau from the wall shear stress ± the larger of its standard error allowing for the "
        "wall shear's correlation time and half the difference of the window's halves (N_eff: the independent samples "
        "in the window; on a record of a few correlation times the correlated error is biased low, so repeat a case "
        "to see the scatter between realisations); halves: Re_tau over the first and the second half of the window. "
        "U+ errors "
        "against the pipe DNS reference (jkrflow.pipe.dns) at the case's Re_b, in the case's own wall units; "
        "dr_w+ RdTheta+ dx+: the wall cells in wall units at the Blasius Re_tau; Co max: the largest Courant number "
        "of the run; ranks: CFD ranks; s per t+: wall seconds per D/U_b on this machine; core-s per t+: times the "
        "ranks; MiB: the solver's peak resident memory (of the largest rank); "
        + targets_text() + ". At a fixed bulk velocity U_b+ = Re_b/(2 Re_tau), so a low Re_tau lifts the whole U+ "
        "profile: the U+ errors largely restate the Re_tau error. u_x,rms+ is the resolved part (UPrime2Mean), "
        "the DNS's the whole.\n\n" + reference_line(summaries) + "\n" + trend_text(t, window)
        + ("".join(f"\nFailed: {f}" for f in failed) + "\n" if failed else ""))
    with open(out / "table.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)
    return t


SHORT = ["case", "cells", "N_theta N_r N_x", "L/D", "dr_w+ RdTheta+ dx+", "scheme", "SGS", "steps per t+", "Co max",
         "Re_tau", "N_eff", "halves", "vs DNS", "U+ max err, 30<y+<0.3Re_tau", "u_rms+ peak (y+)", "ranks", "s per t+",
         "core-s per t+", "MiB"]
SHORT_NAMES = {"N_theta N_r N_x": "N_θ N_r N_x", "dr_w+ RdTheta+ dx+": "Δr_w⁺ RΔθ⁺ Δx⁺", "steps per t+": "steps per t⁺",
               "Re_tau": "Re_τ", "vs DNS": "Re_τ vs DNS", "U+ max err, 30<y+<0.3Re_tau": "U⁺ err, 30<y⁺<0.3Re_τ",
               "u_rms+ peak (y+)": "u_rms⁺ peak (y⁺)", "s per t+": "s per t⁺", "core-s per t+": "core-s per t⁺"}


def write_readme(path, summaries, t):
    """Put the table's main columns and the mesh trend into a README, between its markers
    <!-- les_study:table --> ... <!-- /les_study:table --> (and likewise les_study:trend), so
    that the document's numbers are the summaries' own."""
    path = pathlib.Path(path)
    text = path.read_text()
    dns = [fidelity(s) for s in summaries]
    cols = [(c, dict(COLUMNS)[c]) for c in SHORT]
    rows = ["| " + " | ".join(SHORT_NAMES.get(c, c) for c in SHORT) + " |", "|" + "---|" * len(SHORT)]
    rows += ["| " + " | ".join(_row(s, d, cols)) + " |" for s, d in zip(summaries, dns)]
    for key, body in (("table", "\n".join(rows)), ("trend", trend_text(t, t["window"] if t else 0.0).strip()
                                                     or "(no mesh series yet)")):
        m = re.search(f"(<!-- les_study:{key} -->)(.*?)(<!-- /les_study:{key} -->)", text, re.S)
        if not m:
            raise SystemExit(f"jkrflow.les_study: {path} has no <!-- les_study:{key} --> ... <!-- /les_study:{key} --> markers")
        text = text[:m.start()] + m.group(1) + "\n" + body + "\n" + m.group(3) + text[m.end():]
    path.write_text(text)


def write_figure(out, summaries, t=None):
    """profiles.png: U+ and u_x,rms+ of every case against the DNS reference; with a mesh trend,
    trend.png: the errors against the cells with the fitted power laws."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for k, s in enumerate(summaries):
        if not s.get("stats"):
            continue   # a failed case
        y = np.asarray(s["stats"]["y_plus"] or [])
        style = dict(color=f"C{k % 10}", ls="-" if k < 10 else "-.", lw=1)
        if len(y):
            a.semilogx(y, s["stats"]["U_plus"], label=s["settings"]["name"], **style)
        if s["stats"].get("u_rms_plus"):
            b.semilogx(y, s["stats"]["u_rms_plus"], label=s["settings"]["name"], **style)
    res = sorted({s["settings"]["Re"] for s in summaries})
    try:
        ref = pipe.dns.at_bulk_reynolds(res[0])
    except ValueError:
        ref = None
    if ref is not None:
        sel = ref.y_plus > 0.5
        a.semilogx(ref.y_plus[sel], ref.U_plus[sel], "k--", lw=2, label=f"DNS, Re_tau = {ref.re_tau:.0f}")
        b.semilogx(ref.y_plus[sel], ref.u_rms_plus[sel], "k--", lw=2, label="DNS")
    yl = np.geomspace(1, 1000, 200)
    a.semilogx(yl, pipe.stats.reichardt(yl), "k:", label="Reichardt (1951)")
    a.set_xlabel("$y^+$")
    a.set_ylabel("$U^+$")
    b.set_xlabel("$y^+$")
    b.set_ylabel("$u_{x,rms}^+$")
    a.legend(fontsize=6)
    if ref is not None:
        fig.text(0.01, 0.005, f"DNS: {ref.source}", fontsize=6, color="gray")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(out / "profiles.png", dpi=130)
    plt.close(fig)
    if t is None or not t["fits"]:
        return
    fig, ax = plt.subplots(figsize=(5, 3.6))
    n = np.array(t["cells"])
    nn = np.geomspace(n.min(), max(n.max(), *(f.get("cells_at_5_percent", 0) for f in t["fits"].values())) * 1.2, 50)
    for k, (name, f) in enumerate(t["fits"].items()):
        ax.loglog(n, 100 * np.abs(f["errors"]), "o", color=f"C{k}", label=f"|{name} error|")
        ax.loglog(nn, 100 * f["a"] * nn ** -f["exponent"], "--", color=f"C{k}", lw=0.8,
                  label=f"fit $\\propto N^{{-{f['exponent']:.2f}}}$")
    ax.axhline(5, color="gray", lw=0.8, ls=":")
    ax.set_xlabel("cells $N$")
    ax.set_ylabel("|error| against the DNS (%)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "trend.png", dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.les_study", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("matrix", help="the matrix (JSON)")
    ap.add_argument("-o", "--out", required=True, help="output folder (runs/, summaries/, table, figure)")
    ap.add_argument("--dry-run", action="store_true", help="list the cases and which are done, run nothing")
    ap.add_argument("--restat", action="store_true",
                    help="recompute the statistics of the finished cases whose run folders are here (after a "
                         "change to pipe.stats), then report")
    ap.add_argument("--readme", help="also write the table's main columns and the trend into this README, between "
                                     "its <!-- les_study:table --> and <!-- les_study:trend --> markers")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these cases (of those without a summary, or "
                    "whose summary is stale)")
    ap.add_argument("--report", action="store_true",
                    help="write the table and the figures from the finished cases only, run nothing")
    a = ap.parse_args(argv)
    out = pathlib.Path(a.out)
    try:
        cases = settings(json.loads(pathlib.Path(a.matrix).read_text()))
    except (OSError, ValueError) as err:
        raise SystemExit(f"jkrflow.les_study: {a.matrix}: {err}")
    if a.only:
        unknown = sorted(set(a.only) - {s["name"] for s in cases})
        if unknown:
            raise SystemExit(f"jkrflow.les_study: --only: no such case in {a.matrix}: {', '.join(unknown)}")
    done = {s["name"] for s in cases if (out / "summaries" / f"{s['name']}.json").exists()}
    # A case on several ranks whose summary has no decomposition was cut across the pipe's axis
    # (before 2026-12-17), which OpenFOAM v1912 does not solve as the serial case: rerun it.
    stale = {n for n in done if axis_cut(json.loads((out / "summaries" / f"{n}.json").read_text()))}
    todo = [s for s in cases if (s["name"] not in done or s["name"] in stale) and (not a.only or s["name"] in a.only)]
    for s in cases:
        if s["name"] in done:
            differ = settings_differ(json.loads((out / "summaries" / f"{s['name']}.json").read_text()), s)
            if differ:
                raise SystemExit(f"jkrflow.les_study: case {s['name']}: its summary was run with other settings "
                                 f"({', '.join(differ)} differ from {a.matrix}): rename the case, or delete "
                                 f"{out / 'summaries' / (s['name'] + '.json')} to rerun it")
    if a.dry_run:
        print(f"les_study: {len(cases)} cases, {len(done)} done, {len(todo)} to run", flush=True)
        for s in cases:
            state = "todo" if s["name"] not in done else ("rerun (axis cut)" if s["name"] in stale else "done")
            print(f"  {state}  {s['name']}: {s}")
        return
    if a.restat:
        for s in cases:
            folder = out / "runs" / s["name"]
            if s["name"] in done and (folder / "cfd").is_dir():
                dest = out / "summaries" / f"{s['name']}.json"
                summary = json.loads(dest.read_text())
                if "failed" in summary:
                    continue
                summary["stats"] = flow_stats(folder)
                write_summary(dest, summary)
                print(f"les_study: {s['name']}: statistics recomputed from {folder}", flush=True)
    if a.report or a.restat:
        cases = [s for s in cases if s["name"] in done]
        if not cases:
            raise SystemExit(f"jkrflow.les_study: no finished case in {out / 'summaries'} to report")
        todo = []
        print(f"les_study: reporting the {len(cases)} finished cases", flush=True)
    else:
        print(f"les_study: {len(cases)} cases, {len(done)} done (skipped), {len(todo)} to run", flush=True)
    t0 = time.time()
    for k, s in enumerate(todo, 1):
        print(f"[{time.time() - t0:7.0f} s] case {k}/{len(todo)}: {s['name']} ({s['cells']}, {s['scheme']}, {s['sgs']}, "
              f"{s['steps_per_tplus']} steps per t+, {s['spinup']} + {s['average']} t+)", flush=True)
        try:
            summary = run_case(out, s, matrix=a.matrix)
        except (RuntimeError, FileNotFoundError) as err:
            raise SystemExit(f"jkrflow.les_study: case {s['name']} failed: {err}")
        if "failed" in summary:
            print(f"          failed: {summary['failed']}", flush=True)
            continue
        st, d = summary["stats"], fidelity(summary)
        print(f"          Re_tau {_f(st['re_tau'], '.1f')} ({_pct(d and d['re_tau_rel_error'], '+.1f')} against the DNS), "
              f"U+ within {_pct(d and d['U_plus_log_band_max_rel_error'])} over 30 < y+ < 0.3 Re_tau, "
              f"{summary['seconds_per_tplus']:.1f} s per t+, {summary['memory_mib']:.0f} MiB", flush=True)
    summaries = [json.loads((out / "summaries" / f"{s['name']}.json").read_text()) for s in cases]
    for summary, s in zip(summaries, cases):   # the matrix names the series (also for older summaries)
        summary["settings"]["series"] = s["series"]
    t = write_table(out, summaries)
    write_figure(out, summaries, t)
    if a.readme:
        write_readme(a.readme, summaries, t)
    print(f"les_study: {out / 'table.md'}, {out / 'table.csv'}, {out / 'profiles.png'}"
          + (f", {out / 'trend.png'}" if t and t["fits"] else ""))


if __name__ == "__main__":
    main()
