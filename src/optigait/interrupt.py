"""Ctrl-C (and, for the command line, SIGTERM) as a clean stop: a request that long steps
inside CasADi's C++ and the compilers' waits turn into a KeyboardInterrupt raised from Python,
so that every ``finally`` runs (compilers stopped, temporary folders removed, nothing
half-written)."""

from __future__ import annotations

import os
import signal
import sys
import threading
from contextlib import contextmanager
from typing import Iterator

_interrupt = threading.Event()


def _defer(signum, frame):
    _interrupt.set()


def interrupt_requested() -> bool:
    return _interrupt.is_set()


@contextmanager
def deferred_interrupt():
    """Ctrl-C inside the block only sets a flag: ``check_interrupt`` (called between build
    steps), the IPOPT callback and the end of the block turn it into a KeyboardInterrupt
    raised from Python. Raised at once, it would land inside CasADi's C++ (building the NLP,
    IPOPT), which swallows it or turns it into a SystemError. Only the main thread can own
    signal handlers; elsewhere, and inside an outer block, this only passes through."""
    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGINT) is _defer:
        yield
        return
    _interrupt.clear()
    previous = signal.signal(signal.SIGINT, _defer)
    try:
        yield
        check_interrupt()
    finally:
        signal.signal(signal.SIGINT, previous)
        _interrupt.clear()


def check_interrupt() -> None:
    if _interrupt.is_set():
        raise KeyboardInterrupt


def _as_ctrl_c(signum, frame):
    """SIGTERM handled as SIGINT is at this moment: deferred inside ``deferred_interrupt``,
    else a KeyboardInterrupt (also where SIGINT is ignored, as in a background job: a TERM
    must still stop)."""
    handler = signal.getsignal(signal.SIGINT)
    if not callable(handler):  # SIG_IGN or SIG_DFL
        raise KeyboardInterrupt
    handler(signal.SIGINT, frame)  # Python's default handler raises KeyboardInterrupt


@contextmanager
def sigterm_as_ctrl_c() -> Iterator[None]:
    """SIGTERM's default action ends the process at once, without the ``finally`` blocks: the
    compilers it started would keep running and their build folders stay behind. Inside this
    block it stops the process as Ctrl-C does (main thread only; elsewhere this passes through)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _as_ctrl_c)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


# A test hook, never set in use: with OPTIGAIT_TEST_HOLD=<name>, the hold point of that name
# says "hold: <name>" on standard error and waits until Ctrl-C is requested (at most
# HOLD_TIMEOUT_S), so that a test signals inside a build or a solve whatever the machine's speed.
HOLD_ENV = "OPTIGAIT_TEST_HOLD"
HOLD_TIMEOUT_S = 300.0


def hold_point(name: str) -> None:
    if os.environ.get(HOLD_ENV) != name:
        return
    sys.stderr.write(f"hold: {name}\n")
    sys.stderr.flush()
    _interrupt.wait(HOLD_TIMEOUT_S)
