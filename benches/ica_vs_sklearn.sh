#!/usr/bin/env bash
# Times `ekonte ica` (release) against scikit-learn's FastICA with the
# reference settings of ../shared/bench/README.md, on dev_angles.npy at 1x,
# 4x and 16x rows (stacked copies + Gaussian noise, sigma 1e-3), median of 5
# interleaved runs each, and compares our sources to sklearn's component by
# component (|correlation| after matching up to sign and order). Last, per
# size: the speed-up over sklearn's faster solver and the objective (the
# negentropy sum J) against the median of sklearn's over seeds 0-4.
#
# Usage: [NO_BUILD=1] [EKONTE_BIN=path] benches/ica_vs_sklearn.sh [--scales 1 4 16] [--repeats 5] [--solvers svd eigh] [--blas-threads 1]
# Not part of `cargo test`.
set -euo pipefail
cd "$(dirname "$0")/.."
npy="${EKONTE_BENCH_NPY:-../shared/bench/dev_angles.npy}"
python="${PYTHON:-python3}"

if ! "$python" -c "import numpy, scipy, sklearn" 2>/dev/null; then
    # A virtual environment under target/, so nothing is installed system-wide.
    if [ ! -x target/venv/bin/python ]; then
        "$python" -m venv target/venv
    fi
    python=target/venv/bin/python
    "$python" -c "import numpy, scipy, sklearn" 2>/dev/null ||
        "$python" -m pip install --quiet scikit-learn numpy scipy
fi
[ -n "${NO_BUILD:-}" ] || cargo build --release --quiet
# EKONTE_BIN=path times another build of ekonte (a peer, e.g. main's) the same way.
exe="${EKONTE_BIN:-target/release/ekonte}"
"$python" -c "import sklearn, numpy; print('scikit-learn', sklearn.__version__, 'numpy', numpy.__version__)"
echo "$exe; load: $(cut -d' ' -f1-3 /proc/loadavg)"
"$python" benches/ica_vs_sklearn.py --ekonte "$exe" --npy "$npy" "$@"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
