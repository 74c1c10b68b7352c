#!/usr/bin/env python3
"""Reference numbers for embody-lbd's EM, from scikit-learn's GaussianMixture.

Writes lbd/tests/fixtures/sklearn_em/{data.csv,reference.json}: a small fixed data set (three
3-D Gaussian clusters) and, for a few settings, sklearn's fit started from fixed initial
parameters (weights_init, means_init, precisions_init), so no k-means randomness enters.
The Rust test `lbd/tests/sklearn_em.rs` reads them and needs no Python.

    pip install scikit-learn numpy
    python3 scripts/sklearn_em_reference.py
"""

import json
import pathlib
import warnings

import numpy as np
import sklearn
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import GaussianMixture

OUT = pathlib.Path(__file__).resolve().parent.parent / "lbd" / "tests" / "fixtures" / "sklearn_em"


def make_data():
    rng = np.random.default_rng(20240607)
    means = np.array([[0.0, 0.0, 1.0], [3.0, 1.0, 0.0], [0.5, 4.0, -1.0]])
    covs = np.array(
        [
            [[1.0, 0.5, 0.0], [0.5, 0.8, 0.1], [0.0, 0.1, 0.3]],
            [[0.4, 0.0, 0.1], [0.0, 1.2, -0.4], [0.1, -0.4, 0.9]],
            [[1.5, -0.6, 0.2], [-0.6, 0.7, 0.0], [0.2, 0.0, 0.5]],
        ]
    )
    counts = [120, 100, 80]
    x = np.vstack([rng.multivariate_normal(m, c, size=n) for m, c, n in zip(means, covs, counts)])
    return x[rng.permutation(len(x))]


def initial_parameters():
    # Deliberately off the truth, so EM has work to do.
    weights = np.array([0.3, 0.3, 0.4])
    means = np.array([[1.0, 1.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]])
    precisions = np.array([np.eye(3) * 0.5, np.eye(3), np.eye(3) * 2.0])
    return weights, means, precisions


CASES = [
    {"name": "defaults", "tol": 1e-3, "reg_covar": 1e-6, "max_iter": 100},
    {"name": "tight_tol", "tol": 1e-10, "reg_covar": 1e-6, "max_iter": 500},
    {"name": "capped", "tol": 1e-3, "reg_covar": 1e-6, "max_iter": 4},
    {"name": "large_floor", "tol": 1e-3, "reg_covar": 0.1, "max_iter": 100},
]


def main():
    x = make_data()
    weights, means, precisions = initial_parameters()
    OUT.mkdir(parents=True, exist_ok=True)
    np.savetxt(OUT / "data.csv", x, delimiter=",", fmt="%.17g", header="x0,x1,x2", comments="")
    results = []
    for case in CASES:
        gm = GaussianMixture(
            n_components=3,
            covariance_type="full",
            tol=case["tol"],
            reg_covar=case["reg_covar"],
            max_iter=case["max_iter"],
            n_init=1,
            weights_init=weights,
            means_init=means,
            precisions_init=precisions,
            random_state=0,
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            gm.fit(x)
        results.append(
            {
                **case,
                "n_iter": int(gm.n_iter_),
                "converged": bool(gm.converged_),
                # Mean log-likelihood per sample from the E-step before the last M-step.
                "lower_bound": float(gm.lower_bound_),
                # Total log-likelihood of the final parameters.
                "total_log_likelihood": float(gm.score(x) * len(x)),
                "weights": gm.weights_.tolist(),
                "means": gm.means_.tolist(),
                "covariances": gm.covariances_.tolist(),
            }
        )
    reference = {
        "generator": "scripts/sklearn_em_reference.py",
        "sklearn_version": sklearn.__version__,
        "numpy_version": np.__version__,
        "n_samples": len(x),
        "weights_init": weights.tolist(),
        "means_init": means.tolist(),
        "precisions_init": precisions.tolist(),
        "cases": results,
    }
    (OUT / "reference.json").write_text(json.dumps(reference, indent=1) + "\n")
    for r in results:
        print(f"{r['name']:>12}: n_iter={r['n_iter']:3d} converged={r['converged']} "
              f"total_ll={r['total_log_likelihood']:.10f}")


if __name__ == "__main__":
    main()
