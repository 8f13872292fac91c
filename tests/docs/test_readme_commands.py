"""Docs as tests: every shell block of README.md and examples/pipe/README.md runs, in order, as a
new user would run it: in a fresh copy of the repository (its tracked files only), from a shell
with none of the suite's variables (no OpenFOAM environment, no MPI settings, no PYTHONPATH).

Commands run exactly as written, except those in SUBSTITUTIONS below: the commands the READMEs
mark *long* (each must have an entry) get a short form on a tiny case, and the test suite's own
command is not run again from inside itself. Every entry must match exactly one command of its
README, so a command renamed in the docs fails here as surely as a broken one.

The copy builds only jkrflow (about a minute): JKRFLOW_CMAKE_ARGS, the option the README documents
for one's own LAMMPS and OpenFOAM trees, points it at the ones this build fetched and compiled.
Afterwards the outputs the READMEs name must exist (OUTPUTS).
"""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("JKRFLOW_BUILD_DIR", REPO / "build"))
READMES = ["README.md", "examples/pipe/README.md"]

# A tiny pipe: 512 cells, 2 400 particles, a spin-up of 0.05 t+ (8 CFD steps), runs of 0.07 t+ (11 exchanges:
# the wall shear stress is sampled every 5 CFD steps, and pipe.stats needs a sample in its window).
TINY = "--cells 16 4 8 --length 2 --phi 1e-4 --spinup 0.05 --tplus 0.07"

# ---- The substitutions: (README, the command as written, what runs instead, why) -------------------
SUBSTITUTIONS = [
    ("README.md", "bash scripts/demo.sh",
     "bash scripts/demo.sh --spinup 0.1 --tplus 0.07", "long: the demo's 8 + 4 t+ shortened to 0.1 + 0.07 t+"),
    ("README.md", "bash scripts/test.sh",
     ": scripts/test.sh is the suite that runs this test", "the suite itself"),
    ("README.md", "/usr/bin/python3 -m jkrflow.pipe.case --row 8 --mesh m60k -o CASE",
     f"/usr/bin/python3 -m jkrflow.pipe.case --row 8 {TINY} -o CASE", "size: the tiny pipe"),
    ("README.md", "/usr/bin/python3 -m jkrflow.pipe.flow CASE --spinup",
     "/usr/bin/python3 -m jkrflow.pipe.flow CASE --spinup", "long: as written, on the tiny pipe"),
    ("README.md", "(cd CASE && lmp -in pipe.in 2>&1 | tee log.run)",
     "(cd CASE && lmp -in pipe.in 2>&1 | tee log.run)", "long: as written, on the tiny pipe (0.07 t+)"),
    ("README.md", 'JKRFLOW_CMAKE_ARGS="-D LAMMPS_SOURCE_DIR=$HOME/lammps/src -D '
                  'LAMMPS_EXECUTABLE=$HOME/lammps/build/lmp" bash scripts/bootstrap.sh',
     'JKRFLOW_CMAKE_ARGS="-D LAMMPS_SOURCE_DIR=$JKRFLOW_TEST_LAMMPS_SRC -D LAMMPS_EXECUTABLE=$JKRFLOW_TEST_LMP" '
     'bash scripts/bootstrap.sh',
     "your own LAMMPS: the one this build compiled"),
    ("README.md", "/usr/bin/python3 -m jkrflow.sweep examples/pipe/sweeps/knobs.json -o KNOBS",
     "/usr/bin/python3 -m jkrflow.sweep examples/pipe/sweeps/knobs.json -o KNOBS --report",
     "long: the report of the sweep instead (none of its runs done: it says so)"),
    ("examples/pipe/README.md",
     "/usr/bin/python3 -m jkrflow.pipe.case --row 29 --mesh m60k -o runs/row29",
     f"/usr/bin/python3 -m jkrflow.pipe.case --row 29 {TINY} --restart-plus 0.03 -o runs/row29",
     "size: the tiny pipe, restart files every 5 exchanges"),
    ("examples/pipe/README.md", "/usr/bin/python3 -m jkrflow.pipe.flow runs/row29 --spinup",
     "/usr/bin/python3 -m jkrflow.pipe.flow runs/row29 --spinup", "long: as written, on the tiny pipe"),
    ("examples/pipe/README.md", "lmp -in pipe.in -var tplus 100 2>&1 | tee log.run",
     "lmp -in pipe.in -var tplus 0.07 2>&1 | tee log.run", "long: 100 t+ shortened to 0.07"),
    ("examples/pipe/README.md", "lmp -in pipe.in -var tplus 100 -var resume 4000000 2>&1 | tee -a log.run",
     "lmp -in pipe.in -var tplus 0.07 -var resume 5000 2>&1 | tee -a log.run",
     "long: the tiny run's last exchange again, from its restart file at exchange 10"),
    ("examples/pipe/README.md",
     "/usr/bin/python3 -m jkrflow.pipe.case --cells 96 16 64 --length 2 --spinup 20 --average 30 -o runs/les",
     "/usr/bin/python3 -m jkrflow.pipe.case --cells 16 4 8 --length 2 --spinup 0.05 --average 0.1 -o runs/les",
     "size: the tiny pipe, 0.1 t+ of averaging"),
    ("examples/pipe/README.md",
     "/usr/bin/python3 -m jkrflow.pipe.flow runs/les --spinup && /usr/bin/python3 -m jkrflow.pipe.stats runs/les",
     "/usr/bin/python3 -m jkrflow.pipe.flow runs/les --spinup && /usr/bin/python3 -m jkrflow.pipe.stats runs/les",
     "long: as written, on the tiny pipe"),
    ("examples/pipe/README.md", "/usr/bin/python3 bench/pipe.py --mesh demo --dem 1 --cfd 2 -o runs/bench",
     "/usr/bin/python3 bench/pipe.py --mesh demo --dem 1 --cfd 2 --spinup 0.05 --exchanges 1 2 -o runs/bench",
     "long: runs of 1 and 2 exchanges after 0.05 t+ of spin-up instead of 4 and 24 after 0.3"),
]

# ---- What the READMEs say the commands write (relative to the copy's root) ----------------------------
OUTPUTS = [
    "build/env.sh", "results/pipe/pipe.h5", "results/pipe/fraction.png", "results/pipe/velocity_profile.png",
    "runs/examples/agglomeration.h5", "runs/examples/agglomeration.xdmf", "runs/examples/fraction.png",
    "runs/examples/mean_size.png", "runs/examples/deposited.png",
    "results/collision/restitution.txt", "results/collision/restitution.png",
    "CASE/pipe.in", "CASE/params.json", "CASE/pipe.h5", "CASE/log.run", "CASE/flow_stats.json",
    "CASE/fraction.png", "CASE/velocity_profile.png",
    "SWEEP/headline.csv", "SWEEP/table.md", "SWEEP/figures/all/fraction.png", "SWEEP/summaries/Ad=0.05.json",
    "runs/row29/pipe.h5", "runs/row29/restart.5000", "runs/row29/flow_stats.json", "runs/les/flow_stats.json", "runs/bench/pipe_demo_1x2_fast.md",
]


def shell_commands(text):
    """The commands of the ```sh blocks of a Markdown text: (line number, command, marked long), a
    command's continuation lines (ending in a backslash) joined to it."""
    out, block, pending, start = [], False, "", 0
    for n, line in enumerate(text.splitlines(), 1):
        fence = line.strip()
        if fence.startswith("```"):
            # Shell commands go in ```sh blocks at the margin: another shell-like fence would be
            # skipped without a word, so it is an error.
            shell_like = fence[3:] in ("sh", "bash", "shell", "console", "shell-session", "zsh")
            assert not (shell_like and (fence != "```sh" or not line.startswith("```"))), \
                f"line {n}: '{line}': write shell commands in a ```sh block at the margin"
            block = fence == "```sh" and not block
            continue
        if not block or (not pending and not line.strip()):
            continue
        if not pending:
            start = n
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1].rstrip() + " "
            continue
        full = pending + line.strip()
        pending = ""
        command, _, comment = full.partition(" #") if not full.startswith("#") else ("", "", full)
        if command.strip():
            out.append((start, " ".join(command.split()), bool(re.search(r"\blong\s*[(:]", comment))))
    return out


def script_for(readme, commands):
    """The bash script that runs a README's commands in order, each announced first, with the
    substitutions applied; checks that every substitution and every long command is accounted for."""
    subs = {orig: (new, why) for r, orig, new, why in SUBSTITUTIONS if r == readme}
    used = {orig: 0 for orig in subs}
    lines = ["set -eo pipefail"]
    for n, command, long in commands:
        if command in subs:
            used[command] += 1
            command = subs[command][0]
        elif long:
            raise AssertionError(f"{readme}:{n}: '{command}' is marked long but has no short form in SUBSTITUTIONS")
        # One command per line: inside the group below set -e is off, so 'a; b' would hide a's failure.
        assert not re.search(r";\s*\S", command.replace("; do ", " ").replace("; then ", " ")), \
            f"{readme}:{n}: '{command}': one command per line ('&&' to chain), not ';'"
        lines.append(f'echo "@@@ $SECONDS" {shlex.quote(f"{readme}:{n}: {command}")}')
        # set -e does not stop inside an && list; the group's status does ({ } keeps cd's effect).
        lines.append(f'{{ {command}\n}} || {{ status=$?; echo "@@@ FAILED with status $status"; exit $status; }}')
    lines.append('echo "@@@ $SECONDS end"')
    for orig, count in used.items():
        assert count == 1, f"{readme}: the substitution for '{orig}' matches {count} commands (expected 1): " \
                           "was the command changed in the README?"
    return "\n".join(lines) + "\n"


def test_the_parser_reads_blocks_comments_continuations_and_marks():
    text = ("x\n```sh\na --b   # one, not long enough\n# only a comment\n\nc \\\n  d  # long (~1 h): e\n"
            "f  # the main job (long: 9 min)\n```\n```\nnot sh\n```\n")
    assert shell_commands(text) == [(3, "a --b", False), (6, "c d", True), (8, "f", True)]
    assert shell_commands("  ```\n  x\n  ```\n") == []   # an indented block of another kind (in a list)
    for fence in ("```bash", "```console", "  ```sh"):
        with pytest.raises(AssertionError, match="sh block"):
            shell_commands(f"{fence}\nls\n```\n")


def test_a_failing_command_in_an_and_list_stops_the_script():
    script = script_for("none", [(1, "false && true", False), (2, "echo after", False)])
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True)
    assert proc.returncode != 0 and "after" not in proc.stdout.replace("echo after", "")


def test_a_long_command_without_a_short_form_fails():
    with pytest.raises(AssertionError, match="marked long"):
        script_for("README.md", [(1, "sleep 3600", True)])


def test_a_renamed_command_fails():
    # The docs rename an option of a substituted command: its substitution no longer matches.
    commands = [c for c in shell_commands((REPO / "README.md").read_text())]
    renamed = [(n, c.replace("--mesh", "--grid"), lg) for n, c, lg in commands]
    with pytest.raises(AssertionError):
        script_for("README.md", renamed)


def fresh_copy(dest):
    """The repository's tracked files (git ls-files; without git: all but build/, runs/, results/)."""
    try:
        files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, check=True).stdout
        names = [f for f in files.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        skip = ("build", "runs", "results", ".git")
        names = [str(p.relative_to(REPO)) for p in REPO.rglob("*") if p.is_file() and p.parts[len(REPO.parts)] not in skip]
    for name in names:
        src, dst = REPO / name, dest / name
        if src.is_file():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)


def user_environment():
    """A new user's shell: the system's PATH and nothing of the suite's (no OpenFOAM, no MPI
    settings, no PYTHONPATH, no JKRFLOW_* tools)."""
    cache = (BUILD / "CMakeCache.txt").read_text()

    def cached(name):
        m = re.search(rf"^{name}:[A-Z]+=(.*)$", cache, re.M)
        return m.group(1) if m else ""
    lammps_src, foam_src = cached("LAMMPS_SOURCE_DIR"), cached("OPENFOAM_SOURCE_DIR")
    lmp = os.environ.get("JKRFLOW_LMP") or cached("LAMMPS_EXECUTABLE") or str(BUILD / "deps" / "lammps-build" / "lmp")
    assert lammps_src and os.access(lmp, os.X_OK), f"no LAMMPS to reuse: source {lammps_src!r}, lmp {lmp!r}"
    own = f"-D OPENFOAM_SOURCE_DIR={foam_src}" if foam_src else ""
    env = {k: os.environ[k] for k in ("HOME", "USER", "LOGNAME", "TMPDIR", "TERM") if k in os.environ}
    env.update(PATH="/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin", LANG="C.UTF-8",
               # the copy builds only jkrflow, against this build's LAMMPS and OpenFOAM sources
               JKRFLOW_CMAKE_ARGS=f"-D LAMMPS_SOURCE_DIR={lammps_src} -D LAMMPS_EXECUTABLE={lmp} {own} "
                                  "-D JKRFLOW_BUILD_TESTS=OFF",
               JKRFLOW_TEST_LAMMPS_SRC=lammps_src, JKRFLOW_TEST_LMP=lmp)
    return env


@pytest.mark.skipif(not (BUILD / "CMakeCache.txt").exists(), reason="needs the build tree (scripts/bootstrap.sh)")
def test_every_readme_command_runs_as_written(tmp_path):
    root = tmp_path / "jkrflow"
    fresh_copy(root)
    env = user_environment()
    for readme in READMES:
        script = script_for(readme, shell_commands((root / readme).read_text()))
        (tmp_path / (readme.replace("/", "_") + ".sh")).write_text(script)
        t0 = time.time()
        proc = subprocess.Popen(["bash", "-c", script], cwd=root, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)
        try:
            out, _ = proc.communicate(timeout=1500)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)          # the solver and LAMMPS too, which hold the pipe
            try:
                out, _ = proc.communicate(timeout=30)
            except subprocess.TimeoutExpired:   # a process outside the session holds it
                proc.stdout.close()
                out = "(the output pipe stayed open after the timeout)"
            out += f"\n{readme}: timed out after 1500 s"
        proc.stdout = out
        (tmp_path / (readme.replace("/", "_") + ".log")).write_text(out)
        marks = re.findall(r"^@@@ (\d+) (.*)$", proc.stdout, re.M)
        steps = [m[1] for m in marks if m[1] != "end"]
        print(f"\n{readme}: {len(steps)} commands in {time.time() - t0:.0f} s")
        for (t_a, what), (t_b, _) in zip(marks, marks[1:]):
            print(f"  {int(t_b) - int(t_a):5d} s  {what}")
        assert proc.returncode == 0, (f"{readme}: the command '{steps[-1] if steps else '?'}' failed "
                                      f"(status {proc.returncode}):\n{out[-4000:]}")
    missing = [o for o in OUTPUTS if not (root / o).exists()]
    assert not missing, f"outputs the READMEs name are missing: {missing}"
    # the statistics of a tiny run say what they cannot compute rather than print NaN
    for case in ("CASE", "runs/row29", "runs/les"):
        text = (root / case / "flow_stats.json").read_text()
        assert "NaN" not in text and "Infinity" not in text, f"{case}/flow_stats.json: {text[:300]}"
