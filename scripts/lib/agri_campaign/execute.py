"""One run of a campaign: its own network namespace (or master port), ROS_HOME and run folder, its
wall-time limit, what it cost (CPU-seconds, peak memory, disk) and an honest status.

Statuses: success (report.json says so), failed (a report without success: the mission failed),
timeout (the limit ended it), crashed (it ended without a readable report), interrupted (the campaign
was stopped: not an attempt). Every status but success carries a reason and the log's last lines.
"""
import os
import pathlib
import re
import shutil
import signal
import socket
import subprocess
import time
import uuid

from . import REPO, read_json, write_atomic, write_json_atomic

SUPERVISOR = REPO / "scripts/lib/supervise_launch"
# Kept with every run whatever `keep` says: what the run was, how it went.
ALWAYS_KEPT = {"run.json", "report.json", "report.md", "mission.json"}
KEPT_FILES = {"log": ["launch.log"], "ground_truth": ["ground_truth.csv"], "bag": ["mission.bag"], "dataset": ["dataset"]}
TOKEN_VAR = "AGRI_FLY_CAMPAIGN_RUN"
# After SIGINT the supervisor needs roslaunch's own shutdown (up to ~15 s) plus its SIGINT/SIGTERM
# rounds (10 s each) to end everything; then the whole group gets SIGKILL.
STOP_GRACE_S = float(os.environ.get("AGRI_FLY_CAMPAIGN_STOP_GRACE_S", "45"))
LOG_TAIL_LINES = 25


def ros_environment():
    """The environment of the built workspace (its devel/setup.bash), on loopback."""
    workspace = pathlib.Path(os.environ.get("AGRI_FLY_WORKSPACE", REPO / ".workspace"))
    setup = workspace / "devel/setup.bash"
    if not setup.exists():
        raise RuntimeError(f"{setup}: missing (build first: scripts/setup)")
    out = subprocess.run(["bash", "-c", f"set +u; source '{setup}'; env -0"], capture_output=True, check=True).stdout
    env = dict(line.split("=", 1) for line in out.decode().split("\0") if "=" in line)
    env.update(ROS_HOSTNAME="127.0.0.1", ROS_IP="127.0.0.1", PATH="/usr/bin:" + env.get("PATH", ""))
    # As scripts/run: roscpp's XML-RPC servers (rosout's too) stay on the advertised loopback
    # address, also where a run gets only its own port and no network namespace.
    env["LD_PRELOAD"] = " ".join(filter(None, ["libagri_fly_bind_advertised.so", env.get("LD_PRELOAD", "")]))
    env.pop("DISPLAY", None)
    return env


ISOLATION_COMMANDS = {
    # Own network (loopback only, port 11311 free) and own PID namespace: when its first process (the
    # supervisor) dies, however, the kernel ends everything in it.
    "netns+pidns": ["unshare", "--net", "--pid", "--fork", "--kill-child", "--mount-proc"],
    "netns": ["unshare", "--net"],
    "port": [],
}


def isolation_available():
    """The strongest isolation this machine allows (root or user namespaces), else a port per run;
    $AGRI_FLY_CAMPAIGN_ISOLATION asks for a weaker one (netns, port)."""
    asked = os.environ.get("AGRI_FLY_CAMPAIGN_ISOLATION", "netns+pidns")
    if asked not in ISOLATION_COMMANDS:
        raise RuntimeError(f"AGRI_FLY_CAMPAIGN_ISOLATION: '{asked}': one of {', '.join(ISOLATION_COMMANDS)}")
    names = list(ISOLATION_COMMANDS)
    for name in names[names.index(asked):-1]:
        try:
            probe = subprocess.run(ISOLATION_COMMANDS[name] + ["true"], capture_output=True, timeout=20)
            if probe.returncode == 0:
                return name
        except (OSError, subprocess.TimeoutExpired):
            pass
    return "port"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def processes_with(token):
    """Pids of live processes whose environment carries token (every process of one run)."""
    needle = f"{TOKEN_VAR}={token}".encode() + b"\0"
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/environ", "rb") as f:
                if needle in f.read() + b"\0":
                    found.append(int(entry))
        except OSError:
            continue
    return found


def rss_bytes(pids):
    page = os.sysconf("SC_PAGE_SIZE")
    total = 0
    for pid in pids:
        try:
            with open(f"/proc/{pid}/statm") as f:
                total += int(f.read().split()[1]) * page
        except (OSError, IndexError, ValueError):
            continue
    return total


def disk_bytes(path):
    total = 0
    for root, _, files in os.walk(path):
        for name in files:
            try:
                total += os.lstat(os.path.join(root, name)).st_size
            except OSError:
                pass
    return total


def log_tail(path, lines=LOG_TAIL_LINES):
    """The last lines of a log, without the terminal's colour codes."""
    try:
        text = pathlib.Path(path).read_text(errors="replace")
    except OSError:
        return ""
    text = re.sub(r"\x1b\[[0-9;]*m", "", text)
    return "\n".join(text.splitlines()[-lines:])[-6000:]


def should_run(run, record, spec):
    """Whether a run still has to fly: never finished, interrupted, from an older campaign file, or
    failed in a way the file retries and attempts left."""
    if record is None or record.get("digest") != run["digest"] or record.get("status") == "interrupted":
        return True
    if record.get("status") == "success":
        return False
    return record.get("status") in spec["retry_on"] and record.get("attempts", 1) < 1 + spec["retries"]


def _prepare(run_dir, run):
    """Empties the run folder of an earlier attempt (its record stays) and writes the run's mission."""
    run_dir.mkdir(parents=True, exist_ok=True)
    for entry in run_dir.iterdir():
        if entry.name == "run.json":
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            entry.unlink(missing_ok=True)
    if run["mission_text"] is not None:
        write_atomic(run_dir / "mission.json", run["mission_text"])
        return run_dir / "mission.json"
    return pathlib.Path(run["mission_source"]) if run["mission_source"] else None


def _prune(run_dir, keep):
    kept = set(ALWAYS_KEPT)
    for output in keep:
        kept.update(KEPT_FILES.get(output, []))
    for entry in run_dir.iterdir():
        if entry.name in kept:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            entry.unlink(missing_ok=True)


def _end(proc, token, stop_grace_s):
    """Ends a run's processes: SIGINT to the supervisor (it stops roslaunch in order, the mission
    manager writes its report), SIGKILL to its group after stop_grace_s, then to any straggler."""
    try:
        os.killpg(proc.pid, signal.SIGINT)
    except ProcessLookupError:
        pass
    deadline = time.monotonic() + stop_grace_s
    while time.monotonic() < deadline:
        if _reap(proc) is not None:
            break
        time.sleep(0.2)
    else:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    for pid in processes_with(token):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    # SIGKILL is delivered asynchronously: wait (2 s at most) until the killed are gone, so that
    # only what outlives the whole stop counts as left over, not what it has just killed.
    deadline = time.monotonic() + 2.0
    while processes_with(token) and time.monotonic() < deadline:
        time.sleep(0.05)


def _reap(proc):
    """(status, rusage) once proc has exited, else None."""
    if getattr(proc, "_campaign_result", None) is not None:
        return proc._campaign_result
    try:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
    except ChildProcessError:
        proc._campaign_result = (0, None)
        return proc._campaign_result
    if pid == 0:
        return None
    proc.returncode = os.waitstatus_to_exitcode(status)
    proc._campaign_result = (proc.returncode, usage)
    return proc._campaign_result


def run_one(campaign_dir, spec, run, env, isolation, stop, time_limit_s=None):
    """Flies one run into campaign_dir/runs/<id>; returns its record (also in run.json there).
    stop: a threading.Event; when it is set the run is ended and recorded as interrupted."""
    run_dir = campaign_dir / "runs" / run["id"]
    previous = read_json(run_dir / "run.json")
    if previous is not None and previous.get("digest") != run["digest"]:
        previous = dict(previous, history=previous.get("history", []) + [
            {"status": previous.get("status"), "note": "campaign file changed since"}], attempts=0)
    mission = _prepare(run_dir, run)
    token = uuid.uuid4().hex
    port = 11311 if isolation.startswith("netns") else free_port()
    env = dict(env, ROS_HOME=str(run_dir / "ros_home"), AGRI_FLY_RUN_ROOT=str(run_dir),
               ROS_MASTER_URI=f"http://127.0.0.1:{port}", PYTHONUNBUFFERED="1", **{TOKEN_VAR: token})
    args = list(run["args"]) + ([f"mission:={mission}"] if mission else [])
    # AGRI_FLY_CAMPAIGN_LAUNCHER: a stand-in for roslaunch with the same arguments (the tests of the
    # orchestration: resume, retries, time limits, Ctrl-C).
    roslaunch = os.environ.get("AGRI_FLY_CAMPAIGN_LAUNCHER", "roslaunch")
    launch = [str(SUPERVISOR), "/dev/null", "--", roslaunch, "-p", str(port), "agri_fly", spec["launch"],
              f"run_dir:={run_dir}", *args]
    if isolation.startswith("netns"):
        cmd = ISOLATION_COMMANDS[isolation] + ["bash", "-c", 'ip link set lo up && exec "$@"', "bash", *launch]
    else:
        cmd = launch
    if shutil.which("setpriv"):
        # The campaign killed outright (SIGKILL, OOM) kills the run with it: its PID namespace ends.
        # A campaign killed between the fork and setpriv's prctl would leave the run orphaned, with
        # no parent-death signal to come: once the signal is armed, the run checks that its parent is
        # still the campaign (else it has been re-parented) before it starts anything.
        cmd = ["setpriv", "--pdeathsig", "KILL", "bash", "-c", 'if [ "$PPID" != "$0" ]; then exit 70; fi; exec "$@"',
               str(os.getpid())] + cmd
    limit = time_limit_s or spec["time_limit_s"]
    started = time.time()
    write_json_atomic(run_dir / "running.json", {"started": started, "host": socket.gethostname(),
                                                 "pid": os.getpid(), "time_limit_s": limit})
    begin = time.monotonic()
    timed_out = interrupted = False
    peak_rss = 0
    with open(run_dir / "launch.log", "wb") as log:
        proc = subprocess.Popen(cmd, env=env, cwd=run_dir, stdin=subprocess.DEVNULL, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
    next_sample = 0.0
    try:
        while _reap(proc) is None:
            now = time.monotonic()
            if now >= next_sample:
                peak_rss = max(peak_rss, rss_bytes(processes_with(token)))
                next_sample = now + 2.0
            if now - begin > limit:
                timed_out = True
                _end(proc, token, STOP_GRACE_S)
                break
            if stop.is_set():
                interrupted = True
                _end(proc, token, STOP_GRACE_S)
                break
            time.sleep(0.25)
    except BaseException:
        _end(proc, token, 5.0)
        raise
    while _reap(proc) is None:  # the group was killed: collect its status
        time.sleep(0.1)
    exit_code, usage = _reap(proc)
    wall = time.monotonic() - begin
    leftovers = processes_with(token)
    for pid in leftovers:  # nothing of the run outlives it (a node that escaped the supervisor)
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    report = read_json(run_dir / "report.json")
    tail = log_tail(run_dir / "launch.log")
    if interrupted:
        status, reason = "interrupted", "the campaign was stopped (Ctrl-C or SIGTERM) during this run"
    elif timed_out:
        status, reason = "timeout", f"still running after the time limit of {limit:g} s; ended"
    elif isinstance(report, dict):
        status = "success" if report.get("success") is True else "failed"
        reason = "" if status == "success" else f"{report.get('end_reason', '?')}: {report.get('reason', '')}"
    else:
        status = "crashed"
        reason = (f"ended (exit status {exit_code}) without a readable report.json"
                  if (run_dir / "report.json").exists() else f"ended (exit status {exit_code}) without report.json")
    attempts = (previous or {}).get("attempts", 0) + (0 if interrupted else 1)
    history = (previous or {}).get("history", [])
    if previous is not None and previous.get("status"):
        history = history + [{k: previous.get(k) for k in ("status", "reason", "wall_s", "ended", "host")}]
    record = {
        "id": run["id"], "digest": run["digest"], "status": status, "reason": reason, "attempts": attempts,
        "factors": run["factors"], "columns": run["columns"], "command": launch[3:], "isolation": isolation,
        "host": socket.gethostname(), "started": started, "ended": time.time(), "wall_s": round(wall, 2),
        "cpu_s": round(usage.ru_utime + usage.ru_stime, 2) if usage else None,
        "max_process_rss_mb": round(usage.ru_maxrss / 1024.0, 1) if usage else None,
        "peak_rss_mb": round(peak_rss / 2**20, 1), "exit_code": exit_code, "leftover_processes": len(leftovers),
        "log_tail": "" if status == "success" else tail, "history": history[-10:],
    }
    keep = spec["keep"] + ([] if status == "success" else ["log"])
    _prune(run_dir, keep)
    record["disk_mb"] = round(disk_bytes(run_dir) / 1e6, 3)
    write_json_atomic(run_dir / "run.json", record)
    (run_dir / "running.json").unlink(missing_ok=True)
    return record
