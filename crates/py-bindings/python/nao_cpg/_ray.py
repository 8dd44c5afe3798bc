"""What ``nao_cpg.evolve`` and ``nao_cpg.robustness`` share: their ``--ray`` options, the
connection to the cluster, and a map of chunks of work over Ray tasks."""

from __future__ import annotations

import argparse
import contextlib
import socket
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")

USAGE = """Options of this module:
  --ray ADDRESS      run as Ray tasks on the cluster at ADDRESS ('auto': the one this
                     machine belongs to or RAY_ADDRESS; 'local': start one here); default:
                     this process's threads
  --ray-chunk N      items per Ray task (default 1)
  --ray-retries N    retries of a task whose worker died (default 3)
"""


def parser() -> argparse.ArgumentParser:
    """The module's own options; the rest are the command's."""
    p = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    p.add_argument("--ray", metavar="ADDRESS")
    p.add_argument("--ray-chunk", type=int, default=1, metavar="N")
    p.add_argument("--ray-retries", type=int, default=3, metavar="N")
    return p


@dataclass(frozen=True)
class Options:
    """A module's options beyond ``--ray``'s: how they are parsed, their usage line and help."""

    add: Callable[[argparse.ArgumentParser], None]
    usage: str
    help: str


def command(name: str, argv: Sequence[str] | None, help_text: Callable[[], str],
            run: Callable[[argparse.Namespace, list[str]], None],
            options: Options | None = None) -> int:
    """The command line of ``python -m nao_cpg.<name>``: ``run(own options, the command's
    options)``; returns the exit status (2 for bad options or a failed run, named on stderr)."""
    from ._nao_cpg import NaoCpgError

    args = list(sys.argv[1:] if argv is None else argv)
    if "-h" in args or "--help" in args:
        usage = f" {options.usage}" if options else ""
        print(f"usage: python -m nao_cpg.{name} [--ray ADDRESS] [--ray-chunk N] "
              f"[--ray-retries N]{usage} [nao-cpg {name} options]\n\n{USAGE}"
              f"{options.help if options else ''}\n"
              f"The options of nao-cpg {name}:\n{help_text()}")
        return 0
    own_parser = parser()
    if options is not None:
        options.add(own_parser)
    own, rest = own_parser.parse_known_args(args)
    if (problem := check(own)) is not None:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    try:
        run(own, rest)
    except (ValueError, NaoCpgError, ClusterError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


def check(own: argparse.Namespace) -> str | None:
    """What is wrong with the module's options, if anything."""
    if own.ray_chunk < 1:
        return f"--ray-chunk must be at least 1, got {own.ray_chunk}"
    if own.ray_retries < 0:
        return f"--ray-retries must be at least 0, got {own.ray_retries}"
    return None


def stdout_to_stderr() -> contextlib.AbstractContextManager[object]:
    """Python's stdout sent to stderr: Ray prints its cluster's messages (a worker that died,
    a task retried) on the driver's stdout, which is the command's output (its JSON). The
    command's own output is printed by Rust, on the process's stdout, unaffected."""
    return contextlib.redirect_stdout(sys.stderr)


class ClusterError(Exception):
    """Ray is missing, or its cluster cannot be reached."""


def reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fails fast if `address` is HOST:PORT and nothing listens there: Ray itself would retry
    for minutes before giving up."""
    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit():
        return  # "auto", or a form Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as e:
        raise ClusterError(f"no Ray cluster at {address}: {e}") from e


def mapper(address: str, retries: int, chunk: int, spec: Any,
           work: Callable[[Any, list[T]], list[R]]) -> Callable[[list[T]], list[R]]:
    """A function that maps `work(spec, items)` over chunks of `chunk` items as Ray tasks on the
    cluster at `address` (each task retried `retries` times if its worker dies) and returns the
    results in the items' order. `spec` is put in the object store once."""
    try:
        import ray  # imported here: Ray is needed only with --ray
    except ImportError as e:
        raise ClusterError(f"--ray needs the ray package ({e}): pip install ray") from e

    if not ray.is_initialized():
        if address == "local":
            ray.init(include_dashboard=False, log_to_driver=False)
        else:
            reachable(address)
            try:
                ray.init(address=address, log_to_driver=False)
            except (ConnectionError, RuntimeError) as e:
                raise ClusterError(f"cannot connect to the Ray cluster at {address}: {e}") from e
    spec_ref = ray.put(spec)
    # A Python exception in the work is the run's error, not a crash to retry.
    task: Any = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(work)

    def run(items: list[T]) -> list[R]:
        refs = [task.remote(spec_ref, items[i : i + chunk]) for i in range(0, len(items), chunk)]
        return [r for part in ray.get(refs) for r in part]

    return run
