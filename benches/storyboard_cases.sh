#!/usr/bin/env bash
# The storyboard benchmark's speed (release): `ekonte eval storyboard` on
# ../shared/bench/storyboard-dev/cases with the DEV-TRAIN library (its
# per-case compile times, library kept in memory), then whole `ekonte
# build` processes of the first CASES dumped cases with a warm cache
# (hyperfine, median of 5 each), then `cargo bench --bench storyboard`
# (check, lifting per figure, compile per case). Goals: a case under 0.3 s
# warm, lifting under 5 ms per figure (medians).
#
# Usage: [EVAL_LIMIT=N] benches/storyboard_cases.sh [CASES]   (needs hyperfine; not part of `cargo test`)
set -euo pipefail
cd "$(dirname "$0")/.."
count="${1:-8}"
bench=../shared/bench/storyboard-dev
work=target/bench-storyboard
[ -n "${NO_BUILD:-}" ] || cargo build --release --quiet
# EKONTE_BIN=path times another build of ekonte (a peer, e.g. main's) the same way.
exe="${EKONTE_BIN:-target/release/ekonte}"
mkdir -p "$work/train"
# DEV-TRAIN: the bandai-1 clips whose style is not happy, tired or proud (141), as links.
for f in ../shared/mocap/bandai-1/*.bvh; do
    case $f in *_happy_*|*_tired_*|*_proud_*) ;; *) ln -sf "$(realpath "$f")" "$work/train/" ;; esac
done
export EKONTE_CACHE_DIR="$PWD/$work/cache"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -f "eval storyboard: %e s wall, %U s user" "$exe" eval storyboard \
    --cases "$bench/cases" --library "$work/train" --dump "$work/dump" --json "$work/eval.json" ${EVAL_LIMIT:+--limit "$EVAL_LIMIT"} |
    grep -E "cases in|compile|^\|" | head -20
python3 - "$work/eval.json" <<'PY'
import json, statistics, sys
doc = json.load(open(sys.argv[1]))
cases = doc.get("cases", [])
ms = [c["ekonte"]["compile_ms"] for c in cases if c.get("ekonte") and c["ekonte"].get("compile_ms") is not None]
if ms:
    print(f"eval storyboard: {len(ms)} cases, compile median {statistics.median(ms):.1f} ms, max {max(ms):.1f} ms (library kept in memory)")
PY
lib="$(realpath "$work/train")"
runs=()
for f in $(ls "$work"/dump/*.ekonte | grep -v '\.bench\.' | head -n "$count"); do
    # The dumped storyboards name no library (eval passes it): name DEV-TRAIN.
    { echo "library \"$lib\""; grep -v '^library ' "$f"; } > "${f%.ekonte}.bench.ekonte"
    runs+=("$exe build ${f%.ekonte}.bench.ekonte -o $work/out.glb")
done
"$exe" build "${runs[0]##* build }" > /dev/null 2>&1 || true   # fill the cache
hyperfine --warmup 1 --runs 5 --export-json "$work/build.json" "${runs[@]}" > /dev/null
python3 - "$work/build.json" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))["results"]
medians = [statistics.median(x["times"]) for x in r]
print(f"ekonte build (whole process, warm cache): {len(r)} cases, median of per-case medians {1000 * statistics.median(medians):.0f} ms, slowest {1000 * max(medians):.0f} ms; goal under 300 ms")
PY
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
EKONTE_BENCH_CASES="$work/dump" EKONTE_BENCH_LIBRARY="$work/train" cargo bench --quiet --bench storyboard 2>/dev/null | tail -1
