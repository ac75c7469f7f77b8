"""Waiting for something another thread does, with a deadline (device tests)."""
import time


def wait_for(condition, timeout: float = 2.0, interval: float = 0.002) -> bool:
    """Poll `condition()` until it is true (True) or `timeout` seconds pass (False)."""
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            return False
        time.sleep(interval)
    return True
