"""Another writer for the lock tests: a thread holds a target's lock as another process would
(locks are re-entrant per thread, so the test's own thread is then refused)."""

import threading
from contextlib import contextmanager

from optigait.locks import target_lock


@contextmanager
def held_elsewhere(target):
    """While inside, another thread holds ``target``'s lock."""
    taken, release = threading.Event(), threading.Event()

    def hold():
        with target_lock(target):
            taken.set()
            release.wait(10)

    thread = threading.Thread(target=hold)
    thread.start()
    try:
        assert taken.wait(10), "the other holder did not get the lock"
        yield
    finally:
        release.set()
        thread.join()
