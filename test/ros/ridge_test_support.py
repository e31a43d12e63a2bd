"""Helpers shared by the node's rostest scripts (imported from the scripts' own directory)."""
import time


def wait_until(condition, timeout_s, poll_s=0.1):
    """Polls condition() until it is true or timeout_s of wall time have passed; its last value."""
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        if condition():
            return True
        time.sleep(poll_s)
    return condition()
