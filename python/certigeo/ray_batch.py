"""`certigeo batch` on a Ray cluster: the same input, result lines and resume semantics.

    python -m certigeo.ray_batch PROBLEMS.jsonl --out RESULTS.jsonl \\
        [--address ADDR] [--num-cpus N] [--time-limit S] [--shard i/N] [--chunk K]

PROBLEMS.jsonl holds one problem object per line (any "kind"); a problem is its 0-based line
number ("index").  The driver reads the indices RESULTS.jsonl already holds (cutting a torn
last line off, api::LoadFinished), sends the remaining lines of its shard to Ray tasks in small
chunks, and appends each result line as soon as its chunk returns (one flushed write per line).
Each task calls api::SolveBatchLine through certigeo._core, so the lines are the ones
`certigeo batch` writes and either tool can resume the other's output.  Killing the driver
loses at most the chunks in flight (solved again on the next run) and duplicates nothing.

Without --address a local Ray instance is started (--num-cpus workers); --address auto joins
the cluster this machine belongs to (`ray start`), ray://HOST:10001 connects through Ray Client.
The exit code is that of `certigeo batch`: 0 when every problem of the shard is certified,
1 when some are not certified, 2 when some are bad input (or a usage error), 3 when some
could not be run (their Ray task failed for good; rerun to retry them).
"""

from __future__ import annotations

import argparse
import fcntl
import os
import sys
import time
from typing import Iterator

from . import _core

_BLANK = b" \t\r"


def _read_lines(path: str) -> Iterator[tuple[int, bytes]]:
    """(index, line without its newline) for every non-blank line of the input."""
    with open(path, "rb") as f:
        for index, raw in enumerate(f):
            line = raw[:-1] if raw.endswith(b"\n") else raw
            if line.strip(_BLANK):
                yield index, line


def _solve_chunk(items: list[tuple[int, bytes]], request: dict) -> list[tuple[int, str]]:
    """Runs on a Ray worker: one result line per (index, line)."""
    from certigeo import _core as core  # imported on the worker

    return [(index, core.solve_batch_line(index, line, **request)) for index, line in items]


class _Progress:
    """Progress on stderr, at most a few lines a second, and a last line at the end."""

    def __init__(self, total: int, already: int, quiet: bool):
        self.total, self.already, self.quiet = total, already, quiet
        self.done = 0
        self.counts = {0: 0, 1: 0, 2: 0}
        self.start = time.monotonic()
        self.last = 0.0
        self.shown = -1   # self.done when the last line was printed

    def add(self, exit_code: int) -> None:
        self.done += 1
        self.counts[exit_code] = self.counts.get(exit_code, 0) + 1
        now = time.monotonic()
        if now - self.last >= 0.5 or self.done == self.total:
            self.last = now
            self.show()

    def show(self) -> None:
        if self.quiet or self.shown == self.done:
            return
        self.shown = self.done
        elapsed = time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("inf")
        print(f"ray_batch: {self.done}/{self.total} solved this run ({self.already} already done)"
              f", certified {self.counts[0]}, uncertified {self.counts[1]}, bad input "
              f"{self.counts[2]}; {rate:.2f}/s, eta {eta:.0f} s", file=sys.stderr, flush=True)


def _parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python -m certigeo.ray_batch",
        description="Solve a JSON-lines batch of certigeo problems on Ray (resumable).")
    p.add_argument("problems", help="input: one problem object per line")
    p.add_argument("--out", required=True, help="output: result lines, appended (resumable)")
    p.add_argument("--address", default=None,
                   help="Ray cluster: 'auto' (the local `ray start` cluster) or "
                        "ray://HOST:10001 (Ray Client); default: start a local instance")
    p.add_argument("--num-cpus", type=int, default=None,
                   help="CPUs of the local Ray instance (default: all); ignored with --address")
    p.add_argument("--time-limit", type=float, default=0.0, help="per problem, seconds (0 = none)")
    p.add_argument("--solver-threads", type=int, default=1,
                   help="threads inside one solve (default 1: Ray runs one task per CPU; "
                        "as `certigeo batch --solver-threads`)")
    p.add_argument("--seed", type=int, default=0, help="seed of the incumbent search")
    p.add_argument("--no-lmi", action="store_true", help="drop the structural LMI")
    p.add_argument("--no-scale-bounds", action="store_true",
                   help="similarity: no pairwise scale-interval bounds")
    p.add_argument("--formulation", default="per_point", choices=["per_point", "faithful"])
    p.add_argument("--shard", default="0/1", help="i/N: solve the lines with index %% N == i")
    p.add_argument("--chunk", type=int, default=4, help="lines per Ray task")
    p.add_argument("--max-in-flight", type=int, default=0,
                   help="tasks submitted at once (default: 4 per cluster CPU)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    args = p.parse_args(argv)
    if args.chunk < 1:
        p.error("--chunk must be >= 1")
    if args.time_limit < 0 or args.solver_threads < 0 or args.seed < 0:
        p.error("--time-limit, --solver-threads and --seed must be >= 0")
    if args.num_cpus is not None and args.num_cpus < 1:
        p.error("--num-cpus must be >= 1")
    try:
        args.shard_index, args.shard_count = _core.parse_shard(args.shard)
    except ValueError as e:
        p.error(str(e))
    return args


def _init_ray(args: argparse.Namespace):
    try:
        import ray
    except ImportError:
        print("ray_batch: Ray is not installed (pip install 'ray[client]')", file=sys.stderr)
        raise SystemExit(2)
    if ray.is_initialized():  # a caller (e.g. a test) already connected
        return ray, False
    quiet: dict = {"logging_level": "WARNING", "log_to_driver": False}
    if args.address:  # an existing cluster: its resources and dashboard are its own
        ray.init(address=args.address, **quiet)
    else:
        # A private instance ("local": never a `ray start` cluster found on this machine),
        # listening on loopback only.
        ray.init(address="local", num_cpus=args.num_cpus, include_dashboard=False,
                 _node_ip_address="127.0.0.1", **quiet)
    return ray, True


def _lock_output(path: str):
    """The exclusive flock `certigeo batch` also takes: two runs on one output file would
    solve the same lines twice.  Returns the open handle (hold it for the run) or None."""
    handle = open(path, "ab")
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        handle.close()
        return None
    return handle


def run(argv: list[str] | None = None) -> int:
    args = _parse_args(argv)
    try:
        lock = _lock_output(args.out)
    except OSError as e:
        print(f"ray_batch: {e}", file=sys.stderr)
        return 2
    if lock is None:
        print(f"ray_batch: another batch is writing {args.out}", file=sys.stderr)
        return 2
    try:
        return _run_locked(args)
    finally:
        lock.close()


def _run_locked(args) -> int:
    try:
        finished_list, exit_codes = _core.load_finished(args.out)
    except OSError as e:
        print(f"ray_batch: {e}", file=sys.stderr)
        return 2
    finished = set(finished_list)
    try:
        all_lines = [(i, line) for i, line in _read_lines(args.problems)
                     if i % args.shard_count == args.shard_index]
    except OSError as e:
        print(f"ray_batch: cannot read {args.problems}: {e}", file=sys.stderr)
        return 2
    todo = [(i, line) for i, line in all_lines if i not in finished]
    shard_indices = {i for i, _ in all_lines}
    already = len(shard_indices & finished)
    progress = _Progress(len(todo), already, args.quiet)
    if not args.quiet:
        print(f"ray_batch: {len(all_lines)} problems in shard {args.shard}, {already} already in "
              f"{args.out}, {len(todo)} to solve", file=sys.stderr, flush=True)

    failed = 0
    if todo:
        ray, owns_ray = _init_ray(args)
        try:
            failed = _dispatch(ray, args, todo, exit_codes, progress)
        finally:
            if owns_ray:
                ray.shutdown()
    progress.show()   # the final count, unless just printed
    codes = [exit_codes.get(i, 3) for i in shard_indices]
    if failed:
        print(f"ray_batch: {failed} problems could not be run (rerun to retry them)",
              file=sys.stderr)
    return max(codes, default=0)


def _dispatch(ray, args, todo, exit_codes, progress) -> int:
    """Submits the chunks, keeps a bounded number in flight, appends lines as they return."""
    import json

    remote = ray.remote(num_cpus=1, max_retries=3)(_solve_chunk)
    request = {"time_limit_s": args.time_limit, "threads": args.solver_threads, "seed": args.seed,
               "no_lmi": args.no_lmi, "no_scale_bounds": args.no_scale_bounds,
               "formulation": args.formulation}
    chunks = [todo[k:k + args.chunk] for k in range(0, len(todo), args.chunk)]
    limit = args.max_in_flight
    if limit <= 0:
        cpus = int(ray.cluster_resources().get("CPU", 1)) or 1
        limit = 4 * cpus
    pending: dict = {}
    next_chunk = 0
    failed = 0
    with open(args.out, "ab") as out:
        while next_chunk < len(chunks) or pending:
            while next_chunk < len(chunks) and len(pending) < limit:
                ref = remote.remote(chunks[next_chunk], request)
                pending[ref] = chunks[next_chunk]
                next_chunk += 1
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                chunk = pending.pop(ref)
                try:
                    lines = ray.get(ref)
                except Exception as e:  # a worker died for good; the lines stay unfinished
                    failed += len(chunk)
                    print(f"ray_batch: lines {[i for i, _ in chunk]} failed: {e}",
                          file=sys.stderr, flush=True)
                    continue
                for index, text in lines:
                    # One write per line: a kill leaves at most a torn last line, which the
                    # next run cuts off (LoadFinished) and solves again.
                    out.write(text.encode("utf-8") + b"\n")
                    out.flush()
                    code = json.loads(text).get("exit_code", 2)
                    exit_codes[index] = code
                    progress.add(code)
    return failed


def main() -> None:
    raise SystemExit(run())


if __name__ == "__main__":
    main()
