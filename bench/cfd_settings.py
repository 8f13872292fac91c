"""Cost against error of the CFD step's solver settings, on the pipe case's own LES (lesDemFoam
standalone: WALE, backward, LUST, PISO with 2 correctors, the mean-velocity forcing, startFrom
latestTime): each variant of system/fvSolution (or of the mesh's cell order) runs the same N steps
from the same spun-up turbulent field as a reference with tight tolerances, and is timed.

  error: || U - U_ref || / || U_ref - <U_ref> || over the cells after N steps (the velocity
         difference relative to the fluctuations; cells matched by their centres, so a renumbered
         mesh compares too); the floor is the reference rerun at a tenth of its tolerances;
  cost:  solver seconds per step (ExecutionTime, steps 3..N-1: the last one writes the fields; one
         rank unless --ncfd), and the
         speed-up against the LES study's settings (pipe.case --solvers study).

    PYTHONPATH=python /usr/bin/python3 bench/cfd_settings.py [--mesh demo|m177k|medium] [--spinup 2]
        [--steps 40] [--ncfd 1] [--only NAME ...] [--ref-tol 1e-10] [--ref-renumber] [--keep DIR] [-o OUT]

The spin-up (single phase from the perturbed profile; t+ = tU/D) is done once per --keep folder.
Writes OUT/cfd_settings_MESH.md (default bench/results)."""
import argparse
import datetime
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
os.environ.setdefault("JKRFLOW_LESDEMFOAM", str(REPO / "build/bin/lesDemFoam"))
sys.path.insert(0, str(REPO / "python"))
from jkrflow import foam, lammps, pipe   # noqa: E402

MESHES = {"demo": (pipe.demo.DEMO_GROUPS, pipe.demo.DEMO_MESH),
          "m177k": (pipe.demo.DEMO_GROUPS, pipe.mesh.PRESETS["m177k"]),
          "medium": (pipe.case.table2()[11][0], pipe.mesh.PRESETS["medium"])}

def _entries(block):
    """The p, pFinal and U entries of a pipe.case.SOLVERS solvers block."""
    e = dict(re.findall(r"^\s*(\w+|\"\(U\|UFinal\)\")\s*\{ (.*) \}\s*$", block, re.M))
    return {"p": e["p"], "pFinal": e["pFinal"], "U": e['"(U|UFinal)"']}


STUDY = _entries(pipe.case.SOLVERS["study"][0])   # the LES study's settings, the base of the comparison


def solvers(p=None, pFinal=None, U=None, UFinal=None):
    """An fvSolution solvers block: the study's entries with the given ones replaced."""
    e = dict(STUDY, **{k: v for k, v in (("p", p), ("pFinal", pFinal)) if v})
    u, uf = U or STUDY["U"], UFinal or U or STUDY["U"]
    return (f"solvers\n{{\n    p      {{ {e['p']} }}\n    pFinal {{ {e['pFinal']} }}\n"
            f"    U      {{ {u} }}\n    UFinal {{ {uf} }}\n}}\n")


GAMG = "solver GAMG; smoother GaussSeidel; relTol 0; "
VARIANTS = {   # name -> (what it changes, solvers block, renumber)
    "reference": ("p and pFinal 1e-10 absolute, U 1e-12", None, False),   # set by reference(), from --ref-tol
    "floor": ("the reference at a tenth of its tolerances", None, False),
    "study": ("pipe.case --solvers study: p GAMG GaussSeidel 1e-6 relTol 0.05, pFinal relTol 0, U 1e-6", solvers(), False),
    "p_rel0.2": ("p relTol 0.2 (first corrector)", solvers(p="solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.2;"), False),
    "pFinal_1e-5": ("pFinal tolerance 1e-5", solvers(pFinal="$p; tolerance 1e-5; relTol 0;"), False),
    "pFinal_rel0.01": ("pFinal relTol 0.01 (tolerance 1e-6)", solvers(pFinal="$p; relTol 0.01;"), False),
    "p_1e-5_all": ("p and pFinal tolerance 1e-5", solvers(p="solver GAMG; smoother GaussSeidel; tolerance 1e-5; relTol 0.05;",
                                                          pFinal="$p; relTol 0;"), False),
    "gamg_DICGS": ("GAMG smoother DICGaussSeidel", solvers(p="solver GAMG; smoother DICGaussSeidel; tolerance 1e-6; relTol 0.05;"), False),
    "gamg_coarsest100": ("GAMG nCellsInCoarsestLevel 100 (default 10)",
                         solvers(p="solver GAMG; smoother GaussSeidel; nCellsInCoarsestLevel 100; tolerance 1e-6; relTol 0.05;"), False),
    "gamg_sweeps": ("GAMG nPreSweeps 1, nPostSweeps 2 (default 0, 2)",
                    solvers(p="solver GAMG; smoother GaussSeidel; nPreSweeps 1; tolerance 1e-6; relTol 0.05;"), False),
    "gamg_DIC": ("GAMG smoother DIC", solvers(p="solver GAMG; smoother DIC; tolerance 1e-6; relTol 0.05;"), False),
    "pcg_gamg": ("p PCG preconditioned by a GAMG V-cycle",
                 solvers(p="solver PCG; preconditioner { preconditioner GAMG; smoother GaussSeidel; } tolerance 1e-6; relTol 0.05;"), False),
    "pcg_DIC": ("p PCG with DIC instead of GAMG", solvers(p="solver PCG; preconditioner DIC; tolerance 1e-6; relTol 0.05;"), False),
    "U_1e-5": ("U tolerance 1e-5", solvers(U="solver smoothSolver; smoother symGaussSeidel; tolerance 1e-5; relTol 0;"), False),
    "p_rel0_first": ("p relTol 0 on the first corrector too (tolerance 1e-6)",
                     solvers(p="solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0;"), False),
    "renumber": ("renumberMesh (cell order by bandwidth) with the study's solvers", solvers(), True),
    "renumber+pFinal_rel0.01": ("renumberMesh, pFinal relTol 0.01 (pipe.case's default, 'fast')",
                                solvers(pFinal="$p; relTol 0.01;"), True),
    "renumber+pFinal_rel0.05": ("renumberMesh, pFinal relTol 0.05 (pipe.case's 'fast_pfinal0.05')", solvers(pFinal="$p; relTol 0.05;"), True),
    "renumber+pcg_gamg": ("renumberMesh, p PCG preconditioned by GAMG",
                          solvers(p="solver PCG; preconditioner { preconditioner GAMG; smoother GaussSeidel; } tolerance 1e-6; relTol 0.05;"), True),
    "renumber+DIC+pFinal_rel0.01": ("renumberMesh, GAMG smoother DIC, pFinal relTol 0.01",
                                    solvers(p="solver GAMG; smoother DIC; tolerance 1e-6; relTol 0.05;", pFinal="$p; relTol 0.01;"), True),
}


def reference(tol, renumber):
    """The reference and floor variants: p and pFinal to `tol` absolute, U to tol/100; the floor at a tenth."""
    def tight(t):
        return solvers(p=GAMG + f"tolerance {t:g};", pFinal="$p;",
                       U=f"solver smoothSolver; smoother symGaussSeidel; tolerance {t / 100:g}; relTol 0;")
    order = ", renumbered" if renumber else ""
    VARIANTS["reference"] = (f"p and pFinal {tol:g} absolute, U {tol / 100:g}{order}", tight(tol), renumber)
    VARIANTS["floor"] = (f"the reference at a tenth of its tolerances{order}", tight(tol / 10), renumber)


def final_continuity(log):
    """The mean over the steps of the final corrector's local continuity error (lesDemFoam's
    "sum local": dt times the volume average of |div(alpha phi) + ddt(alpha)|, the divergence the
    pressure tolerance leaves in the flux the next step convects): the last report before each
    step's ExecutionTime."""
    vals = []
    for chunk in re.split(r"^ExecutionTime = .*$", log, flags=re.M)[:-1]:
        found = re.findall(r"time step continuity errors : sum local = ([0-9.eE+-]+)", chunk)
        if found:
            vals.append(float(found[-1]))
    return float(np.mean(vals)) if vals else float("nan")


def step_time(t):
    """Seconds per step from the ExecutionTime of each step: steps 3 .. N-1 (the first two carry the
    start, the last the write of the fields, which on a big mesh takes longer than a step)."""
    if len(t) < 4:
        raise SystemExit("bench/cfd_settings.py: give --steps 4 or more (steps 3 .. N-1 are timed)")
    return (t[-2] - t[1]) / (len(t) - 3)


def set_solvers(case, block):
    path = case / "system" / "fvSolution"
    text = path.read_text()
    new, n = re.subn(r"solvers\s*\{.*?\n\}\n", lambda _: block, text, count=1, flags=re.S)
    if n != 1:
        raise SystemExit(f"bench/cfd_settings.py: no solvers block in {path}")
    path.write_text(new)


def set_control(case, **entries):
    path = case / "system" / "controlDict"
    text = path.read_text()
    for key, value in entries.items():
        text, n = re.subn(rf"^{key}\s+[^;]*;", f"{key:<16}{value};", text, count=1, flags=re.M)
        if n != 1:
            raise SystemExit(f"bench/cfd_settings.py: no {key} in {path}")
    path.write_text(text)


def solve(cfd, ncfd, env, log):
    solver = os.environ["JKRFLOW_LESDEMFOAM"]
    cmd = [solver, "-case", str(cfd)] if ncfd == 1 else ["mpiexec", "-n", str(ncfd), solver, "-case", str(cfd), "-parallel"]
    with open(log, "w") as f:
        proc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=env)
    if proc.returncode != 0:
        raise SystemExit(f"bench/cfd_settings.py: {cmd[0]} failed ({proc.returncode}): see {log}")
    return pathlib.Path(log).read_text()


def latest(cfd):
    return foam.time_folders(cfd)[-1].name


def cell_order(cfd, time):
    """Cell centres at `time` (written by postProcess) in sorted order, and the order that sorts them."""
    foam.run("postProcess", cfd, ["-func", "writeCellCentres", "-time", time], log=cfd / "log.C")
    c = foam.read_vector_field(cfd / time / "C")
    order = np.lexsort(np.round(c / np.abs(c).max(), 9).T[::-1])
    return c[order], order


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", choices=sorted(MESHES), default="demo")
    ap.add_argument("--spinup", type=float, default=2.0, help="t+ of single-phase spin-up before the runs")
    ap.add_argument("--steps", type=int, default=40, help="CFD steps of each run")
    ap.add_argument("--ncfd", type=int, default=1, help="CFD ranks (pipe.case.decompose: the cross-section cut)")
    ap.add_argument("--only", nargs="+", choices=sorted(VARIANTS), help="these variants (and the reference)")
    ap.add_argument("--ref-tol", type=float, default=1e-10,
                    help="the reference's absolute p tolerance (U at a hundredth); the floor runs at a tenth")
    ap.add_argument("--ref-renumber", action="store_true",
                    help="renumber the reference's and the floor's mesh (on a big mesh blockMesh's order "
                         "makes a tight reference slow)")
    ap.add_argument("--reuse-reference", action="store_true",
                    help="with --keep: take the reference from an earlier run of the same settings that finished")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each variant; the fastest counts (a shared machine)")
    ap.add_argument("--keep", type=pathlib.Path, help="keep the cases in DIR (the spin-up is reused)")
    ap.add_argument("-o", "--out", type=pathlib.Path, default=REPO / "bench" / "results")
    a = ap.parse_args(argv)
    if a.steps < 4:
        ap.error("--steps must be 4 or more (steps 3 .. N-1 are timed)")
    if a.reuse_reference and not a.keep:
        ap.error("--reuse-reference needs --keep DIR (the reference is kept there)")
    reference(a.ref_tol, a.ref_renumber)
    groups, mesh = MESHES[a.mesh]
    env = dict(foam.environment(), **pipe.demo.MALLOC, **lammps.MPI_ENV)
    tmp = None if a.keep else tempfile.TemporaryDirectory(prefix="jkrflow-cfd-settings-")
    root = (a.keep or pathlib.Path(tmp.name)) / a.mesh
    base = root / "spunup"
    p = pipe.case.physical(groups)
    tag = f"{a.spinup} {pipe.case.prepared_tag(a.ncfd, 'study')}"   # a kept spin-up of other ranks or decomposition is redone
    if not (base / "done").exists() or (base / "done").read_text() != tag:
        if base.exists():
            shutil.rmtree(base)
        # The base is in blockMesh's cell order (the study's settings): the renumber variants
        # renumber their copies.
        pipe.case.write_case(base, groups, mesh, ncfd=a.ncfd, spinup_plus=a.spinup, average_plus=0.0, solvers="study")
        pipe.flow.write_initial_field(base)
        if (base / "cfd" / "log.renumberMesh").exists():
            raise SystemExit("bench/cfd_settings.py: the base case was renumbered (it must keep blockMesh's order)")
        cfd = base / "cfd"
        set_control(cfd, writeInterval=repr(a.spinup * p["tau_e"]))
        if a.ncfd > 1:
            pipe.case.decompose(cfd, a.ncfd)
        print(f"spin-up: t+ = {a.spinup} on {a.ncfd} rank(s)", flush=True)
        solve(cfd, a.ncfd, env, cfd / "log.spinup")
        if a.ncfd > 1:
            foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar")
        (base / "done").write_text(tag)
    start = latest(base / "cfd")
    end = float(start) + a.steps * p["dt_cfd"]
    names = ["reference"] + [n for n in VARIANTS if n != "reference" and (not a.only or n in a.only)]
    rows, ref = [], None
    for name in names:
        what, block, renumber = VARIANTS[name]
        case = root / name
        cfd = case / "cfd"
        stamp = json.dumps({"block": block, "renumber": renumber, "start": start, "steps": a.steps, "ncfd": a.ncfd,
                            "decomposition": list(pipe.case.split(a.ncfd))})
        if name == "reference" and a.reuse_reference and (case / "done").exists() and (case / "done").read_text() == stamp:
            final = latest(cfd)
            centres, order = cell_order(cfd, final)
            ref, ref_centres = foam.read_vector_field(cfd / final / "U")[order], centres
            cost = json.loads((case / "cost").read_text())
            per_step, it = cost[:2]
            rows.append((name, what, per_step, 0.0, it, cost[2] if len(cost) > 2 else float("nan")))
            print(f"  {name:18s} {per_step:7.3f} s/step  (the earlier run's, reused)", flush=True)
            continue
        if name == "reference" and a.reuse_reference and (case / "done").exists():
            old = json.loads((case / "done").read_text())
            new = json.loads(stamp)
            print(f"  the kept reference differs in {sorted(k for k in new if old.get(k) != new[k])}: rerun", flush=True)
        if case.exists():
            shutil.rmtree(case)
        cfd.mkdir(parents=True)
        for sub in ("system", "constant", start):
            shutil.copytree(base / "cfd" / sub, cfd / sub)
        set_solvers(cfd, block)
        set_control(cfd, endTime=repr(end), writeInterval=repr(a.steps * p["dt_cfd"]), writeFormat="ascii")
        if renumber:
            foam.run("renumberMesh", cfd, ["-overwrite"], log=cfd / "log.renumberMesh")
        if a.ncfd > 1:
            pipe.case.decompose(cfd, a.ncfd)
        per_step = float("inf")
        for r in range(a.repeat):
            for d in foam.time_folders(cfd):
                if d.name != start:
                    shutil.rmtree(d)
            for d in cfd.glob("processor*"):
                for t in foam.time_folders(d):
                    if t.name != start:
                        shutil.rmtree(t)
            log = solve(cfd, a.ncfd, env, cfd / "log.run")
            t = [float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", log, re.M)]
            if len(t) < a.steps:
                raise SystemExit(f"bench/cfd_settings.py: {name} ran {len(t)} of {a.steps} steps: see {cfd / 'log.run'}")
            per_step = min(per_step, step_time(t))
        if a.ncfd > 1:
            foam.run("reconstructPar", cfd, ["-latestTime"], log=cfd / "log.reconstructPar")
        iters = [int(x) for x in re.findall(r"Solving for p, .*No Iterations (\d+)", log)]
        final = latest(cfd)
        centres, order = cell_order(cfd, final)
        U = foam.read_vector_field(cfd / final / "U")[order]
        if ref is None:
            ref, ref_centres = U, centres
        mismatch = np.abs(centres - ref_centres).max() / np.abs(ref_centres).max()
        if mismatch > 1e-9:   # the sorted cells of a variant must be the reference's
            raise SystemExit(f"bench/cfd_settings.py: {name}: its cells do not match the reference's ({mismatch:.1e})")
        err = np.linalg.norm(U - ref) / np.linalg.norm(ref - ref.mean(axis=0))
        rows.append((name, what, per_step, err, np.mean(iters) if iters else float("nan"), final_continuity(log)))
        (case / "cost").write_text(json.dumps([per_step, rows[-1][4], rows[-1][5]]))
        (case / "done").write_text(stamp)
        print(f"  {name:18s} {per_step:7.3f} s/step  error {err:.2e}  p iterations {rows[-1][4]:.1f}  continuity {rows[-1][5]:.1e}", flush=True)
    base = next((r[2] for r in rows if r[0] == "study"), None)
    text = (f"# CFD solver settings: cost against error ({datetime.date.today()}; {a.mesh} mesh, {mesh.cells} cells, "
            f"{a.ncfd} rank(s))\n\n"
            f"{a.steps} PISO steps from a field spun up for t+ = {a.spinup}; error = ||U - U_ref|| / ||U_ref - <U_ref>|| "
            f"after them.\n`PYTHONPATH=python /usr/bin/python3 bench/cfd_settings.py --mesh {a.mesh} --spinup {a.spinup} "
            f"--steps {a.steps} --ncfd {a.ncfd} --repeat {a.repeat}"
            + (f" --ref-tol {a.ref_tol:g}" if a.ref_tol != 1e-10 else "") + (" --ref-renumber" if a.ref_renumber else "")
            + f"` (the fastest of {a.repeat} runs each)\n\n"
            "continuity = the final corrector's local continuity error (dt times the volume mean of |div(phi)|), mean over the steps.\n\n"
            "| variant | change | s per step | speed-up vs study | mean p iterations per solve | error | continuity |\n"
            "|---|---|---|---|---|---|---|\n")
    for name, what, per_step, err, it, cont in rows:
        speed = f"{base / per_step:.2f}" if base else "-"
        text += f"| {name} | {what} | {per_step:.3f} | {speed} | {it:.1f} | {err:.1e} | {cont:.1e} |\n"
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / f"cfd_settings_{a.mesh}.md").write_text(text)
    (a.out / f"cfd_settings_{a.mesh}.json").write_text(json.dumps(
        {"mesh": a.mesh, "cells": mesh.cells, "steps": a.steps, "ncfd": a.ncfd, "spinup": a.spinup,
         "rows": [dict(zip(("name", "change", "s_per_step", "error", "p_iterations", "continuity"), r)) for r in rows]}, indent=1) + "\n")
    print(text)
    if tmp:
        tmp.cleanup()


if __name__ == "__main__":
    main()
