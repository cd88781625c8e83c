"""A time bound for test calls that could hang (shared by the validation and fuzz suites)."""

import signal
from contextlib import contextmanager


@contextmanager
def time_limit(seconds):
    """Fail (instead of hanging) when the block runs longer than ``seconds``."""

    def boom(signum, frame):
        raise TimeoutError(f"still running after {seconds} s (a hang?)")

    old = signal.signal(signal.SIGALRM, boom)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
