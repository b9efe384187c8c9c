#!/bin/sh
# hermetic.sh COMMAND [ARGS...]: runs COMMAND with its own empty HOME, XDG folders, TMPDIR and npm
# cache in a fresh temporary directory, removed afterwards; exits with COMMAND's status.
# Every test that starts an external program (Godot, Chromium, Xvfb, npm, lcsn-view) runs under it, so
# that nothing is read from or written to the user's HOME: a fresh machine, an empty HOME and a
# second run all see the same first run. Browsers make their profile under TMPDIR (here, so removed).
set -eu
base="${LCSN_HERMETIC_TMP:-${TMPDIR:-/tmp}}"
d="$(mktemp -d "$base/lcsn-hermetic-XXXXXXXX")"
cleanup() { rm -rf "$d"; }
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
mkdir -p "$d/home" "$d/config" "$d/data" "$d/cache" "$d/state" "$d/runtime" "$d/tmp"
chmod 700 "$d/runtime"
export HOME="$d/home" XDG_CONFIG_HOME="$d/config" XDG_DATA_HOME="$d/data" XDG_CACHE_HOME="$d/cache" \
       XDG_STATE_HOME="$d/state" XDG_RUNTIME_DIR="$d/runtime" TMPDIR="$d/tmp" \
       npm_config_cache="$d/cache/npm" npm_config_userconfig="$d/config/npmrc" npm_config_update_notifier=false
# The user's session bus, X authority and config search paths are not the test's.
unset DBUS_SESSION_BUS_ADDRESS XAUTHORITY
status=0
"$@" || status=$?
exit "$status"
