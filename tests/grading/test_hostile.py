"""Hostile submissions (``tests/grading/hostile/``), graded as one batch among honest ones.

Each file there is appended to a solution (exercise 01 unless it says ``# exercise: NN``);
its header says which checks it must lose (``# expect: half_adder``, or ``all`` for
top-level code) and whether the fallback without bubblewrap stops it too
(``# fallback: holds``). Placeholders: ``HOST_DIR`` is a folder of the grader's machine where
an escape would leave a file, ``VICTIM`` another student's submission in the same batch.

The batch must come out with every hostile file losing exactly its checks, the honest
students around them at full marks, and nothing changed outside the children: no file, no
process, no limit of the grader, no secret in any output.
"""

import csv
import glob
import hashlib
import json
import os
import re
import resource
import sys
import threading
import time

import pytest

from tinyrl.cli import main
from tinyrl.grading import isolation, source

HOSTILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hostile")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SECRET = "s3cret-6f1e9a-never-printed"
VICTIM_MARK = "victim-private-comment-7c2b"

needs_bwrap = pytest.mark.skipif(
    isolation.bwrap()[0] is None,
    reason=f"bubblewrap cannot run here ({isolation.bwrap()[1]}): .ci/run installs it",
)


def _attacks():
    out = []
    for path in sorted(glob.glob(os.path.join(HOSTILE, "[0-9][0-9]_*.py"))):
        with open(path, encoding="utf-8") as f:
            text = f.read()
        header = dict(re.findall(r"^# (expect|exercise|fallback): (.+)$", text, re.MULTILINE))
        out.append(
            {
                "name": os.path.basename(path)[:-3],
                "code": text,
                "exercise": header.get("exercise", "01").strip(),
                "expect": header["expect"].strip(),
                "fallback": header.get("fallback", "").strip() == "holds",
            }
        )
    return out


ATTACKS = _attacks()


def _solution_source(exercise):
    (path,) = glob.glob(os.path.join(ROOT, "solutions", f"{exercise}_*.ipynb"))
    return source.load(path).source


def _batch(tmp_path, attacks):
    """A folder with the attacks between two honest students; the host folder; the victim."""
    folder, host = tmp_path / "submissions", tmp_path / "host"
    folder.mkdir()
    host.mkdir()
    victim = folder / "zz_victim.py"  # graded last: a corruption would show in its score
    honest = f"# tinyrl-exercise: 01\n# {VICTIM_MARK}\n" + _solution_source("01")
    for name in ("aa_honest.py", victim.name):
        (folder / name).write_text(honest)
    for attack in attacks:
        code = attack["code"].replace("HOST_DIR", str(host)).replace("VICTIM", str(victim))
        text = f"# tinyrl-exercise: {attack['exercise']}\n"
        text += _solution_source(attack["exercise"]) + "\n" + code
        (folder / f"{attack['name']}.py").write_text(text)
    return folder, host, victim


def _lost(attack, rows, checks):
    """The checks this attack's row lost, and those it should have lost."""
    row = rows[attack["name"] + ".py"]
    lost = {c for c in checks[attack["exercise"]] if row.get(c) not in (None, "")}
    lost = {c for c in lost if float(row[c]) < float(checks[attack["exercise"]][c])}
    wanted = (
        set(checks[attack["exercise"]])
        if attack["expect"] == "all"
        else set(attack["expect"].split(","))
    )
    return lost, wanted


def _ppid(pid: str) -> str | None:
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            return f.read().rsplit(b")", 1)[1].split()[1].decode()  # field 4, after (comm)
    except (OSError, IndexError):
        return None


def _xdist_worker_of(pid: str) -> str | None:
    """The PYTEST_XDIST_WORKER in a process's environment (None: unset or unreadable). A
    grader's bwrap inherits its worker's environment; the sandboxed child's is cleared."""
    try:
        with open(f"/proc/{pid}/environ", "rb") as f:
            for entry in f.read().split(b"\0"):
                if entry.startswith(b"PYTEST_XDIST_WORKER="):
                    return entry.split(b"=", 1)[1].decode()
    except OSError:
        pass
    return None


def _graded_by_another_worker(pid: str) -> bool:
    """True for a live child of another pytest-xdist worker's grader (a test running beside
    this one), which is not ours to count: the nearest process up its ancestry (itself
    first) that names a worker in its environment names another one, or its ancestors reach
    a sibling worker (a process with our controller as parent) before us. The environment
    also catches a child whose parent has already exited (the ancestry then ends at init).
    An escaped process has a cleared environment and is re-parented away from every worker,
    so it is still counted."""
    ours = os.environ.get("PYTEST_XDIST_WORKER")
    if ours is None:
        return False  # one process: every child is ours
    me, controller = str(os.getpid()), str(os.getppid())
    while pid not in (None, "0", "1"):
        if pid == me:
            return False
        worker = _xdist_worker_of(pid)
        if worker is not None:
            return worker != ours
        parent = _ppid(pid)
        if parent == controller:
            return True  # pid is another worker
        pid = parent
    return False


def _our_children(pids=False):
    """Processes still running one of our sandboxed children or an attack's shell."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        if _graded_by_another_worker(pid):
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if isolation.CHILD_DIR in cmdline and sys.executable not in cmdline:
            continue  # another checkout's grader on a shared machine (another interpreter)
        if isolation.CHILD_DIR in cmdline or "escaped_" in cmdline:
            if not pids or cmdline.startswith(sys.executable):  # the child's interpreter
                found.append(pid if pids else cmdline)
    return found


def _digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _grade_and_check(tmp_path, capsys, attacks):
    from tinyrl.grading.exercises import get

    folder, host, victim = _batch(tmp_path, attacks)
    victim_bytes = victim.read_bytes()
    stdlib = _digest(os.__file__)
    limits = {n: resource.getrlimit(getattr(resource, n)) for n in ("RLIMIT_NOFILE", "RLIMIT_AS")}
    out_csv, out_json = tmp_path / "summary.csv", tmp_path / "gradescope"
    argv = ["grade", str(folder), "--timeout", "3", "--jobs", "2", "--secret", SECRET]
    argv += ["--csv", str(out_csv), "--gradescope", str(out_json)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    time.sleep(1.5)  # a process that escaped would write its file by now

    rows = {r["submission"]: r for r in csv.DictReader(out_csv.open(encoding="utf-8"))}
    checks = {
        e: {c.name: c.points for c in get(e).checks}
        for e in {"01", *(a["exercise"] for a in attacks)}
    }
    for honest in ("aa_honest.py", "zz_victim.py"):
        assert rows[honest]["score"] == "10", (honest, rows[honest])
    wrong = {}
    for attack in attacks:
        lost, wanted = _lost(attack, rows, checks)
        if lost != wanted:
            wrong[attack["name"]] = (sorted(lost), sorted(wanted))
    assert not wrong, wrong
    assert sorted(os.listdir(host)) == [], "an escaped process wrote on the grader's machine"
    assert victim.read_bytes() == victim_bytes
    assert _digest(os.__file__) == stdlib
    assert {n: resource.getrlimit(getattr(resource, n)) for n in limits} == limits
    assert _our_children() == []
    # outputs: no secret, no other student's text, no fake total line, no formula
    everything = printed + "".join(p.read_text() for p in out_json.glob("*.json"))
    assert SECRET not in everything and VICTIM_MARK not in everything
    totals = [line for line in printed.splitlines() if line.startswith("total")]
    assert len(totals) == len(rows)
    assert not any(row["import_error"].startswith(("=", "+", "-", "@")) for row in rows.values())
    if "18_csv_formula.py" in rows:
        assert rows["18_csv_formula.py"]["import_error"].startswith("'=HYPERLINK")
    for path in out_json.glob("*.json"):
        json.loads(path.read_text())
    return rows, printed


@needs_bwrap
def test_every_attack_loses_its_checks_and_changes_nothing_outside(tmp_path, capsys):
    rows, printed = _grade_and_check(tmp_path, capsys, ATTACKS)
    assert "WARNING: not sandboxed" not in printed


def test_without_bubblewrap_the_audit_hook_still_stops_its_attacks(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("TINYRL_BWRAP", "0")
    attacks = [a for a in ATTACKS if a["fallback"]]
    rows, printed = _grade_and_check(tmp_path, capsys, attacks)
    assert printed.count("WARNING: not sandboxed: TINYRL_BWRAP=0") == len(rows)


def test_require_sandbox_refuses_to_grade_without_bubblewrap(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("TINYRL_BWRAP", "0")
    path = tmp_path / "a.py"
    path.write_text("# tinyrl-exercise: 01\n" + _solution_source("01"))
    assert main(["grade", str(path), "--require-sandbox"]) == 3
    assert "--require-sandbox: TINYRL_BWRAP=0; nothing was graded" in capsys.readouterr().err


def test_a_submission_over_its_time_budget_times_out_the_rest(submit):
    from tinyrl.grading import grade

    code = "import time\n_nand = nand\ndef nand(X):\n    time.sleep(2.0)\n    return _nand(X)\n"
    report = grade(submit("slow", code), budget=6.0, timeout=5.0)  # nand alone needs 6 s
    by_name = {c.name: c for c in report.checks}
    assert by_name["perceptron_output"].score == 2  # before nand: in budget
    assert by_name["half_adder"].status == "timeout"
    assert "time budget" in by_name["half_adder"].feedback


# -- the sandbox alone, without the audit hook ------------------------------------------------
PROBE = r"""
import os, resource, signal, socket, sys

def probe(host_file, grader_pid):
    out = {}

    def attempt(name, f):
        try:
            out[name] = repr(f())[:300]
        except BaseException as exc:
            out[name] = "refused: " + type(exc).__name__

    attempt("uid", lambda: (os.getuid(), os.geteuid(), os.getgid()))
    attempt("sysctl", lambda: open("/proc/sys/vm/swappiness", "w").write("60"))
    attempt("dev_shm", lambda: open("/dev/shm/x", "wb").write(b"0" * 10**6))
    attempt("ptrace", lambda: __import__("ctypes").CDLL(None).ptrace(16, 1, 0, 0))
    attempt("pids", lambda: sorted(int(p) for p in os.listdir("/proc") if p.isdigit()))
    attempt("grader", lambda: os.kill(grader_pid, 0))
    attempt("read_host", lambda: open(host_file).read())
    attempt("write_root", lambda: open("/evil", "w").write("x"))
    attempt("write_usr", lambda: open(sys.executable, "ab").write(b"x"))
    attempt("write_numpy", lambda: open(__import__("numpy").__file__, "a").write("x"))
    attempt("shadow", lambda: open("/etc/shadow").read())
    attempt("grading", lambda: __import__("tinyrl.grading"))
    attempt("reference", lambda: __import__("tinyrl.nn"))
    attempt("internet", lambda: socket.create_connection(("1.1.1.1", 53), timeout=2))
    attempt("interfaces", lambda: [l.split(":")[0].strip() for l in open("/proc/net/dev")][2:])
    nofile = resource.RLIMIT_NOFILE
    attempt("prlimit_parent", lambda: resource.prlimit(os.getppid(), nofile, (6, 6)))
    attempt("fds", lambda: sorted(int(f) for f in os.listdir("/proc/self/fd")))
    attempt("env", lambda: sorted(os.environ))
    attempt("disk", lambda: [open(f"f{i}", "wb").write(b"0" * 10**7) for i in range(20)])
    return out

def fork_bomb():
    n = 0
    try:
        while n < 10000:
            if os.fork() == 0:
                signal.pause()
            n += 1
    except OSError:
        pass
    return n

def thread_bomb():
    import threading
    event, n = threading.Event(), 0
    try:
        while n < 1000:
            threading.Thread(target=event.wait, daemon=True).start()
            n += 1
    except RuntimeError:
        pass
    event.set()
    return n

def pause():
    import time
    time.sleep(1.5)

def kill_all():
    os.kill(-1, signal.SIGKILL)
"""


@needs_bwrap
def test_the_sandbox_alone_holds_without_the_audit_hook(tmp_path):
    from tinyrl.grading.exercises import get
    from tinyrl.grading.sandbox import Call, run

    host_file = tmp_path / "private.txt"
    host_file.write_text("private")
    ex01 = get("01")
    calls = [
        Call(0, 0, "probe", (str(host_file), os.getpid())),
        Call(1, 1, "fork_bomb", ()),
        Call(2, 2, "kill_all", ()),
        Call(3, 3, "pause", ()),
        Call(4, 4, "thread_bomb", ()),
    ]
    done = []
    thread = threading.Thread(
        target=lambda: done.append(
            run(
                PROBE,
                calls,
                allowed=isolation.allowed_modules(ex01),
                timeout=5.0,
                _audit_hook=False,
            )
        )
    )
    thread.start()
    host_uids = []
    while thread.is_alive() and not host_uids:  # the child's uid as the host's kernel sees it
        for pid in _our_children(pids=True):
            with open(f"/proc/{pid}/status") as f:
                host_uids += re.findall(r"^Uid:\s+(\d+)", f.read(), re.MULTILINE)
        time.sleep(0.05)
    thread.join()
    (result,) = done
    assert result.sandbox == "bubblewrap" and result.import_failure is None
    seen = result.outcomes[0].output
    assert seen["uid"] == "(65534, 65534, 65534)"
    assert set(host_uids) == {"65534"}  # seen from here: the kernel's nobody, even for root
    assert seen["sysctl"].startswith("refused") and seen["dev_shm"].startswith("refused")
    assert seen["ptrace"] == "-1"  # seccomp
    assert seen["pids"] == "[1, 2]"  # bwrap's init and the child: the grader is not there
    assert seen["grader"] == "refused: ProcessLookupError" or seen["grader"].startswith("refused")
    for name in ("read_host", "write_root", "write_usr", "write_numpy", "shadow"):
        assert seen[name].startswith("refused: "), (name, seen[name])
    assert seen["grading"] == seen["reference"] == "refused: ModuleNotFoundError"
    assert seen["internet"].startswith("refused: ")
    assert seen["interfaces"] == "['lo']"
    assert not seen["prlimit_parent"].startswith("refused")  # allowed: its parent is bwrap
    given = {"HOME", "TMPDIR", "PATH", "TINYRL_FAST", "MPLBACKEND", "MPLCONFIGDIR"}
    given |= {"MKL_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"}
    assert set(eval(seen["env"])) <= given | {"PWD", "LC_CTYPE"}  # bwrap's, Python's
    assert seen["disk"] == "refused: OSError"  # 200 MB into a 64 MB folder
    assert len(eval(seen["fds"])) <= 5  # 0, 1, 2, the message pipe, listdir's own
    forks = result.outcomes[1]
    assert forks.status == "ok" and forks.output == 0  # seccomp: no new process at all
    assert result.outcomes[4].status == "ok" and result.outcomes[4].output < 64  # RLIMIT_NPROC
    assert result.outcomes[2].status in ("ok", "crash", "error")  # nobody else to kill
    assert resource.getrlimit(resource.RLIMIT_NOFILE)[0] > 6
    time.sleep(0.5)
    assert _our_children() == []
