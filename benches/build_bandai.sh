#!/usr/bin/env bash
# Whole `ekonte build` processes (release) of a small storyboard whose
# library is ../shared/mocap/bandai-1 (177 clips, 39 MB of BVH): cold (an
# empty cache: every clip read and retargeted, the feature space fitted;
# median of 3) and warm (the retargeted library, its feature space and pose
# prior read from the cache; median of 10 after 3 warm-ups). Goals: warm
# under 100 ms, cold under 3 s.
#
# Usage: benches/build_bandai.sh      (needs hyperfine; not part of `cargo test`)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${NO_BUILD:-}" ] || cargo build --release --quiet
# EKONTE_BIN=path times another build of ekonte (a peer, e.g. main's) the same way.
exe="${EKONTE_BIN:-target/release/ekonte}"
work=target/bench-bandai
mkdir -p "$work"
cat > "$work/bandai.ekonte" <<EOS
library "$(realpath ../shared/mocap/bandai-1)"
fps 30
cast {
  a: humanoid(height: 1.7m)
}
panel 1s {
  a at (0m, 0m)
}
panel 3s {
  a walks to (3m, 0m)
}
panel 2s {
  a waves
}
EOS
export EKONTE_CACHE_DIR="$PWD/$work/cache"
build="$exe build $work/bandai.ekonte -o $work/out.glb"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
hyperfine --runs 3 --prepare "rm -rf $EKONTE_CACHE_DIR" --export-json "$work/cold.json" "$build" > /dev/null
hyperfine --warmup 3 --runs 10 --export-json "$work/warm.json" "$build" > /dev/null
python3 - "$work" <<'PY'
import json, statistics, sys
for name in ["cold", "warm"]:
    r = json.load(open(f"{sys.argv[1]}/{name}.json"))["results"][0]
    goal = {"cold": "3 s", "warm": "100 ms"}[name]
    print(f"{name}: median {1000 * statistics.median(r['times']):.0f} ms (user {1000 * r['user']:.0f} ms, system {1000 * r['system']:.0f} ms, mean); goal under {goal}")
PY
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
