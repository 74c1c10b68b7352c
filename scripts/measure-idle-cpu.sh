#!/usr/bin/env bash
# The idle workstation's CPU, by thread: EMBODY (default target/release/embody) in a 1600x1000
# window under Xvfb (Debian's xvfb) on its built-in simulated Baxter, nothing else done; CPU
# seconds per wall second of each thread name over 30 s, after 20 s to settle. Arguments go to
# the workstation (e.g. --camera-fps 0). Runs in a fresh HOME, so no stored choices apply.
set -eu
E=${EMBODY:-$(dirname "$0")/../target/release/embody}
E=$(realpath "$E")
work=$(mktemp -d)
export HOME=$work XDG_RUNTIME_DIR=$work
cd "$work"
Xvfb :77 -screen 0 1600x1000x24 >/dev/null 2>&1 & xvfb=$!
sleep 2
DISPLAY=:77 "$E" "$@" > log 2>&1 & app=$!
sleep 20
# CPU ticks (user + system) summed per thread name.
ticks() {
    for t in /proc/$app/task/*; do
        echo "$(tr ' ' _ < "$t/comm") $(awk '{print $14 + $15}' "$t/stat")"
    done | awk '{a[$1] += $2} END {for (k in a) print k, a[k]}' | sort
}
ticks > a; t0=$(date +%s.%N)
sleep 30
ticks > b; t1=$(date +%s.%N)
kill $app; wait $app 2>/dev/null || true
kill $xvfb
join a b | awk -v hz="$(getconf CLK_TCK)" -v wall="$(echo "$t1 - $t0" | bc -l)" '
    {d = ($3 - $2) / hz / wall; total += d; if (d > 0.005) printf "%-24s %.3f\n", $1, d}
    END {printf "%-24s %.3f\n", "total", total}'
