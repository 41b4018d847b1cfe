#!/usr/bin/env bash
# Our GL ray caster against VTK's volume mappers on the same scenes, in one run (issue 13):
# incise_bench_table1 (the peer's rows only) and incise_vtk_peer under xvfb-run, then one
# line per row: our ms, theirs, and ours / theirs. Needs a build with the peer
# (VTK rendering modules present) and xvfb-run.
#   scripts/bench-vs-vtk.sh [BUILD_DIR] [--data engine,bonsai,ct] [--sizes 512] [--frames 5]
set -euo pipefail
build=${1:-build}
[[ $# -gt 0 ]] && shift
args=("$@")
peer="$build/bench/vtk_peer/incise_vtk_peer"
ours="$build/bench/incise_bench_table1"
[[ -x "$ours" ]] || { echo "bench-vs-vtk: $ours not built (ninja -C $build incise_bench_table1)" >&2; exit 1; }
[[ -x "$peer" ]] || { echo "bench-vs-vtk: $peer not built: VTK's rendering modules were not found at configure time" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "bench-vs-vtk: xvfb-run not found (apt-get install xvfb)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows="ray.none.off,ray.none.volume,ray.analytic.half-space-cut.off,ray.voxel-binary.concave-probe.off"
"$ours" --rows "$rows" --tsv "$tmp/ours.tsv" "${args[@]}" > "$tmp/ours.md"
# -noreset: the peer opens a window per row, and Xvfb resetting when the last one closes broke
# the next one's connection ("bad X server connection").
xvfb-run -a -n $((200 + $$ % 500)) -s '-screen 0 2100x2100x24 -noreset' "$peer" "${args[@]}" > "$tmp/peer.tsv"
echo "| data | size | VTK row | our row | ours ms | VTK ms | ours / VTK |"
echo "|---|---:|---|---|---:|---:|---:|"
awk -F'\t' 'NR == FNR { if (FNR > 1) ms[$1 "\t" $2 "\t" $3] = $4; next }
            FNR > 1 { k = $1 "\t" $3 "\t" $4; o = (k in ms) ? ms[k] : "";
                      printf "| %s | %s^2 | %s | %s | %s | %.1f | %s |\n", $1, $4, $2, $3,
                             (o == "" ? "-" : sprintf("%.1f", o)), $5, (o == "" ? "-" : sprintf("%.2f", o / $5)) }' \
    "$tmp/ours.tsv" "$tmp/peer.tsv"
