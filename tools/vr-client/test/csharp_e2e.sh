#!/usr/bin/env bash
# The Unity-ready C# client (tools/vr-client/unity/ForceBotVrClient.cs) against the real server: compiles it with
# Mono's mcs, starts `forcebot rig --backend sim --vr-listen 127.0.0.1:0` (subject01 at 0.4 m/s), runs
# ForceBotVrClientTest (latency, rate, motion, a refused terrain, stop -> vr_stop), and checks that the rig's run
# ended in the safe stop the client asked for (replay.json stop_cause vr: the first stop's cause, whatever latched
# after it, e.g. vr_link_lost once the client has gone; exit 3).
# Usage: csharp_e2e.sh FORCEBOT OUT_DIR
set -euo pipefail
forcebot="$1"; out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rm -rf "$out"; mkdir -p "$out"
mcs -warnaserror+ -out:"$out/ForceBotVrClientTest.exe" -r:System.Runtime.Serialization.dll \
  "$here/unity/ForceBotVrClient.cs" "$here/unity/ForceBotVrClientTest.cs"
"$forcebot" rig --backend sim --vr-listen 127.0.0.1:0 --time-scale 2.8 --cycles 4 --duration 10 --out "$out/rig" \
  --no-report > "$out/rig.txt" 2>&1 &
rig=$!
trap 'kill "$rig" 2>/dev/null || true' EXIT
for _ in $(seq 200); do [ -s "$out/rig/vr.json" ] && break; sleep 0.05; done
ws=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["ws"])' "$out/rig/vr.json")
mono "$out/ForceBotVrClientTest.exe" "$ws" 3 "$out/csharp_latency.json"
set +e; wait "$rig"; code=$?; set -e
trap - EXIT
cause=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["stop_cause"])' "$out/rig/replay.json")
echo "rig exit $code, stop cause $cause"
[ "$code" = 3 ] && [ "$cause" = vr ] || { cat "$out/rig.txt"; exit 1; }
