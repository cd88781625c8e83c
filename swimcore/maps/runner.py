"""Running the atlas's tiles: in-process, on a local process pool, or on a dask.distributed
cluster (tiles of a dying worker are submitted again; a cluster without workers gives up
after NO_WORKER_TIMEOUT_S), with a progress bar.
"""

import ast
import contextlib
import os
import sys
import time
import warnings
from pathlib import Path

#: how long a dask run waits for a worker while its cluster has none; then it gives up
#: (the finished tiles stay checkpointed, so that a resumed run goes on from them)
NO_WORKER_TIMEOUT_S = 120.0


def _check_spawn(name, workers):
    """Local worker processes are started by multiprocessing's spawn, which runs the main
    script again in each of them (as ``__mp_main__``): a script that calls the atlas
    outside an ``if __name__ == "__main__":`` block would start it again in every worker,
    which multiprocessing refuses.  A script with no such block is refused here."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if spec is not None:
        if spec.name.rpartition(".")[2] == "__main__":  # python -m package: not run again
            return
        path = spec.origin
    else:
        path = getattr(main, "__file__", None)
    if not path:  # interactive, python -c
        return
    try:
        tree = ast.parse(Path(path).read_text())
    except (OSError, SyntaxError, ValueError):
        return
    guards = ("__name__ == '__main__'", "'__main__' == __name__")
    if any(isinstance(n, ast.Compare) and ast.unparse(n) in guards for n in ast.walk(tree)):
        return
    shown = "all cores" if workers is None else workers
    raise ValueError(
        f"{name} {shown}: worker processes run {path} again (multiprocessing's "
        "spawn), so it needs its work under 'if __name__ == \"__main__\":' "
        f"(or {name} 1, in this process)"
    )


def _progress(total, initial, enabled, desc):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit="tile", leave=False)


def run_tiles(
    fn,
    tasks,
    done,
    on_result,
    client=None,
    workers=None,
    progress=True,
    desc="atlas",
    max_retries=3,
):
    """Run fn over the tasks not in ``done``; on_result(name, result) as each finishes.

    client None: ``workers`` local processes (default all cores; 0 or 1 runs in this
    process).  client a distributed.Client: its cluster.  Tiles whose worker died are
    submitted again (up to ``max_retries`` times each)."""
    todo = [n for n in tasks if n not in done]
    bar = _progress(len(tasks), len(tasks) - len(todo), progress, desc)
    workers = (os.cpu_count() or 1) if workers is None else workers
    try:
        if client is not None:
            _run_dask(fn, tasks, todo, on_result, client, bar, max_retries)
        elif workers <= 1 or len(todo) <= 1:
            for n in todo:
                on_result(n, fn(tasks[n][1]))
                if bar is not None:
                    bar.update(1)
        else:
            _run_local(fn, tasks, todo, on_result, workers, bar, max_retries)
    finally:
        if bar is not None:
            bar.close()


def _run_local(fn, tasks, todo, on_result, workers, bar, max_retries):
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    remaining = list(todo)
    broken = 0
    ctx = mp.get_context("spawn")  # no fork of a process that may hold threads
    while remaining:
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(remaining)), mp_context=ctx, initializer=_ignore_sigint
        )
        try:
            pending = {pool.submit(fn, tasks[n][1]): n for n in remaining}
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    n = pending.pop(fut)
                    try:
                        res = fut.result()
                    except BrokenProcessPool:
                        continue
                    on_result(n, res)
                    remaining.remove(n)
                    if bar is not None:
                        bar.update(1)
        except BrokenProcessPool:
            pass
        except BaseException:
            _abandon(pool)
            raise
        pool.shutdown(wait=True, cancel_futures=True)
        if remaining:
            broken += 1  # a worker process died: a new pool for the rest
            if broken > max_retries:
                raise RuntimeError(
                    f"local worker processes died {broken} times; {len(remaining)} tiles left "
                    "undone (from a script, the workers run it again: it needs its work under "
                    "'if __name__ == \"__main__\":')"
                )


def _ignore_sigint():
    """A worker process's initializer: Ctrl-C (the terminal's whole process group) is the
    main process's to handle; it stops the workers (``_abandon``), with one line."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _abandon(pool, grace_s=2.0):
    """Stop a pool now (interrupted, or failed): its workers terminated, their tiles in
    flight abandoned (the finished ones are checkpointed).  shutdown alone would let each
    worker finish its tile, and the interpreter's exit waits for them (tens of seconds)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for p in processes:
        with contextlib.suppress(OSError, ValueError):
            p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    deadline = time.monotonic() + grace_s
    for p in processes:
        with contextlib.suppress(OSError, ValueError, AssertionError):
            p.join(max(0.0, deadline - time.monotonic()))
            if p.is_alive():
                p.kill()


def _run_dask(fn, tasks, todo, on_result, client, bar, max_retries):
    from distributed import as_completed

    tries = {n: 0 for n in todo}
    futures = {}

    def submit(n):
        fut = client.submit(
            fn,
            tasks[n][1],
            key=f"atlas-{n}-{tries[n]}-{os.urandom(4).hex()}",
            pure=False,
            retries=max_retries,
        )
        futures[fut.key] = fut, n
        return fut

    ac = as_completed([submit(n) for n in todo])
    alone = None  # since when the cluster has had no worker
    try:
        while not ac.is_empty():
            if not ac.has_ready():
                alone = _no_worker_since(client, alone)
                time.sleep(0.25)
                continue
            fut = next(ac)
            _, n = futures[fut.key]
            try:
                res = fut.result(timeout=5.0)
            except TimeoutError:
                # finished, but its result is on a worker that died: the client computes
                # it again, and this loop goes on watching the workers meanwhile
                alone = _no_worker_since(client, alone)
                ac.add(fut)
                continue
            except Exception as exc:
                # KilledWorker (the tile's workers kept dying) or a lost connection:
                # compute the tile again, a bounded number of times; a genuine error in
                # the tile function is raised after the retries
                del futures[fut.key]
                tries[n] += 1
                if tries[n] > max_retries:
                    raise RuntimeError(f"tile {n} failed {tries[n]} times: {exc!r}") from exc
                ac.add(submit(n))
                continue
            del futures[fut.key]
            on_result(n, res)
            if bar is not None:
                bar.update(1)
    finally:
        if futures:  # given up or interrupted: nothing left running
            client.cancel([f for f, _ in futures.values()])


def _no_worker_since(client, since):
    """When (time.monotonic) the cluster was last seen losing its last worker; None while
    it has one.  Warns as it happens; RuntimeError after NO_WORKER_TIMEOUT_S without one."""
    if client.nthreads():
        return None
    now = time.monotonic()
    if since is None:
        warnings.warn(
            f"the dask cluster has no worker (the last one died or left): waiting "
            f"{NO_WORKER_TIMEOUT_S:g} s for one, then giving up",
            RuntimeWarning,
            stacklevel=2,
        )
        return now
    if now - since > NO_WORKER_TIMEOUT_S:
        raise RuntimeError(
            f"the dask cluster had no worker for {NO_WORKER_TIMEOUT_S:g} s: "
            "gave up (the finished tiles are checkpointed; resume goes on from "
            "them)"
        )
    return since


@contextlib.contextmanager
def _client(name, scheduler):
    """A distributed.Client for ``scheduler`` (an address, connected here and closed after,
    or a Client), None for None; ValueError naming ``name`` when it cannot connect."""
    if scheduler is None or hasattr(scheduler, "submit"):
        yield scheduler
        return
    try:
        from distributed import Client
    except ImportError:
        raise ValueError(f"{name} needs dask.distributed (pip install distributed)") from None
    try:
        client = Client(scheduler)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise ValueError(
            f"{name} {scheduler}: cannot connect ({' '.join(str(exc).split())})"
        ) from None
    try:
        yield client
    finally:
        client.close()
