"""Runs in worker processes: `run_in_workers(func, tasks, common, jobs)` yields each task's
result as it finishes.

Forked where the platform allows (the parent's imported Exudyn and numpy come for free:
measured 1.8-1.9x on 2 cores, against 1.4-1.65x with spawn). What every task shares
(`common`: the deck, its derived values, the road) goes to each worker once, not with every
task. Workers ignore Ctrl-C: the parent takes it, stops them and raises
`fidelity.interrupt.Interrupted`, so an interrupt is one interrupt however many runs are open.
"""
from __future__ import annotations

import multiprocessing
import signal
from typing import Callable, Iterator

from fidelity import interrupt

_FUNC: Callable | None = None
_COMMON = None


def _start(func, common) -> None:
    global _FUNC, _COMMON
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    interrupt.in_worker()
    _FUNC, _COMMON = func, common


def _call(task):
    return _FUNC(task, _COMMON)


def context():
    """The multiprocessing context: fork where there is one, else spawn."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def run_in_workers(func: Callable, tasks: list, common, jobs: int) -> Iterator:
    """``func(task, common)`` for every task in `jobs` worker processes, results as they come.

    `func` must be a module-level function (it is sent to the workers by name).
    """
    pool = context().Pool(min(jobs, len(tasks)), initializer=_start, initargs=(func, common))
    try:
        for result in pool.imap_unordered(_call, tasks):
            yield result
        pool.close()
    except KeyboardInterrupt:
        pool.terminate()
        raise interrupt.Interrupted("the open runs were stopped") from None
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
