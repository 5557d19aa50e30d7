"""python -m certigeo.ray_batch on a local Ray instance: output, sharding, resume, kill -9."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from certigeo import _core
from conftest import CLI, DATA, ROOT, colmap_tracks, load, without_times

try:
    import ray
except ImportError as e:  # the only reason these tests may skip
    pytest.skip(f"Ray tests need `import ray` (pip install 'ray[client]'): {e}",
                allow_module_level=True)

from certigeo import ray_batch


def _variants(problem: dict, keys: tuple[str, ...], count: int, keep: int, rng) -> list[dict]:
    """`count` problems made of random subsets of `keep` rows of the matched arrays `keys`."""
    n = len(problem[keys[0]])
    out = []
    for _ in range(count):
        rows = np.sort(rng.choice(n, size=keep, replace=False))
        p = {k: v for k, v in problem.items() if k != "truth"}
        for k in keys:
            p[k] = [problem[k][i] for i in rows]
        out.append(p)
    return out


def problem_lines(slow: int = 0) -> list[str]:
    """A batch of every kind, with the cases a batch must survive (blank, malformed, invalid)."""
    rng = np.random.default_rng(7)
    sim = load(DATA / "similarity" / "synthetic_n50_o75.json")
    rel = load(DATA / "relative_pose" / "synthetic_n8_o15.json")
    ab = load(DATA / "absolute_pose" / "synthetic_n40_o45.json")
    tri = colmap_tracks(DATA / "triangulation" / "maupertuis_300", min_views=3)
    problems = _variants(sim, ("source", "target"), 4, 40, rng)
    problems += [dict(rel, id=f"rel{k}") for k in range(2)]
    problems += _variants(ab, ("points", "pixels"), 1 + slow, 36, rng)
    problems += [{k: v for k, v in t.items() if k != "colmap_xyz"} for t in tri[:3]]
    lines = [json.dumps(dict(p, id=p.get("id", f"p{k}"))) for k, p in enumerate(problems)]
    lines.insert(3, "")                                   # blank: skipped, keeps numbering
    lines.insert(5, '{"kind": "similarity", "source": [')  # malformed JSON
    lines.insert(7, json.dumps(dict(sim, epsilon=-1.0, id="bad")))  # invalid problem
    return lines


def write_problems(path, lines) -> None:
    path.write_text("\n".join(lines) + "\n")


def reference(lines: list[str]) -> dict[int, dict]:
    """index -> the result line solved in this process through the same binding."""
    return {i: json.loads(_core.solve_batch_line(i, line, threads=1))
            for i, line in enumerate(lines) if line.strip()}


def read_results(path) -> list[dict]:
    text = path.read_text()
    assert text == "" or text.endswith("\n")
    return [json.loads(l) for l in text.splitlines() if l.strip()]


def assert_complete(results: list[dict], ref: dict[int, dict]) -> None:
    indices = [r["index"] for r in results]
    assert sorted(indices) == sorted(ref), "every problem exactly once"
    for r in results:
        assert without_times(r) == without_times(ref[r["index"]]), r["index"]


@pytest.fixture(scope="module")
def local_ray():
    ray.init(address="local", num_cpus=2, include_dashboard=False, logging_level="WARNING", log_to_driver=False,
             _node_ip_address="127.0.0.1")
    yield ray
    ray.shutdown()


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    d = tmp_path_factory.mktemp("batch")
    lines = problem_lines()
    write_problems(d / "problems.jsonl", lines)
    return d / "problems.jsonl", lines, reference(lines)


def test_full_run(local_ray, batch, tmp_path):
    problems, lines, ref = batch
    out = tmp_path / "out.jsonl"
    code = ray_batch.run([str(problems), "--out", str(out), "--chunk", "2", "-q"])
    results = read_results(out)
    assert_complete(results, ref)
    by_index = {r["index"]: r for r in results}
    assert by_index[5]["outcome"] == "bad_input" and by_index[5]["error"]
    assert by_index[7]["outcome"] == "bad_input" and by_index[7]["id"] == "bad"
    assert 3 not in by_index                             # the blank line
    assert by_index[0]["outcome"] == "certified" and by_index[0]["result"]["status"] == "optimal"
    assert code == 2                                     # some lines are bad input
    # A rerun finds everything done and changes nothing.
    before = out.read_bytes()
    assert ray_batch.run([str(problems), "--out", str(out), "-q"]) == 2
    assert out.read_bytes() == before


def test_shards_partition_the_batch(local_ray, batch, tmp_path):
    problems, lines, ref = batch
    out = tmp_path / "out.jsonl"
    for shard in ("0/3", "2/3"):
        ray_batch.run([str(problems), "--out", str(out), "--shard", shard, "--chunk", "1", "-q"])
    got = sorted(r["index"] for r in read_results(out))
    assert got == sorted(i for i in ref if i % 3 != 1)
    ray_batch.run([str(problems), "--out", str(out), "--shard", "1/3", "-q"])
    assert_complete(read_results(out), ref)


def test_resume_after_a_torn_line(local_ray, batch, tmp_path):
    problems, lines, ref = batch
    out = tmp_path / "out.jsonl"
    first = [json.dumps(ref[i], separators=(",", ":")) for i in (0, 1, 2)]
    torn = json.dumps(ref[4])[:25]                      # a write cut short by a kill
    out.write_text("\n".join(first) + "\n" + torn)
    ray_batch.run([str(problems), "--out", str(out), "-q"])
    results = read_results(out)
    assert_complete(results, ref)
    assert [r["index"] for r in results[:3]] == [0, 1, 2]  # the finished lines were kept


def test_refuses_a_foreign_output_file(batch, tmp_path):
    problems, _, _ = batch
    out = tmp_path / "out.jsonl"
    out.write_text("not a result line\n")
    assert ray_batch.run([str(problems), "--out", str(out), "-q"]) == 2
    assert out.read_text() == "not a result line\n"


def test_bad_shard_is_a_usage_error(batch, tmp_path):
    problems, _, _ = batch
    with pytest.raises(SystemExit) as e:
        ray_batch.run([str(problems), "--out", str(tmp_path / "o"), "--shard", "3/3"])
    assert e.value.code == 2


def _runner(problems, out, *extra) -> subprocess.Popen:
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen(
        [sys.executable, "-m", "certigeo.ray_batch", str(problems), "--out", str(out),
         "--num-cpus", "2", "--chunk", "1", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)


def _reap_session(pid: int) -> None:
    """Ends what the killed driver left behind: its local Ray instance's agents outlive a
    kill -9 of the driver for a while.  Only the session this test started (start_new_session:
    its group id is the driver's pid) is signalled."""
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.killpg(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.5)
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def test_kill_and_resume(tmp_path):
    """kill -9 of the driver mid-run, then a rerun: nothing lost, nothing duplicated."""
    lines = problem_lines(slow=6)   # 7 absolute-pose solves of ~1-3 s each
    problems = tmp_path / "problems.jsonl"
    write_problems(problems, lines)
    ref = reference(lines)
    out = tmp_path / "out.jsonl"

    proc = _runner(problems, out)
    deadline = time.monotonic() + 240
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists() and out.read_bytes().count(b"\n") >= 8:
                break
            time.sleep(0.05)
        assert proc.poll() is None, ("the runner finished before it could be killed: "
                                     + proc.stderr.read().decode()[-2000:])
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        _reap_session(proc.pid)
    partial = read_results(out) if out.read_text().endswith("\n") else None
    done_before = out.read_bytes().count(b"\n")
    assert 8 <= done_before < len(ref), "killed mid-run"
    if partial is not None:
        assert len({r["index"] for r in partial}) == len(partial)

    proc = _runner(problems, out)
    stdout, stderr = proc.communicate(timeout=600)
    assert proc.returncode == 2, stderr.decode()[-2000:]          # bad-input lines inside
    assert f"{done_before} already in" in stderr.decode()
    assert_complete(read_results(out), ref)


def test_same_lines_as_certigeo_batch(local_ray, batch, tmp_path):
    """`certigeo batch` and the Ray runner write the same lines (timings aside)."""
    if not CLI.exists():
        pytest.skip(f"{CLI} not built")
    help_ = subprocess.run([str(CLI), "--help"], capture_output=True, text=True).stdout
    if not any(line.split()[:1] == ["batch"] for line in help_.splitlines()):
        pytest.skip(f"{CLI} has no `batch` command yet")
    problems, lines, ref = batch
    cli_out = tmp_path / "cli.jsonl"
    cli = subprocess.run([str(CLI), "batch", str(problems), "--out", str(cli_out), "-q",
                          "--solver-threads", "1"], capture_output=True, timeout=600)
    ray_out = tmp_path / "ray.jsonl"
    code = ray_batch.run([str(problems), "--out", str(ray_out), "-q", "--solver-threads", "1"])
    assert code == cli.returncode == 2
    a = {r["index"]: without_times(r) for r in read_results(cli_out)}
    b = {r["index"]: without_times(r) for r in read_results(ray_out)}
    assert len(a) == len(ref) and a == b
    # Each tool resumes the other's file: a half CLI, half Ray output is complete and exact.
    mixed = tmp_path / "mixed.jsonl"
    mixed.write_text("".join(l + "\n" for l in cli_out.read_text().splitlines()[:5]))
    ray_batch.run([str(problems), "--out", str(mixed), "-q"])
    assert_complete(read_results(mixed), ref)
    cli_resumed = tmp_path / "cli_resumed.jsonl"
    cli_resumed.write_text("".join(l + "\n" for l in ray_out.read_text().splitlines()[:5]))
    subprocess.run([str(CLI), "batch", str(problems), "--out", str(cli_resumed), "-q",
                    "--solver-threads", "1"], capture_output=True, timeout=600)
    assert_complete(read_results(cli_resumed), ref)


def test_refuses_an_output_file_another_batch_is_writing(tmp_path):
    # `certigeo batch` and the Ray runner take the same exclusive flock on the output: two runs
    # on one file would solve the same lines twice.
    import fcntl
    problems = tmp_path / "problems.jsonl"
    problems.write_text(json.dumps(load(DATA / "similarity/synthetic_n50_o75.json")) + "\n")
    out = tmp_path / "out.jsonl"
    with open(out, "ab") as holder:
        fcntl.flock(holder.fileno(), fcntl.LOCK_EX)
        assert ray_batch.run([str(problems), "--out", str(out)]) == 2
        if CLI.exists():
            r = subprocess.run([str(CLI), "batch", str(problems), "--out", str(out), "-q"],
                               capture_output=True, text=True)
            assert r.returncode == 2
            assert "another batch is writing" in r.stderr
    assert out.read_text() == ""
