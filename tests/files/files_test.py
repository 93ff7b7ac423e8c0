#!/usr/bin/python3
"""Files that are not what they seem, on every path where ethos reads or writes one (docs/reliability.md §1).

A FIFO cannot be kept in git, so these cases make theirs in a temporary folder: each command must
refuse, at once and with its exact message, a FIFO that no process reads (opening it to write would
wait for ever), while a pipe that has its reader stays usable (`--csv /dev/stdout`, a FIFO being
read, `ethos check /dev/stdin`); an `ethos.toml` that is a folder, a FIFO or a link to nothing is an
error, never passed over; the code log (ETHOS_CODE_LOG) never waits either. Every run has a
timeout: a command that blocks fails the test instead of hanging it.

    files_test.py ETHOS SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile
import threading

ETHOS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
TIMEOUT = 60
FIFO_REFUSED = "it is a FIFO that no process reads (writing to it would wait for ever)"
failures = []
assertions = 0


def check(ok, what):
    global assertions
    assertions += 1
    if not ok:
        failures.append(what() if callable(what) else what)
    return ok


def ethos(*args, cwd, stdin=None, env=None):
    try:
        return subprocess.run([ETHOS, *args], cwd=cwd, input=stdin, capture_output=True, text=True, timeout=TIMEOUT,
                              env={**os.environ, **(env or {})})
    except subprocess.TimeoutExpired:
        return None


def expect(what, run, code, stderr=None, stderr_has=None):
    """`run` ended with `code`, its stderr exactly `stderr` (or holding `stderr_has`)."""
    if not check(run is not None, f"{what}: still running after {TIMEOUT} s (it waits on the file)"):
        return
    check(run.returncode == code, lambda: f"{what}: exit {run.returncode}, expected {code}; stderr:\n{run.stderr}")
    if stderr is not None:
        check(run.stderr == stderr, lambda: f"{what}: stderr\n  {run.stderr!r}\nexpected\n  {stderr!r}")
    if stderr_has is not None:
        check(stderr_has in run.stderr, lambda: f"{what}: stderr\n  {run.stderr!r}\ndoes not hold\n  {stderr_has!r}")


def fifo(path):
    os.mkfifo(path)
    return path


def feed(path, text):
    """Writes `text` into the FIFO `path` once a reader opens it, in the background (the command
    opens it to read without O_NONBLOCK, so the two meet whichever comes first)."""
    def run():
        with open(path, "w") as f:
            f.write(text)
    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


class drain:
    """Reads the FIFO `path` to its end in the background, into the list `into`. Its read end is
    open before this returns (a reader that only opened it in its thread could come too late for
    the command, which then rightly finds no reader), and so is a write end of its own, so that the
    reader sees no end before the command writes; join() closes that one, then waits."""

    def __init__(self, path, into):
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        self.keep = os.open(path, os.O_WRONLY)
        os.set_blocking(fd, True)

        def run():
            with os.fdopen(fd, "rb") as f:
                into.append(f.read())
        self.thread = threading.Thread(target=run, daemon=True)
        self.thread.start()

    def join(self, timeout):
        os.close(self.keep)
        self.thread.join(timeout)


def main(tmp):
    run_dir = os.path.join(ROOT, "tests", "run")

    # Writers: a FIFO with no reader is refused by name, at once.
    path = fifo(os.path.join(tmp, "timeline.svg"))
    run = ethos("run", "door_night.scenario", "--svg", path, cwd=run_dir)
    expect("run --svg FIFO", run, 2, stderr=f"--svg {path}: error[E0904]: cannot write the file: {FIFO_REFUSED}\n")

    path = fifo(os.path.join(tmp, "atlas.csv"))
    run = ethos("sweep", "--step", "2.5", "--csv", path, cwd=run_dir)
    expect("sweep --csv FIFO", run, 2, stderr=f"--csv {path}: error[E0904]: cannot write the file: {FIFO_REFUSED}\n")

    # sweep --svg: the folder is a FIFO; then a heat map in a real folder is.
    path = fifo(os.path.join(tmp, "maps"))
    run = ethos("sweep", "--step", "5", "--svg", path, cwd=run_dir)
    expect("sweep --svg FIFO", run, 2, stderr=f"--svg {path}: error[E0904]: cannot create the folder\n")
    maps = os.path.join(tmp, "heat-maps")
    os.mkdir(maps)
    path = fifo(os.path.join(maps, "case1-risk_propensity-0.svg"))
    run = ethos("sweep", "--step", "5", "--svg", maps, cwd=run_dir)
    expect("sweep --svg with a FIFO heat map", run, 2, stderr=f"--svg {path}: error[E0904]: cannot write the file: {FIFO_REFUSED}\n")

    path = fifo(os.path.join(tmp, "junit.xml"))
    run = ethos("test", "door_night.scenario", "--golden-dir", "golden", "--junit", path, cwd=run_dir)
    expect("test --junit FIFO", run, 2, stderr=f"--junit {path}: error[E0904]: cannot write the file: {FIFO_REFUSED}\n")

    # test --update: a golden file that is a FIFO is neither read (not a regular file) nor written.
    golden = os.path.join(tmp, "golden")
    shutil.copytree(os.path.join(run_dir, "golden"), golden)
    target = os.path.join(golden, "door_night", "door_night.txt")
    os.remove(target)
    fifo(target)
    run = ethos("test", "door_night.scenario", "--golden-dir", golden, "--update", cwd=run_dir)
    expect("test --update with a FIFO golden", run, 2, stderr_has=f"--update {target}: error[E0904]: cannot write the file: {FIFO_REFUSED}\n")

    # fmt --write: the FIFO has a writer (so that it can be read), and no reader for the result.
    path = fifo(os.path.join(tmp, "unformatted.policy"))
    writer = feed(path, "enum   Hour {day, night}\n")
    run = ethos("fmt", "--write", path, cwd=tmp)
    writer.join(TIMEOUT)
    expect("fmt --write FIFO", run, 2, stderr=f"ethos: error[E0904]: cannot write `{path}`: {FIFO_REFUSED}\n")

    # A directory where a file is to be written.
    folder = os.path.join(tmp, "a-folder.csv")
    os.mkdir(folder)
    run = ethos("sweep", "--step", "2.5", "--csv", folder, cwd=run_dir)
    expect("sweep --csv FOLDER", run, 2, stderr=f"--csv {folder}: error[E0904]: cannot write the file: it is a directory, not a file\n")

    # A pipe that has its reader is written as asked.
    run = ethos("sweep", "--step", "2.5", "--csv", "/dev/stdout", cwd=run_dir)
    expect("sweep --csv /dev/stdout", run, 0)
    check(run is not None and run.stdout.splitlines()[:1] == ["wellbeing,autonomy,risk_propensity,case1,case2,case3,case4,case5,case6"],
          lambda: f"sweep --csv /dev/stdout: the CSV is not on stdout: {run.stdout[:200]!r}")
    path = fifo(os.path.join(tmp, "read.svg"))
    got = []
    reader = drain(path, got)
    run = ethos("run", "door_night.scenario", "--svg", path, cwd=run_dir)
    reader.join(TIMEOUT)
    expect("run --svg FIFO with a reader", run, 0)
    check(got and got[0].startswith(b"<?xml") and b"<svg" in got[0] and got[0].endswith(b"</svg>\n"), lambda: f"run --svg FIFO with a reader: its reader got {got[0][:80] if got else None!r}")
    run = ethos("check", "/dev/stdin", cwd=tmp, stdin="enum Hour {day, night}\n")
    expect("check /dev/stdin", run, 0)
    check(run is not None and run.stdout == "ethos: checked 1 file: 1 module with 1 declaration; no problems\n",
          lambda: f"check /dev/stdin: stdout {run.stdout!r}")

    # The code log: a FIFO that no process reads is left, and the command goes on.
    path = fifo(os.path.join(tmp, "codes.log"))
    run = ethos("check", "missing.policy", cwd=tmp, env={"ETHOS_CODE_LOG": path})
    expect("ETHOS_CODE_LOG on a FIFO", run, 2, stderr="missing.policy: error[E0200]: cannot read `missing.policy`: no such file\n"
                                                       "ethos: 1 error and 0 warnings checking 1 file\n")

    # ethos.toml that cannot be read is an error, whatever it is; never passed over for the example.
    for kind in ("folder", "fifo", "dangling link"):
        project = os.path.join(tmp, "project-" + kind.replace(" ", "-"))
        os.mkdir(project)
        manifest = os.path.join(project, "ethos.toml")
        reason = {"folder": "it is a directory, not a file", "fifo": "it is not a regular file", "dangling link": "no such file"}[kind]
        if kind == "folder":
            os.mkdir(manifest)
        elif kind == "fifo":
            fifo(manifest)
        else:
            os.symlink(os.path.join(project, "nowhere.toml"), manifest)
        run = ethos("check", cwd=project)
        expect(f"ethos.toml that is a {kind}", run, 2, stderr=f"ethos.toml: error[E0806]: cannot read the project file: {reason}\n")

    # A served policy that is not a regular file: refused at the start, never waited on.
    path = fifo(os.path.join(tmp, "served.policy"))
    run = ethos("serve", path, cwd=tmp, stdin="")
    expect("serve FIFO", run, 2, stderr=f"{path}: error[E0200]: cannot read `{path}`: it is not a regular file\n")


if __name__ == "__main__":
    with tempfile.TemporaryDirectory(prefix="ethos-files-test-") as tmp:
        main(tmp)
    for f in failures:
        print("FAIL", f)
    print(f"files_test: {assertions} assertions, {len(failures)} failures")
    sys.exit(1 if failures or assertions == 0 else 0)
