#!/usr/bin/env python3
"""Times embody-lbd against its reference implementations on the same files, in one run.

    pip install scikit-learn numpy gmr dtaidistance threadpoolctl
    python3 scripts/bench_reference.py [--demo DIR] [--quick] [--only reproduction]

The files are what `embody lbd demo --out DIR` writes: `demos/*.csv` (raw demonstrations),
`dataset.csv` (the completed dataset, header + N x 11) and `model.json`. Without --demo the script
makes them (8 seeded synthetic demonstrations, K = 6) in a temporary folder. Python runs
single-threaded (OMP/OpenBLAS/MKL set to 1 thread before numpy is imported) on the BLAS kernel
its library picks for this CPU: OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE are unset for the
reference side only (the Rust side gets the environment as it was). The script prints the CPU
model and the BLAS library, version and kernel numpy runs (threadpoolctl). Then
`cargo bench -p embody-lbd` runs on the same folder (EMBODY_BENCH_DEMO), and the script reads
criterion's target/criterion/<id>/new/sample.json and prints one table.

To add a comparison, write a function `(data, context) -> Timing` for the reference and append a
`Comparison` to COMPARISONS naming the criterion id of the Rust side (and its bench target in
BENCH_TARGETS if it is a new file).
"""

import os

# The environment the Rust side runs in: as it was given.
RUST_ENV = dict(os.environ)
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"
# Overrides of OpenBLAS's own CPU detection would pin numpy to a slower kernel than this CPU has.
for _var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"):
    os.environ.pop(_var, None)

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import pathlib  # noqa: E402
import re  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from typing import Callable, Optional  # noqa: E402

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CRITERION = ROOT / "target" / "criterion"
BENCH_TARGETS = ["gmm", "reproduction", "train"]

# The settings both sides use (scikit-learn's defaults; the Rust bench uses EmSettings::default()).
K = 6
TOL = 1e-3
REG_COVAR = 1e-6
MAX_ITER = 100
FIXED_ITERATIONS = 20  # must match FIXED_ITERATIONS in lbd/benches/gmm.rs
SWEEP = range(1, 11)


@dataclasses.dataclass
class Timing:
    """Seconds per call (best over repeats), and EM iterations per call if it has any."""

    seconds: float
    iterations: Optional[int] = None
    note: str = ""


@dataclasses.dataclass
class Comparison:
    what: str
    criterion_id: str
    reference: str
    measure: Callable[[np.ndarray, dict], Timing]
    bench: str  # the `cargo bench -p embody-lbd --bench` target that writes criterion_id


def best_time(fn, repeat, number=1):
    fn()  # warm-up (imports, caches)
    runs = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        runs.append((time.perf_counter() - start) / number)
    return min(runs)


# ---------------------------------------------------------------- scikit-learn GaussianMixture


def gaussian_mixture(k, **kwargs):
    from sklearn.mixture import GaussianMixture

    settings = dict(
        n_components=k,
        covariance_type="full",
        tol=TOL,
        reg_covar=REG_COVAR,
        max_iter=MAX_ITER,
        n_init=1,
        init_params="kmeans",
        random_state=0,
    )
    settings.update(kwargs)
    return GaussianMixture(**settings)


def quiet_fit(model, x):
    from sklearn.exceptions import ConvergenceWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        return model.fit(x)


def sklearn_fit(x, ctx):
    model = quiet_fit(gaussian_mixture(K), x)
    ctx["sklearn_model"] = model
    seconds = best_time(lambda: quiet_fit(gaussian_mixture(K), x), ctx["repeat"])
    return Timing(seconds, model.n_iter_, "k-means init + EM to tol")


def sklearn_fixed_iterations(x, ctx):
    # From fixed initial parameters, tol = 0 so exactly FIXED_ITERATIONS run. sklearn still builds
    # responsibilities for its init; 'random_from_data' keeps that to one cheap estimate.
    start = ctx["sklearn_model"]
    model = gaussian_mixture(
        K,
        tol=0.0,
        max_iter=FIXED_ITERATIONS,
        init_params="random_from_data",
        weights_init=start.weights_,
        means_init=start.means_,
        precisions_init=start.precisions_,
    )
    seconds = best_time(lambda: quiet_fit(model, x), ctx["repeat"])
    return Timing(seconds, FIXED_ITERATIONS, "EM only, fixed start, tol=0")


def sklearn_sweep(x, ctx):
    iterations = []

    def run():
        iterations.clear()
        for k in SWEEP:
            iterations.append(quiet_fit(gaussian_mixture(k), x).n_iter_)

    seconds = best_time(run, max(1, ctx["repeat"] // 3))
    ctx["sweep"] = Timing(seconds, sum(iterations), f"K={SWEEP.start}..{SWEEP.stop - 1}, 1 thread")
    return ctx["sweep"]


def sklearn_sweep_again(x, ctx):
    """The sweep just timed, against Embody's single-threaded sweep."""
    return ctx["sweep"]


# ---------------------------------------------------------------- GMR: numpy and the gmr package


class NumpyGmr:
    """GMR with everything model-dependent precomputed, vectorised over components."""

    def __init__(self, weights, means, covariances, inputs, outputs):
        i, o = np.asarray(inputs), np.asarray(outputs)
        s_ii = covariances[:, i][:, :, i]
        s_oi = covariances[:, o][:, :, i]
        s_oo = covariances[:, o][:, :, o]
        self.inv_ii = np.linalg.inv(s_ii)
        self.gain = s_oi @ self.inv_ii
        self.cond = s_oo - self.gain @ s_oi.transpose(0, 2, 1)
        self.mu_i, self.mu_o = means[:, i], means[:, o]
        self.log_norm = np.log(weights) - 0.5 * np.linalg.slogdet(s_ii)[1]

    def predict(self, x):
        d = x - self.mu_i
        log_h = self.log_norm - 0.5 * np.einsum("ki,kij,kj->k", d, self.inv_ii, d)
        h = np.exp(log_h - log_h.max())
        h /= h.sum()
        mu_k = self.mu_o + np.einsum("koi,ki->ko", self.gain, d)
        mean = h @ mu_k
        spread = mu_k - mean
        cov = np.einsum("k,kij->ij", h, self.cond) + (spread.T * h) @ spread
        return mean, cov


def gmr_queries(x, ctx):
    t_max = x[:, 0].max()
    return np.linspace(0.0, t_max, 1000)


def numpy_gmr(x, ctx):
    m = ctx["sklearn_model"]
    gmr = NumpyGmr(m.weights_, m.means_, m.covariances_, [0], list(range(1, x.shape[1])))
    queries = gmr_queries(x, ctx)
    it = iter(np.tile(queries, 1000))
    seconds = best_time(lambda: gmr.predict(np.array([next(it)])), ctx["repeat"], number=500)
    return Timing(seconds, note="precomputed, one query, mean + covariance")


def gmr_package(x, ctx):
    from gmr import GMM

    m = ctx["sklearn_model"]
    gmm = GMM(n_components=K, priors=m.weights_, means=m.means_, covariances=m.covariances_)
    queries = gmr_queries(x, ctx)
    it = iter(np.tile(queries, 100))

    def query():
        mvn = gmm.condition([0], np.array([next(it)])).to_mvn()
        return mvn.mean, mvn.covariance

    seconds = best_time(query, ctx["repeat"], number=20)
    return Timing(seconds, note="condition(...).to_mvn()")


# ---------------------------------------------------------------- DTW: dtaidistance


def dtw_features(ctx):
    """Hand position and gripper of the first two demonstrations, as the Rust bench takes them."""
    names = sorted((ctx["demo_dir"] / "demos").glob("*.csv"), key=lambda p: int(p.stem))[:2]
    columns = ["right_x", "right_y", "right_z", "right_grip"]
    return [np.ascontiguousarray(np.column_stack([load_demo(n)[c] for c in columns])) for n in names]


def dtaidistance_cost(x, ctx):
    from dtaidistance import dtw_ndim

    a, b = dtw_features(ctx)
    seconds = best_time(lambda: dtw_ndim.distance_fast(a, b), ctx["repeat"])
    return Timing(seconds, note=f"dtw_ndim.distance_fast, {len(a)} x {len(b)}")


def dtaidistance_path(x, ctx):
    from dtaidistance import dtw, dtw_ndim

    a, b = dtw_features(ctx)

    def path():
        _, paths = dtw_ndim.warping_paths_fast(a, b)
        return dtw.best_path(paths)

    seconds = best_time(path, ctx["repeat"])
    return Timing(seconds, note="dtw_ndim.warping_paths_fast + dtw.best_path")


# ---------------------------------------------------------------- one reproduction step: numpy


class NumpyPolicy:
    """Embody's reproduction step in numpy: GMR of every frame from time, the controller, the
    gripper's likeness to the demonstrated grasp, as lbd/src/policy.rs does it."""

    def __init__(self, model, origins):
        gmm = model["gmm"]
        weights, means, covs = (np.array(gmm[k]) for k in ("weights", "means", "covariances"))
        layout = model["layout"]
        self.frame_cols = [f["column"] for f in layout["frames"]]
        outputs = [c + k for c in self.frame_cols for k in range(3)]
        self.gmr = NumpyGmr(weights, means, covs, [layout["time"]], outputs)
        self.origins = [np.zeros(3)] + [np.array(o) for o in origins]
        grasp = model["gripper"]["grasp"]
        self.grasp_mean = np.array(grasp["mean"])
        self.grasp_precision = np.linalg.inv(np.array(grasp["covariance"]).reshape(3, 3))
        self.pace = 1.0 / (10.0 * model["sample_period_s"])
        self.end = model["aligned_length"] - 1
        self.time = 0.0

    def step(self, hand):
        self.time = min(self.time + self.pace, self.end)
        mean, cov = self.gmr.predict(np.array([self.time]))
        precision_sum = np.zeros((3, 3))
        weighted = np.zeros(3)
        for f, origin in enumerate(self.origins):
            w = np.linalg.inv(cov[3 * f:3 * f + 3, 3 * f:3 * f + 3])
            precision_sum += w
            weighted += w @ (mean[3 * f:3 * f + 3] + origin)
        target = np.linalg.solve(precision_sum, weighted)
        d = hand - self.origins[1] - self.grasp_mean
        grip_target = np.exp(-0.5 * d @ self.grasp_precision @ d)
        if self.time >= self.end:
            self.time = 0.0
        return target, grip_target


def numpy_reproduction_step(x, ctx):
    model = json.loads((ctx["demo_dir"] / "model.json").read_text())
    # The Rust bench's object and box.
    policy = NumpyPolicy(model, [[0.65, -0.2, -0.05], [0.55, -0.6, 0.0]])
    hand = np.array([0.6, -0.3, 0.25])

    def step():
        nonlocal hand
        hand, _ = policy.step(hand)

    seconds = best_time(step, ctx["repeat"], number=500)
    return Timing(seconds, note="GMR 1 -> 9 with covariance, 3-frame controller, gripper")


COMPARISONS = [
    Comparison("GMM fit, K=6", "gmm_fit_k6", "scikit-learn GaussianMixture", sklearn_fit, "gmm"),
    Comparison(
        f"EM, {FIXED_ITERATIONS} iterations, K=6",
        "em_fixed_k6",
        "scikit-learn GaussianMixture",
        sklearn_fixed_iterations,
        "gmm",
    ),
    Comparison("K sweep 1..10, Embody on every core", "sweep/gmm_sweep_k1_10", "scikit-learn GaussianMixture",
               sklearn_sweep, "gmm"),
    Comparison("K sweep 1..10, both 1 thread", "sweep/gmm_sweep_k1_10_1_thread", "scikit-learn GaussianMixture",
               sklearn_sweep_again, "gmm"),
    Comparison("GMR query + covariance, K=6", "gmr_query_k6", "numpy (precomputed)", numpy_gmr, "gmm"),
    Comparison("GMR query + covariance, K=6", "gmr_query_k6", "gmr package", gmr_package, "gmm"),
    Comparison("DTW cost, 4-D", "dtw_cost", "dtaidistance (C)", dtaidistance_cost, "reproduction"),
    Comparison("DTW cost + path, 4-D", "dtw_path", "dtaidistance (C)", dtaidistance_path, "reproduction"),
    # Issue 28's bar: the linear-memory path against the reference's cost alone.
    Comparison("DTW path vs cost only", "dtw_path", "dtaidistance (C) cost only",
               dtaidistance_cost, "reproduction"),
    Comparison("reproduction step, K=6", "reproduction_step", "numpy", numpy_reproduction_step, "reproduction"),
]


# ---------------------------------------------------------------- data


def load_demo(path):
    """A demonstration CSV as {column: array}."""
    table = np.genfromtxt(path, delimiter=",", names=True)
    return {name: table[name] for name in table.dtype.names}


def make_demo_folder(folder):
    """`embody lbd demo --out folder`: the synthetic set, its dataset and a K = 6 model."""
    cmd = ["cargo", "run", "--release", "-q", "-p", "embody", "--", "lbd", "demo", "--k", "6",
           "--no-loo", "--trials", "1", "--out", str(folder)]
    print("$ " + " ".join(cmd), file=sys.stderr, flush=True)
    subprocess.run(cmd, cwd=ROOT, env=RUST_ENV, check=True, stdout=subprocess.DEVNULL)


# ---------------------------------------------------------------- the machine


def cpu_model():
    """The CPU's model name as the kernel reports it (what `lscpu` prints)."""
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.processor() or platform.machine()


def load_average():
    """The 1, 5 and 15 minute load averages, where the OS has them."""
    try:
        return " ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "unknown"


def blas_description():
    """The BLAS numpy calls into: library, version, kernel and threads, from threadpoolctl."""
    from threadpoolctl import threadpool_info

    blas = [p for p in threadpool_info() if p.get("user_api") == "blas"]
    if not blas:
        return "no BLAS found by threadpoolctl"
    return "; ".join(
        f"{p.get('internal_api')} {p.get('version')}, kernel {p.get('architecture')}, "
        f"{p.get('num_threads')} thread(s) ({p.get('filepath')})"
        for p in blas
    )


def load_csv(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


# ---------------------------------------------------------------- the Rust side


def run_cargo_bench(demo_dir, bench_args, targets):
    env = dict(RUST_ENV, EMBODY_BENCH_DEMO=str(demo_dir))
    facts = {}
    for target in targets:
        cmd = ["cargo", "bench", "-p", "embody-lbd", "--bench", target, "--", *bench_args]
        print("$ EMBODY_BENCH_DEMO=%s %s" % (demo_dir, " ".join(cmd)), file=sys.stderr, flush=True)
        out = subprocess.run(cmd, cwd=ROOT, env=env, check=True, stdout=subprocess.PIPE, text=True).stdout
        for line in out.splitlines():
            match = re.match(r"embody-bench: (\S+) iterations=(\d+)", line)
            if match:
                facts[match.group(1)] = int(match.group(2))
            if line.startswith("embody-bench:"):
                print(line, file=sys.stderr)
    return facts


def criterion_seconds(criterion_id):
    """Best time per iteration over criterion's samples (`sample.json` beside `estimates.json`)."""
    sample = json.loads((CRITERION / criterion_id / "new" / "sample.json").read_text())
    return min(t / n for t, n in zip(sample["times"], sample["iters"])) * 1e-9


def fmt_time(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--demo", type=pathlib.Path, help="a folder `embody lbd demo --out` wrote")
    parser.add_argument("--quick", action="store_true", help="fewer repeats on both sides")
    parser.add_argument("--skip-rust", action="store_true", help="reuse target/criterion from an earlier run")
    parser.add_argument("--rounds", type=int, default=2, help="times the references are timed (default 2)")
    parser.add_argument("--only", choices=BENCH_TARGETS, help="one bench target and its comparisons")
    args = parser.parse_args()
    targets = [args.only] if args.only else BENCH_TARGETS
    comparisons = [c for c in COMPARISONS if c.bench in targets]

    tmp = tempfile.TemporaryDirectory()
    if args.demo is None:
        demo_dir = pathlib.Path(tmp.name) / "demo"
        make_demo_folder(demo_dir)
    else:
        demo_dir = args.demo.resolve()
    x = load_csv(demo_dir / "dataset.csv")
    print(f"data: {demo_dir} ({x.shape[0]} x {x.shape[1]}), Python single-threaded", file=sys.stderr)
    import sklearn

    print(f"cpu: {cpu_model()}, {os.cpu_count()} logical CPUs, load average {load_average()}")
    print(f"numpy {np.__version__}, scikit-learn {sklearn.__version__}, BLAS: {blas_description()}")

    ctx = {"repeat": 3 if args.quick else 5, "demo_dir": demo_dir}

    def time_references(references):
        for i, c in enumerate(comparisons):
            print(f"timing {c.reference}: {c.what}", file=sys.stderr, flush=True)
            t = c.measure(x, ctx)
            if i >= len(references):
                references.append(t)
            elif t.seconds < references[i].seconds:
                references[i] = t

    references = []
    time_references(references)
    facts = {}
    if not args.skip_rust:
        bench_args = ["--warm-up-time", "1", "--measurement-time", "2" if args.quick else "3"]
        facts = run_cargo_bench(demo_dir, bench_args, targets)
    for _ in range(args.rounds - 1):
        time_references(references)

    rows = []
    for c, ref in zip(comparisons, references):
        ours = criterion_seconds(c.criterion_id)
        our_iters = facts.get(c.criterion_id)
        per_iter = ""
        if ref.iterations and our_iters:
            a, b = ours / our_iters, ref.seconds / ref.iterations
            per_iter = f"{fmt_time(a)} vs {fmt_time(b)} ({b / a:.1f}x)"
        iters = f"{our_iters if our_iters else '?'} / {ref.iterations}" if ref.iterations else ""
        rows.append([c.what, c.reference, fmt_time(ours), fmt_time(ref.seconds), f"{ref.seconds / ours:.1f}x",
                     iters, per_iter, ref.note])
    head = ["what", "reference", "embody", "reference time", "speed-up", "iterations (ours / ref)",
            "per iteration (ours vs ref)", "reference protocol"]
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    line = lambda r: "| " + " | ".join(str(v).ljust(w) for v, w in zip(r, widths)) + " |"  # noqa: E731
    print(line(head))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    print(f"\nload average at the end: {load_average()} (other work on the machine slows both sides)")
    train = CRITERION / "train" / "train_default" / "new" / "sample.json"
    if train.exists():
        print(f"\nTrain with the defaults (align, K = 1..10, leave-one-out; every core): "
              f"{fmt_time(criterion_seconds('train/train_default'))} (best of criterion's samples)")


if __name__ == "__main__":
    main()
