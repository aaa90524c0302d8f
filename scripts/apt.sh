#!/usr/bin/env bash
# apt_install PACKAGE...: install Debian packages for the set-up scripts (sourced by them).
# On a machine whose package manager is busy (unattended upgrades, another install), apt-get
# fails at once with "Could not get lock ..." (issue 24). Here each apt-get waits for the lock it
# reports busy (dpkg's front-end lock, the package lists' lock of `apt-get update`): it tries
# again every few seconds (apt's own DPkg::Lock::Timeout bridges the first 5 s of dpkg's lock),
# up to APT_LOCK_TIMEOUT seconds (default 600), saying that it is waiting and for which lock. A
# command refused for its lock has done nothing yet, so trying again is safe.
apt_locked() {
  local timeout="${APT_LOCK_TIMEOUT:-600}" deadline output lock
  deadline=$((SECONDS + timeout))
  while :; do
    if output="$("$@" -o DPkg::Lock::Timeout=5 2>&1)"; then
      return 0
    fi
    lock="$(grep -m1 -E "Could not get lock|Unable to acquire the dpkg frontend lock|Unable to lock directory" <<<"$output" \
      | grep -o -E "/[^ ,]+" | head -n 1 | sed 's/[.]$//' || true)"
    if [ -z "$lock" ]; then
      printf '%s\n' "$output" >&2
      return 1
    fi
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "apt: ${lock} still held by another package manager after ${timeout} s; try again when it is done" >&2
      return 1
    fi
    echo "apt: another package manager holds ${lock}; waiting (up to ${timeout} s in all)"
    sleep 3
  done
}

apt_install() {
  local sudo=()
  if [ "$(id -u)" != 0 ]; then sudo=(sudo); fi
  apt_locked "${sudo[@]}" apt-get update -q
  apt_locked "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "$@"
}
