"""The set-up scripts on a busy machine (issue 24, item 4): while another package manager holds
dpkg's front-end lock, scripts/apt.sh (which setup_system.sh and setup_cross.sh use for every
apt-get) waits for it, says so, and goes on once it is free; it gives up with a sentence after
APT_LOCK_TIMEOUT seconds. The lock is held here exactly as dpkg and apt hold it: an fcntl
write lock on /var/lib/dpkg/lock-frontend (apt-pkg's GetLock, dpkg's lock-frontend protocol).
The package asked for is one every Debian machine has (`hostname`), so nothing changes."""

import fcntl
import os
import pathlib
import shutil
import subprocess
import threading
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
LOCK = "/var/lib/dpkg/lock-frontend"

pytestmark = pytest.mark.skipif(
    shutil.which("apt-get") is None or os.geteuid() != 0,
    reason="needs Debian's apt-get and root (as the set-up scripts do in CI)",
)


def hold_lock(seconds, held, release=None):
    """Hold the lock for `seconds`, or until `release` is set."""
    fd = os.open(LOCK, os.O_RDWR | os.O_CREAT, 0o640)
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX)
        held.set()
        (release or threading.Event()).wait(seconds)
    finally:
        os.close(fd)


def install_hostname(timeout):
    script = f'source "{ROOT}/scripts/apt.sh"; APT_LOCK_TIMEOUT={timeout} apt_locked apt-get install -y -q hostname'
    start = time.monotonic()
    done = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=timeout + 120)
    return done, time.monotonic() - start


def test_apt_waits_for_a_busy_package_manager_and_says_so():
    held = threading.Event()
    holder = threading.Thread(target=hold_lock, args=(7, held))
    holder.start()
    held.wait(10)
    done, elapsed = install_hostname(timeout=120)
    holder.join()
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"another package manager holds {LOCK}; waiting" in done.stdout, done.stdout + done.stderr
    assert elapsed >= 6, f"returned after {elapsed:.1f} s while the lock was held 7 s"


def test_apt_gives_up_after_the_timeout_with_a_sentence():
    held = threading.Event()
    release = threading.Event()
    holder = threading.Thread(target=hold_lock, args=(25, held, release))
    holder.start()
    held.wait(10)
    done, elapsed = install_hostname(timeout=6)
    release.set()
    holder.join()
    assert done.returncode != 0
    assert f"{LOCK} still held by another package manager after 6 s" in done.stderr, done.stdout + done.stderr
    assert elapsed < 24, f"waited {elapsed:.1f} s with a 6 s timeout"
