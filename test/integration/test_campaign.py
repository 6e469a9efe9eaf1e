"""Campaigns (scripts/campaign, docs/campaigns.md): bad campaign files are refused with the file and
key named and nothing written; the orchestration (resume, retries, time limits, Ctrl-C, a killed
campaign) with a stand-in roslaunch; real short flights on the local backend with 2 workers and on a
real one-node SLURM cluster the test starts itself; results.csv and summary.md against the reports."""
import csv
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from conftest import REPO

sys.path.insert(0, str(REPO / "scripts/lib"))
from agri_campaign import spec as campaign_spec  # noqa: E402
from agri_campaign.results import wilson  # noqa: E402

CAMPAIGN = REPO / "scripts/campaign"
FAKE = REPO / "test/fixtures/campaign/fake_roslaunch"
HOP = REPO / "test/fixtures/missions/bench_hop.json"
AISLE = REPO / "test/fixtures/scenes/bench_aisle.yaml"
NAV = {"cameras": "[front]", "collect_data": False}


def write(path, data):
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def campaign(env, *args, timeout=900):
    return subprocess.run([str(CAMPAIGN), *map(str, args)], env=dict(env, AGRI_FLY_SKIP_SETUP="1"),
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def results(out):
    with open(out / "results.csv") as f:
        return {r["run_id"]: r for r in csv.DictReader(f)}


def processes_of(path):
    """Live processes whose command line or environment names path (a campaign's runs carry its
    folder in ROS_HOME and run_dir:=)."""
    found = []
    needle = str(path).encode()
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f"/proc/{entry}/environ", "rb") as f:
                environ = f.read()
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmdline = f.read()
            with open(f"/proc/{entry}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                    continue
        except OSError:
            continue
        if needle in environ or needle in cmdline:
            found.append(f"{entry}: " + cmdline.replace(b"\0", b" ").decode(errors="replace")[:200])
    return found


@pytest.fixture
def fake_env(ros_env, tmp_path):
    """The stand-in roslaunch; FAKE_CALLS counts its starts."""
    return dict(ros_env, AGRI_FLY_CAMPAIGN_LAUNCHER=str(FAKE), FAKE_CALLS=str(tmp_path / "calls"),
                AGRI_FLY_CAMPAIGN_STOP_GRACE_S="1.5")


def calls(tmp_path):
    path = tmp_path / "calls"
    lines = path.read_text().split() if path.exists() else []
    return {name: lines.count(name) for name in lines}


def fake_campaign(tmp_path, seeds, **extra):
    data = {"name": "fake", "time_limit_s": 30, "args": dict(NAV), "grid": {"mission": str(HOP), "seed": seeds}}
    data.update(extra)
    return write(tmp_path / "fake.yaml", data)


# --- campaign files -------------------------------------------------------------------------------

BAD = [
    ({"name": "x", "gird": {"seed": [1]}}, "gird: unknown key; did you mean 'grid'?"),
    ({"name": "x", "grid": {"mission": str(HOP), "sped": [1]}}, "grid.sped: unknown key; did you mean 'speed'?"),
    ({"grid": {"mission": str(HOP)}}, "name: required"),
    ({"name": "x", "grid": {"mission": "config/missions/nope.json"}}, "grid.mission: 'config/missions/nope.json' not found"),
    ({"name": "x", "grid": {"mission": str(HOP), "seed": {"first": 1, "count": 0}}}, "grid.seed.count: must be >= 1"),
    ({"name": "x", "grid": {"mission": str(HOP), "speed": [2, -1]}}, "grid.speed[1]: must be >= 0.01, got -1"),
    ({"name": "x", "args": {"camera": "[front]"}, "grid": {"mission": str(HOP)}},
     "args.camera: not an argument of the launch file; did you mean 'cameras'?"),
    ({"name": "x", "args": {"seed": 3}, "grid": {"mission": str(HOP)}}, "args.seed: use the factor `seed`"),
    ({"name": "x", "keep": ["bag"], "args": {"record": False}, "grid": {"mission": str(HOP)}},
     "args.record: keep lists 'bag', which needs record:=true"),
    ({"name": "x", "keep": ["video"], "grid": {"mission": str(HOP)}}, "keep: must be a list of report, log"),
    ({"name": "x", "runs": [{"seed": 1, "speed": 2}]}, "runs[0].speed: overrides the mission's max_speed_mps: needs a mission"),
    ({"name": "x", "grid": {"mission": str(HOP), "planner": "warp"}}, "grid.planner: 'warp': no launch/planners/warp.launch"),
    ({"name": "x", "time_limit_s": "soon", "grid": {"mission": str(HOP)}}, "time_limit_s: must be a number"),
    ({"name": "x", "slurm": {"cpus": 4}, "grid": {"mission": str(HOP)}}, "slurm.cpus: unknown key; did you mean 'cpus_per_task'?"),
    ({"name": "x", "runs": [{"mission": str(HOP), "seed": 1}, {"mission": str(HOP), "seed": 1}]},
     "runs[1]: run 'bench_hop__seed-1' is listed twice"),
    ({"name": "x", "launch": "walnut_demo.launch", "grid": {"mission": str(HOP)}},
     "grid.mission: walnut_demo.launch takes no 'mission' argument"),
    ("name: x\ngrid: [unclosed\n", "not YAML"),
]


@pytest.mark.parametrize("data,message", BAD, ids=[m.split(":")[0] for _, m in BAD])
def test_bad_campaign_file_is_refused_naming_file_and_key(ros_env, tmp_path, data, message):
    path = write(tmp_path / "bad.yaml", data)
    result = campaign(ros_env, "run", path, "--out", tmp_path / "out")
    assert result.returncode == 2, result.stdout + result.stderr
    assert f"{path}: {message}" in result.stderr, result.stderr
    assert not (tmp_path / "out").exists()  # nothing half-written


def test_every_error_of_a_file_at_once(ros_env, tmp_path):
    path = write(tmp_path / "bad.yaml", {"grid": {"mission": str(HOP), "seed": [1, "two"]}, "retries": -1})
    result = campaign(ros_env, "run", path, "--out", tmp_path / "out")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines == [f"{path}: name: required (the campaign's name, also its default folder)",
                     f"{path}: retries: must be >= 0, got -1",
                     f"{path}: grid.seed[1]: must be an integer, got 'two'"], lines


def test_shipped_campaign_files_expand_to_their_runs():
    smoke = campaign_spec.load(REPO / "config/campaigns/smoke.yaml")
    assert len(smoke["runs"]) == 4
    bench = campaign_spec.load(REPO / "config/campaigns/bench_mission.yaml")
    assert len(bench["runs"]) == 60 and len({r["id"] for r in bench["runs"]}) == 60
    assert {(r["columns"]["speed"], r["columns"]["seed"]) for r in bench["runs"]} == \
        {(s, n) for s in (1.0, 2.0, 3.0) for n in range(1, 21)}
    run = bench["runs"][0]
    assert json.loads(run["mission_text"])["max_speed_mps"] == run["columns"]["speed"]
    assert {"cameras:=[front]", "collect_data:=false", "scene:=almond_orchard"} <= set(run["args"])
    autonomy = campaign_spec.load(REPO / "config/campaigns/autonomy.yaml")
    assert len(autonomy["runs"]) == 98
    wind = campaign_spec.load(REPO / "config/campaigns/wind.yaml")  # 3 missions x 4 speeds x 2 directions x 2 seeds
    assert len(wind["runs"]) == 48
    assert {(r["columns"]["wind_speed_mps"], r["columns"]["wind_direction_deg"]) for r in wind["runs"]} == \
        {(s, d) for s in ("0", "3", "6", "9") for d in ("0", "90")}
    sensors = campaign_spec.load(REPO / "config/campaigns/sensors.yaml")  # 2 missions x 2 depths x 2 GPS x 5 seeds
    assert len(sensors["runs"]) == 40 and len({r["id"] for r in sensors["runs"]}) == 40
    assert {(r["columns"]["depth_preset"], r["columns"]["canopy_gps"]) for r in sensors["runs"]} == \
        {(d, g) for d in ("ground_truth", "d455") for g in ("false", "true")}


def test_keep_sets_the_launch_arguments_it_needs(tmp_path):
    path = write(tmp_path / "c.yaml", {"name": "k", "keep": ["bag", "dataset"],
                                       "grid": {"mission": str(HOP), "planner": ["depth_planner", "straight_line"],
                                                "args": {"nodelets": [True, False]}}})
    runs = campaign_spec.load(path)["runs"]
    assert len(runs) == 4 and len({r["id"] for r in runs}) == 4
    for run in runs:
        assert {"record:=true", "collect_data:=true", "scene:=bench_aisle"} <= set(run["args"])
        assert run["mission_text"] is None  # no speed override: the mission file itself
    assert {(r["columns"]["planner"], r["columns"]["nodelets"]) for r in runs} == \
        {(p, n) for p in ("depth_planner", "straight_line") for n in ("true", "false")}


def test_shipped_autonomy_missions_are_what_bench_autonomy_writes(tmp_path):
    result = subprocess.run([str(REPO / "scripts/bench_autonomy"), "--list", "--out", str(tmp_path)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    written = {p.name: p.read_text() for p in (tmp_path / "missions").glob("*.json")}
    shipped = {p.name: p.read_text() for p in (REPO / "config/missions/autonomy").glob("*.json")}
    assert written == shipped


def test_wilson_interval_is_the_inverted_score_test():
    z = 1.959964
    for k, n in ((0, 10), (10, 10), (3, 7), (19, 20), (1, 1), (50, 100)):
        lo, hi = wilson(k, n)
        # Brute force: the p whose score test does not reject k successes in n at 95 %.
        inside = [i / 100000 for i in range(100001)
                  if abs(k / n - i / 100000) <= z * math.sqrt(i / 100000 * (1 - i / 100000) / n) + 1e-12]
        assert abs(lo - inside[0]) < 2e-5 and abs(hi - inside[-1]) < 2e-5, (k, n, lo, hi, inside[0], inside[-1])
    assert wilson(0, 10)[1] == pytest.approx(z * z / (10 + z * z))  # closed form at 0 successes


# --- orchestration, with a stand-in roslaunch -------------------------------------------------------

def test_ctrl_c_leaves_no_process_and_a_rerun_flies_only_the_rest(fake_env, tmp_path):
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, [1, 2, 3])
    env = dict(fake_env, FAKE_BEHAVIOUR=json.dumps({"1": "slow", "2": "slow", "3": "slow"}))
    proc = subprocess.Popen([str(CAMPAIGN), "run", str(path), "--workers", "2", "--out", str(out)],
                            env=dict(env, AGRI_FLY_SKIP_SETUP="1"), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    deadline = time.time() + 60
    while sum(calls(tmp_path).values()) < 2 and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(1.0)  # the stand-ins have started their detached grandchildren
    proc.send_signal(signal.SIGINT)
    output = proc.communicate(timeout=60)[0]
    assert proc.returncode == 130, output
    assert processes_of(out) == []
    rows = results(out)
    assert sorted(r["status"] for r in rows.values()) == ["interrupted", "interrupted", "pending"], output
    assert not list(out.rglob("*.tmp")), list(out.rglob("*.tmp"))
    assert "3 not run yet" in (out / "summary.md").read_text().splitlines()[-1]
    before = calls(tmp_path)
    result = campaign(dict(fake_env, FAKE_BEHAVIOUR="{}"), "run", path, "--workers", "2", "--out", out)
    assert result.returncode == 0, result.stdout + result.stderr
    rows = results(out)
    assert all(r["status"] == "success" and r["attempts"] == "1" for r in rows.values()), rows
    after = calls(tmp_path)
    assert sum(after.values()) - sum(before.values()) == 3  # each run once more: none finished before
    assert (out / "summary.md").read_text().splitlines()[-1] == \
        "campaign fake: 3/3 succeeded, 0 failed, 0 timed out, 0 crashed, 0 not run yet"


def test_a_killed_campaign_resumes_with_nothing_run_twice_and_nothing_lost(fake_env, tmp_path):
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, {"first": 1, "count": 6})
    env = dict(fake_env, FAKE_SLEEP_S="1.5", AGRI_FLY_SKIP_SETUP="1")
    proc = subprocess.Popen([str(CAMPAIGN), "run", str(path), "--workers", "2", "--out", str(out)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:
        done = [p for p in (out / "runs").glob("*/run.json")] if (out / "runs").exists() else []
        if len(done) >= 2:
            break
        time.sleep(0.1)
    proc.kill()  # SIGKILL: no chance to clean up; the runs' parent-death signal ends them
    proc.wait()
    # Nothing kills them but the kernel (the signal, then the PID namespace's end): give a loaded
    # machine a few seconds for that.
    deadline = time.time() + 10.0
    while processes_of(out) and time.time() < deadline:
        time.sleep(0.2)
    assert processes_of(out) == []
    finished = {p.parent.name for p in (out / "runs").glob("*/run.json")}
    assert 2 <= len(finished) < 6
    result = campaign(env, "run", path, "--workers", "2", "--out", out)
    assert result.returncode == 0, result.stdout + result.stderr
    n = calls(tmp_path)
    rows = results(out)
    assert len(rows) == 6 and all(r["status"] == "success" for r in rows.values()), rows
    assert all(n[rid] == 1 for rid in finished), n  # finished before the kill: not flown again
    assert all(n[rid] in (1, 2) for rid in rows), n  # killed mid-run: flown again once


def test_statuses_are_honest_and_retries_stop_at_the_limit(fake_env, tmp_path):
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, [1, 2, 3, 4], time_limit_s=3, retries=1, retry_on=["timeout", "crashed"])
    env = dict(fake_env, FAKE_BEHAVIOUR=json.dumps({"2": "fail", "3": "crash", "4": "hang"}))
    first = campaign(env, "run", path, "--workers", "2", "--out", out)
    assert first.returncode == 1, first.stdout + first.stderr
    rows = results(out)
    status = {rid.split("seed-")[1]: r for rid, r in rows.items()}
    assert {k: r["status"] for k, r in status.items()} == {"1": "success", "2": "failed", "3": "crashed", "4": "timeout"}
    assert [r["success"] for r in rows.values()].count("1") == 1
    assert status["2"]["reason"] == "collision: hit a bench" and status["2"]["collisions"] == "1"
    assert "without report.json" in status["3"]["reason"]
    assert "time limit of 3 s" in status["4"]["reason"]
    summary = (out / "summary.md").read_text()
    assert "segmentation fault (pretend)" in summary  # the crashed run's log tail
    assert summary.splitlines()[-1] == "campaign fake: 1/4 succeeded, 1 failed, 1 timed out, 1 crashed, 0 not run yet"
    run_json = json.loads((out / "runs/bench_hop__seed-4/run.json").read_text())
    assert run_json["leftover_processes"] == 0 and "fake_roslaunch: seed 4: hang" in run_json["log_tail"]
    assert processes_of(out) == []
    # Rerun: the crashed and the timed-out runs again (retries: 1), not the success, not the failure.
    campaign(env, "run", path, "--workers", "2", "--out", out)
    assert calls(tmp_path) == {"bench_hop__seed-1": 1, "bench_hop__seed-2": 1, "bench_hop__seed-3": 2,
                               "bench_hop__seed-4": 2}
    assert results(out)["bench_hop__seed-3"]["attempts"] == "2"
    # Attempts used up: a third run flies nothing.
    third = campaign(env, "run", path, "--out", out)
    assert "0 to fly" in third.stdout and sum(calls(tmp_path).values()) == 6
    status_out = campaign(env, "status", out)
    assert "4 runs: 1 success, 1 failed, 1 timeout, 1 crashed" in status_out.stdout, status_out.stdout


@pytest.mark.parametrize("isolation", ["netns", "port"])
def test_weaker_isolation_still_ends_every_process_of_a_run(fake_env, tmp_path, isolation):
    # Without a PID namespace, SIGKILL to the run's group leaves what started a session of its own
    # (roslaunch's nodes do): the sweep by the run's token ends it.
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, [1, 2], time_limit_s=2)
    env = dict(fake_env, FAKE_BEHAVIOUR=json.dumps({"1": "hang"}), AGRI_FLY_CAMPAIGN_ISOLATION=isolation)
    result = campaign(env, "run", path, "--workers", "2", "--out", out)
    assert f"isolation: {isolation};" in result.stdout
    assert {r["status"] for r in results(out).values()} == {"timeout", "success"}
    assert processes_of(out) == []
    ports = {json.loads(p.read_text())["command"][2] for p in out.glob("runs/*/run.json")}
    assert ports == {"11311"} if isolation == "netns" else (len(ports) == 2 and "11311" not in ports)


def test_report_merges_the_runs_datasets_with_unique_ids(fake_env, tmp_path):
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, [1, 2], keep=["dataset"], args={"cameras": "[front]"})
    assert campaign(fake_env, "run", path, "--workers", "2", "--out", out).returncode == 0
    # Each run's dataset numbers its images and annotations from 1 (what the renderer's merge writes).
    for seed in (1, 2):
        d = out / f"runs/bench_hop__seed-{seed}/dataset"
        (d / "images").mkdir(parents=True)
        cats = [{"id": 1, "name": "almond", "supercategory": "fruit"}, {"id": 2, "name": "trunk", "supercategory": "plant"}]
        if seed == 2:
            cats.reverse()
            cats = [dict(c, id=i + 1) for i, c in enumerate(cats)]
        images = [{"id": i, "file_name": f"images/left_{i}.png", "depth_file": f"depth/left_{i}.png"} for i in (1, 2)]
        anns = [{"id": 1, "image_id": 1, "category_id": 1}, {"id": 2, "image_id": 2, "category_id": 2},
                {"id": 3, "image_id": 2, "category_id": 1}]
        (d / "annotations.json").write_text(json.dumps({"images": images, "annotations": anns, "categories": cats}))
        (d / "camera_poses.json").write_text(json.dumps({"frames": [{"image_id": i, "file_name": f"images/left_{i}.png"}
                                                                    for i in (1, 2)]}))
    result = campaign(fake_env, "report", out)
    assert result.returncode == 0, result.stderr
    merged = json.loads((out / "annotations.json").read_text())
    ids = [i["id"] for i in merged["images"]]
    assert sorted(ids) == [1, 2, 3, 4]
    assert sorted(a["id"] for a in merged["annotations"]) == [1, 2, 3, 4, 5, 6]
    by_id = {i["id"]: i for i in merged["images"]}
    names = {c["id"]: c["name"] for c in merged["categories"]}
    assert sorted(names.values()) == ["almond", "trunk"]
    for seed in (1, 2):  # every annotation still on its own image, with its own category name
        run_images = {i["id"] for i in merged["images"] if i["run_id"] == f"bench_hop__seed-{seed}"}
        anns = sorted((a for a in merged["annotations"] if a["image_id"] in run_images), key=lambda a: a["id"])
        original = {1: "almond", 2: "trunk"} if seed == 1 else {1: "trunk", 2: "almond"}
        assert [names[a["category_id"]] for a in anns] == [original[1], original[2], original[1]]
        assert [by_id[a["image_id"]]["file_name"].rsplit("_", 1)[1] for a in anns] == ["1.png", "2.png", "2.png"]
    assert all((out / i["file_name"]).parent.is_dir() for i in merged["images"])  # paths relative to the folder
    poses = json.loads((out / "camera_poses.json").read_text())["frames"]
    assert sorted(p["image_id"] for p in poses) == [1, 2, 3, 4]
    assert "| 1 | 1 | 1 | 100 % | 21-100 % |" in (out / "report.md").read_text()


def test_bench_autonomy_flies_its_cases_through_the_campaign_tool(fake_env, tmp_path):
    result = subprocess.run([str(REPO / "scripts/bench_autonomy"), "--scenes", "vineyard", "--kinds", "corridor,lowest",
                             "--seeds", "1", "--out", str(tmp_path / "bench"), "--", "planner:=straight_line"],
                            env=dict(fake_env, AGRI_FLY_SKIP_SETUP="1"), capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip().splitlines()[-1] == "bench_autonomy: 100.0 % success, 0 collisions over 2 runs"
    spec = yaml.safe_load((tmp_path / "bench/campaign.yaml").read_text())
    assert spec["grid"]["planner"] == "straight_line"
    run = json.loads((tmp_path / "bench/campaign/runs/vineyard__corridor__planner-straight_line__seed-1/run.json")
                     .read_text())
    assert "planner:=straight_line" in run["command"] and "scene:=vineyard" in run["command"]


# --- real flights ---------------------------------------------------------------------------------

def check_against_reports(out, rows):
    """Every row says what its run's report.json says."""
    for rid, row in rows.items():
        report_path = out / "runs" / rid / "report.json"
        if row["status"] == "crashed":
            assert not report_path.exists() and row["success"] == "0"
            continue
        report = json.loads(report_path.read_text())
        assert row["success"] == str(int(report["success"])) and (row["status"] == "success") == report["success"]
        assert float(row["min_clearance_m"]) == pytest.approx(report["min_clearance_m"])
        assert float(row["duration_s"]) == pytest.approx(report["duration_s"])
        assert row["end_reason"] == report["end_reason"]
        assert float(row["cpu_s"]) > 0 and float(row["peak_rss_mb"]) > 0


def test_local_backend_flies_two_at_once(ros_env, tmp_path):
    out = tmp_path / "out"
    path = write(tmp_path / "local.yaml", {"name": "local", "time_limit_s": 600, "keep": ["report", "ground_truth"],
                                           "args": dict(NAV), "grid": {"mission": str(HOP), "scene": str(AISLE),
                                                                       "seed": [1, 2]}})
    result = campaign(ros_env, "run", path, "--workers", "2", "--out", out)
    assert result.returncode == 0, result.stdout + result.stderr
    rows = results(out)
    assert len(rows) == 2
    check_against_reports(out, rows)
    spans = [json.loads((out / "runs" / rid / "run.json").read_text()) for rid in rows]
    assert max(s["started"] for s in spans) < min(s["ended"] for s in spans)  # flown side by side
    assert all((out / "runs" / rid / "ground_truth.csv").stat().st_size > 0 for rid in rows)  # kept
    assert not any((out / "runs" / rid / "ros_home").exists() for rid in rows)  # not kept
    assert processes_of(out) == []
    assert (out / "summary.md").read_text().splitlines()[-1] == \
        "campaign local: 2/2 succeeded, 0 failed, 0 timed out, 0 crashed, 0 not run yet"


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A one-node SLURM cluster for this module's SLURM tests; they fail, not skip, if it cannot start."""
    if os.geteuid() != 0:
        pytest.skip("the SLURM tests start slurmd and a network namespace of their own: they need root")
    from slurm_cluster import Cluster, ClusterError
    # Three tasks at once on two cores: a lockstep run leaves a core partly idle while its nodes take turns.
    c = Cluster(tmp_path_factory.mktemp("cluster"), cpus=3, mem_mb=8000)
    try:
        try:
            c.start()
        except ClusterError as e:
            pytest.fail(f"the SLURM daemons did not start, so the SLURM backend is untested: {e}")
        yield c
    finally:
        c.stop()
        assert processes_of(c.dir) == []


def submit(cluster, env, path, out):
    """Submits through --backend slurm; returns the submission's job ids (jobs.json) and the output."""
    env = dict(env, SLURM_CONF=str(cluster.dir / "slurm.conf"), AGRI_FLY_SKIP_SETUP="1")
    submitted = subprocess.run(cluster.command(str(CAMPAIGN), "run", str(path), "--backend", "slurm", "--out",
                                               str(out)), env=env, capture_output=True, text=True, timeout=120)
    assert submitted.returncode == 0, submitted.stdout + submitted.stderr
    jobs = json.loads((out / "slurm/jobs.json").read_text())["submissions"][-1]
    assert f"job array {jobs['array_jobs'][0]}" in submitted.stdout
    assert f"aggregation job {jobs['aggregate_job']} (afterany)" in submitted.stdout
    return jobs, env


def test_slurm_task_killed_outright_is_recorded_as_crashed(cluster, fake_env, tmp_path):
    # SIGKILL to a task (a node that fails, the OOM killer) leaves its run without a record: the
    # aggregation job, which runs after the array however it ended, records it with the task's log.
    out = tmp_path / "out"
    path = fake_campaign(tmp_path, [1, 2], slurm={"cpus_per_task": 1, "mem_mb": 500})
    jobs, env = submit(cluster, dict(fake_env, FAKE_BEHAVIOUR=json.dumps({"2": "slow"})), path, out)
    array = jobs["array_jobs"][0]
    deadline = time.time() + 120
    running = out / "runs/bench_hop__seed-2/running.json"
    while (calls(tmp_path).get("bench_hop__seed-2", 0) == 0 or not running.exists()) and time.time() < deadline:
        time.sleep(0.3)
    # (scancel, even with --signal=KILL, sends SIGTERM first: the task then records the run as
    # interrupted. SIGKILL straight to the task's process is what an OOM kill or a dying node does.)
    os.kill(json.loads(running.read_text())["pid"], signal.SIGKILL)
    assert cluster.wait_idle(jobs["array_jobs"] + [jobs["aggregate_job"]], 300), cluster.run("squeue").stdout
    rows = results(out)
    assert rows["bench_hop__seed-1"]["status"] == "success"
    lost = rows["bench_hop__seed-2"]
    assert lost["status"] == "crashed" and f"SLURM task {array}_1 ended without a result" in lost["reason"], lost
    assert processes_of(out) == []
    status = subprocess.run(cluster.command(str(CAMPAIGN), "status", str(out)), env=env, capture_output=True,
                            text=True, timeout=60)
    assert "2 runs: 1 success, 1 crashed" in status.stdout, status.stdout


def test_slurm_backend_on_a_real_one_node_cluster(cluster, ros_env, tmp_path):
    bad = json.loads(HOP.read_text())
    bad["time_limit_s"] = 2  # ends in flight: a failed mission with its report
    (tmp_path / "too_short.json").write_text(json.dumps(bad))
    out = tmp_path / "out"
    path = write(tmp_path / "slurm.yaml", {
        "name": "on_slurm", "time_limit_s": 600, "args": dict(NAV), "retries": 0,
        "grid": {"mission": str(HOP), "scene": str(AISLE), "seed": {"first": 1, "count": 5}},
        "runs": [{"mission": str(tmp_path / "too_short.json"), "scene": str(AISLE), "seed": 1}],
        "slurm": {"cpus_per_task": 1, "mem_mb": 2000, "time_margin_s": 120}})
    jobs, env = submit(cluster, ros_env, path, out)
    assert cluster.wait_idle(jobs["array_jobs"] + [jobs["aggregate_job"]], 1500), cluster.run("squeue").stdout
    status = subprocess.run(cluster.command(str(CAMPAIGN), "status", str(out)), env=env, capture_output=True,
                            text=True, timeout=60)
    assert "squeue: none queued" in status.stdout and "6 runs: 5 success, 1 failed" in status.stdout, status.stdout
    rows = results(out)
    assert len(rows) == 6
    check_against_reports(out, rows)
    failed = rows["too_short__scene-bench_aisle__seed-1"]
    assert failed["status"] == "failed" and failed["end_reason"] == "time_limit"
    summary = (out / "summary.md").read_text()
    assert "- `too_short__scene-bench_aisle__seed-1`: failed (attempts 1): time_limit: time limit of 2 s reached" in summary
    assert summary.splitlines()[-1] == "campaign on_slurm: 5/6 succeeded, 1 failed, 0 timed out, 0 crashed, 0 not run yet"
    aggregate_log = (out / "slurm/logs" / f"aggregate-{jobs['aggregate_job']}.out").read_text()
    assert aggregate_log.strip().splitlines()[-1] == summary.splitlines()[-1]  # written by the aggregation job
    assert processes_of(out) == []
