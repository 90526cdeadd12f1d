"""Times `ekonte ica` against scikit-learn's FastICA on the same matrices and
compares the sources component by component.

Called by ica_vs_sklearn.sh; see there for usage. Not part of `cargo test`.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import math

import numpy as np
from scipy.optimize import linear_sum_assignment
from sklearn.decomposition import FastICA


def reference_ica(solver, random_state=0, w_init=None):
    """The reference settings of ../shared/bench/README.md."""
    return FastICA(n_components=18, algorithm="parallel", whiten="unit-variance",
                   fun="logcosh", max_iter=400, tol=1e-4, random_state=random_state,
                   whiten_solver=solver, w_init=w_init)


def splitmix_gaussians(seed, count):
    """The initial Gaussians of src/ica/rng.rs (SplitMix64 + Box-Muller)."""
    mask = (1 << 64) - 1
    state, out = seed, []
    def next_u64():
        nonlocal state
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)
    for _ in range(count):
        u1 = ((next_u64() >> 11) + 0.5) / float(1 << 53)
        u2 = ((next_u64() >> 11) + 0.5) / float(1 << 53)
        out.append(math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2))
    return np.array(out)


def ekonte_initial_unmixing(x, m, seed=0):
    """ekonte's initial unmixing matrix (rows act on whitened data), expressed
    in sklearn's whitened coordinates: ekonte makes each principal axis's
    largest-magnitude entry positive, sklearn its first entry, so some
    whitened coordinates differ in sign."""
    b0 = splitmix_gaussians(seed, m * m).reshape(m, m)
    xc = x - x.mean(axis=0)
    _, v = np.linalg.eigh(xc.T @ xc)
    v = v[:, ::-1][:, :m]
    largest = v[np.argmax(np.abs(v), axis=0), np.arange(m)]
    flips = np.sign(largest) * np.sign(v[0])
    return b0 * flips[np.newaxis, :]


def scaled(base, k, rng):
    """k stacked copies plus Gaussian noise of sigma 1e-3 (the 1x matrix is the raw one)."""
    if k == 1:
        return base
    stacked = np.vstack([base] * k)
    return stacked + rng.normal(0.0, 1e-3, stacked.shape)


def run_ekonte(exe, path, sources):
    start = time.perf_counter()
    out = subprocess.run([exe, "ica", "--npy", path, "--components", "18", "--json",
                          "--sources-npy", sources], check=True, capture_output=True, text=True)
    wall = time.perf_counter() - start
    return json.loads(out.stdout), wall


GAUSSIAN_LOG_COSH = 0.3745672074914389


def objective(y):
    """The negentropy sum J = sum_i (E log cosh y_i - E log cosh nu)^2 of
    sources standardised to unit variance (what FastICA maximises)."""
    y = (y - y.mean(axis=0)) / y.std(axis=0)
    log_cosh = np.logaddexp(y, -y) - math.log(2.0)
    return float(np.sum((log_cosh.mean(axis=0) - GAUSSIAN_LOG_COSH) ** 2))


def matched_correlations(a, b):
    """|correlation| of each column of a with its partner in b, after the
    best one-to-one matching up to sign and order (Hungarian method)."""
    m = a.shape[1]
    c = np.abs(np.corrcoef(a.T, b.T)[:m, m:])
    rows, cols = linear_sum_assignment(-c)
    return c[rows, cols]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--ekonte", required=True)
    p.add_argument("--npy", required=True)
    p.add_argument("--scales", type=int, nargs="+", default=[1, 4, 16])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--solvers", nargs="+", default=["svd", "eigh"])
    p.add_argument("--blas-threads", type=int, default=None,
                   help="limit NumPy's BLAS to this many threads (on a loaded machine one thread "
                        "is often sklearn's best: spinning BLAS threads slow it down many times)")
    args = p.parse_args()
    if args.blas_threads:
        from threadpoolctl import threadpool_limits
        threadpool_limits(args.blas_threads)

    base = np.load(args.npy)
    rng = np.random.default_rng(0)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in args.scales:
            x = scaled(base, k, rng)
            path = os.path.join(tmp, f"x{k}.npy")
            np.save(path, x)
            sources = os.path.join(tmp, f"s{k}.npy")
            ours, ours_wall, theirs = [], [], {s: [] for s in args.solvers}
            models = {}
            for _ in range(args.repeats):  # interleaved, so load changes hit both
                summary, wall = run_ekonte(args.ekonte, path, sources)
                ours.append(summary["seconds_fit"])
                ours_wall.append(wall)
                for solver in args.solvers:
                    ica = reference_ica(solver)
                    start = time.perf_counter()
                    s = ica.fit_transform(x)
                    theirs[solver].append(time.perf_counter() - start)
                    models[solver] = (ica, s)
            y = np.load(sources)
            # Not timed: sklearn started from ekonte's initial matrix (same
            # algorithm, same start: every component should match), and
            # sklearn with another seed (how much FastICA itself varies).
            same_init = reference_ica(args.solvers[0], w_init=ekonte_initial_unmixing(x, 18)).fit_transform(x)
            other_seed = reference_ica(args.solvers[0], random_state=1).fit_transform(x)
            # Not timed: the objective sklearn reaches from seeds 0-4.
            seeds_j = [objective(models[args.solvers[0]][1])]
            for seed in range(1, 5):
                seeds_j.append(objective(reference_ica(args.solvers[0], random_state=seed).fit_transform(x)))
            row = {
                "scale": k, "frames": x.shape[0],
                "ekonte_objective": objective(y),
                "sklearn_objective_seeds": seeds_j,
                "sklearn_objective_median": statistics.median(seeds_j),
                "ekonte_fit_s": statistics.median(ours),
                "ekonte_wall_s": statistics.median(ours_wall),
                "ekonte_iterations": summary["iterations"],
            }
            for solver in args.solvers:
                ica, s = models[solver]
                corr = matched_correlations(y, s)
                row[f"sklearn_{solver}_s"] = statistics.median(theirs[solver])
                row[f"sklearn_{solver}_iterations"] = int(ica.n_iter_)
                row[f"corr_{solver}"] = sorted(float(v) for v in corr)
            row["corr_same_init"] = sorted(float(v) for v in matched_correlations(y, same_init))
            row["corr_sklearn_seed1"] = sorted(float(v) for v in matched_correlations(models[args.solvers[0]][1], other_seed))
            rows.append(row)
            print(json.dumps(row), file=sys.stderr)

    solvers = args.solvers
    head = ["rows", "frames", "ekonte fit s", "ekonte wall s", "iter"]
    for s in solvers:
        head += [f"sklearn {s} s", "iter", f"speed-up vs {s}"]
    head += ["|r| min / median / # >0.99: vs sklearn seed 0", "vs sklearn from our init", "sklearn seed 0 vs seed 1"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        cells = [f"{r['scale']}x", str(r["frames"]), f"{r['ekonte_fit_s']:.3f}",
                 f"{r['ekonte_wall_s']:.3f}", str(r["ekonte_iterations"])]
        for s in solvers:
            cells += [f"{r[f'sklearn_{s}_s']:.3f}", str(r[f"sklearn_{s}_iterations"]),
                      f"{r[f'sklearn_{s}_s'] / r['ekonte_fit_s']:.1f}x"]
        for key in [f"corr_{solvers[0]}", "corr_same_init", "corr_sklearn_seed1"]:
            corr = r[key]
            cells.append(f"{corr[0]:.4f} / {statistics.median(corr):.4f} / {sum(c > 0.99 for c in corr)}")
        print("| " + " | ".join(cells) + " |")
    print()
    print("| rows | ekonte fit s | sklearn best s (solver) | speed-up | J ekonte | J sklearn median of seeds 0-4 | J ratio |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        best = min(solvers, key=lambda s: r[f"sklearn_{s}_s"])
        print(f"| {r['scale']}x | {r['ekonte_fit_s']:.3f} | {r[f'sklearn_{best}_s']:.3f} ({best}) | "
              f"{r[f'sklearn_{best}_s'] / r['ekonte_fit_s']:.1f}x | {r['ekonte_objective']:.4f} | "
              f"{r['sklearn_objective_median']:.4f} | {r['ekonte_objective'] / r['sklearn_objective_median']:.3f}x |")
    print()
    for r in rows:
        for key in [f"corr_{s}" for s in solvers] + ["corr_same_init", "corr_sklearn_seed1"]:
            print(f"{r['scale']}x {key}: matched |r| = " + " ".join(f"{c:.3f}" for c in r[key]))


if __name__ == "__main__":
    main()
