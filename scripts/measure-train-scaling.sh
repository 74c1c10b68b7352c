#!/usr/bin/env bash
# How Train's wall time and peak memory grow with the demonstrations: `embody lbd train DIR --k
# auto` (the panel's Train with its defaults; AFTER with ARGS too) on seeded synthetic grab-and-place sets
# of N demonstrations (written once by `embody lbd demo --out`), peak memory by /usr/bin/time -v.
# BEFORE and AFTER (two embody binaries) run in turn, REPEATS times each, so both see the same
# load; every run is one CSV line: binary,demos,wall_s,peak_mb,cpu_s,k,load.
#   scripts/measure-train-scaling.sh BEFORE AFTER "8 16 32 64" REPEATS OUT.csv [ARGS...]
# BEFORE may be `-` to time AFTER alone (for sizes the old code takes minutes on).
set -eu
before=$1 after=$2 sizes=$3 repeats=$4 out=$5
shift 5
sets=${EMBODY_SCALING_SETS:-/tmp/embody-scaling}
mkdir -p "$sets"
for n in $sizes; do
    [ -d "$sets/$n/demos" ] ||
        "$after" lbd demo --demos "$n" --k 6 --no-loo --trials 1 --out "$sets/$n" > /dev/null
done
[ -s "$out" ] || echo "binary,demos,wall_s,peak_mb,cpu_s,k,load" > "$out"
run() { # label binary n [args]
    local log model
    log=$(mktemp) model=$(mktemp --suffix .json)
    /usr/bin/time -v "$2" lbd train "$sets/$3/demos" --k auto --out "$model" "${@:4}" \
        > "$log.out" 2> "$log"
    awk -v b="$1" -v n="$3" -v k="$(awk '/^K = /{print $3}' "$log.out")" \
        -v load="$(cut -d' ' -f1 /proc/loadavg)" -F': ' '
        /Elapsed \(wall/ {split($2, t, ":"); wall = t[1] * 60 + t[2]}
        /User time/ {cpu += $2} /System time/ {cpu += $2}
        /Maximum resident/ {mb = $2 / 1024}
        END {printf "%s,%d,%.2f,%.0f,%.2f,%s,%s\n", b, n, wall, mb, cpu, k, load}' "$log" |
        tee -a "$out"
    rm -f "$log" "$log.out" "$model"
}
args=("$@")
for _ in $(seq "$repeats"); do
    for n in $sizes; do
        [ "$before" = - ] || run before "$before" "$n"
        run after "$after" "$n" "${args[@]}"
    done
done
