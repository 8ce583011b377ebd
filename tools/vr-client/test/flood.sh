#!/usr/bin/env bash
# The flood figure (not part of tools/test: it takes about a minute): the same real-time rig run twice,
# `forcebot rig --backend sim --vr-listen 127.0.0.1:0` on subject01 at 0.4 m/s, once without clients and once with
# vr_flood (8 clients, 10^5 messages, 127.0.0.1 only) from t = 2 s for at most 13 s; prints each run's loop overruns and step-time
# p99 (replay.json), the rig's RSS when the flood starts and after it ends, and the server's counts (vr.json).
# Usage: tools/vr-client/test/flood.sh [BUILD_DIR=build] [OUT=out/vr-flood]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
build="${1:-$top/build}"; out="${2:-$top/out/vr-flood}"
rm -rf "$out"; mkdir -p "$out"
args=(rig --backend sim --vr-listen 127.0.0.1:0 --time-scale 2.8 --cycles 6 --duration 16 --no-report)
rss() { awk '/VmRSS/ {print $2}' "/proc/$1/status"; }
figures() { python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/replay.json"))
print(f"overruns {r['overruns']}, step time median {r['step_time_median_us']:.1f} us, p99 {r['step_time_p99_us']:.1f} us, "
      f"cycles {r['cycles']}, safe stops {r['safe_stops']}")
PY
}
"$build/forcebot" "${args[@]}" --out "$out/quiet" > "$out/quiet.txt" 2>&1
echo "without clients: $(figures "$out/quiet")"

"$build/forcebot" "${args[@]}" --out "$out/flood" > "$out/flood.txt" 2>&1 &
rig=$!
for _ in $(seq 200); do [ -s "$out/flood/vr.json" ] && break; sleep 0.05; done
port=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["port"])' "$out/flood/vr.json")
sleep 2
rss0=$(rss "$rig")
"$build/control/vr/vr_flood" "$port" 100000 13 | tee "$out/vr_flood.txt"
sleep 1
rss1=$(rss "$rig")
wait "$rig" || true
echo "with the flood:  $(figures "$out/flood")"
echo "rig RSS: ${rss0} kB when the flood started, ${rss1} kB after it ended"
python3 -c 'import json,sys; print("server counts:", json.dumps(json.load(open(sys.argv[1]))["counts"]))' "$out/flood/vr.json"
