#!/usr/bin/env bash
# Times a whole `ekonte check` process (release) on a generated realistic
# 10,000-panel storyboard: per panel a camera preset, a line of dialogue, a
# direction and two placements (the board of benches/check.rs), median of
# 10 hyperfine runs after 3 warm-ups. Goal: under 200 ms.
#
# Usage: benches/check_10k.sh [PANELS]      (needs hyperfine; not part of `cargo test`)
set -euo pipefail
cd "$(dirname "$0")/.."
panels="${1:-10000}"
[ -n "${NO_BUILD:-}" ] || cargo build --release --quiet
# EKONTE_BIN=path times another build of ekonte (a peer, e.g. main's) the same way.
exe="${EKONTE_BIN:-target/release/ekonte}"
board="target/bench-check-${panels}.ekonte"
python3 - "$panels" > "$board" <<'PY'
import sys
n = int(sys.argv[1])
cameras = ["full three-quarter", "medium front on b", "close-up side on a", "wide front"]
facings = ["left", "right", "front", "back"]
out = ['title "Generated"\nfps 30\n\ncast {\n  a: humanoid(height: 1.6m)\n  b: humanoid(height: 1.8m)\n}\n']
for i in range(n):
    x = (i % 7) * 0.5 - 1.5
    out.append(
        f'\npanel "P{i}" 0.5s {{\n  camera {cameras[i % 4]}\n'
        f'  say {"a" if i % 2 == 0 else "b"} "Line {i} of the dialogue, said to the other."\n'
        f'  direction "They face each other; beat {i}."\n'
        f'  a at ({x}m, 0m) facing {facings[i % 4]}\n'
        f'  b at ({-x}m, 1m) facing {facings[(i + 1) % 4]}\n}}\n')
sys.stdout.write("".join(out))
PY
echo "$(wc -c < "$board") bytes, $panels panels; load: $(cut -d' ' -f1-3 /proc/loadavg)"
$exe check "$board" > /dev/null
hyperfine --warmup 3 --runs 10 --export-json target/bench-check.json "$exe check $board"
python3 -c "import json,statistics; r=json.load(open('target/bench-check.json'))['results'][0]; print(f\"check: median {statistics.median(r['times'])*1000:.1f} ms (user {1000 * r['user']:.0f} ms, system {1000 * r['system']:.0f} ms, mean); goal under 200 ms\")"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
