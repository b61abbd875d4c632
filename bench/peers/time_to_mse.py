"""Wall time to a validation MSE: propsense `train` (SCG, LM; --algorithms) against scikit-learn's
MLPRegressor(solver='lbfgs') on the same data, the same split and the same scaling.

Data (--problem narrow, the default): common.make_data (y = sin(2 x1) cos(x2), x uniform in
[-1, 1]^2), a 2-10-1 net. --problem wide (issue 14): 16 inputs uniform in [-1, 1], the smooth
y = sin(x . a) + 0.5 cos(2 x1 x2) (a_i = +1 / -0.7 alternating, divided by sqrt(0.25 * 16 + 1),
as bench/bench_lm.cc), a 16-50-1 net, algorithms lm, scg, bfgs, lbfgs. Either plus Gaussian
noise of standard deviation --noise, --rows rows, split at random (seeded) into 70 / 15 / 15 %
index files (0-based row numbers, one per line) that propsense reads with --division index:... .
Both sides train on one thread: propsense `--threads 1` (one restart), and numpy's BLAS is
limited to one thread (OPENBLAS_NUM_THREADS / OMP_NUM_THREADS = 1, set before numpy loads).

Scaling: inputs and target are mapped to [-1, 1] by min-max on the training rows (MATLAB
mapminmax, what propsense does by default); MSE is reported in these scaled target units, as
propsense's record reports validation_perf.

sklearn: one fit() with max_iter/max_fun large and tol tiny (it stops at scipy L-BFGS-B's own
ftol test); scipy.optimize.minimize is wrapped so that a callback at every L-BFGS iteration reads
the clock and evaluates the validation MSE of the current weights with its own numpy forward
pass. The callback's own time is subtracted, so the times are fit time only (from just before
fit() to the end of each iteration). --check-prefix re-runs fit() with max_iter = k for a few k and
compares the validation MSE and fit time with the callback's, to show the callback changes neither.

propsense: `train --hidden 10 --max-fail 0` with --record; time_s and validation_perf per epoch
(time since training started: excludes process start and CSV reading, but includes propsense's
own per-epoch evaluation of the validation and test sets).

Targets, per initial-weight seed: "sk-final" = sklearn's validation MSE when it stops;
"F x best" = F times the lowest validation MSE any of the three methods reached with that seed.
Times are the minimum over --repeats runs (the trajectories are deterministic; only the clock
varies on a shared machine).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings

# One thread for numpy's BLAS (OpenBLAS on Debian once libopenblas-dev is installed), as propsense.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import numpy as np  # noqa: E402
import scipy.optimize  # noqa: E402
from sklearn.exceptions import ConvergenceWarning  # noqa: E402
from sklearn.neural_network import MLPRegressor  # noqa: E402

from common import make_data  # noqa: E402

HIDDEN = 10


def make_wide_data(rows, seed, inputs=16):
    """The wide problem: y = sin(x . a) + 0.5 cos(2 x1 x2), x uniform in [-1, 1]^inputs."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, size=(rows, inputs))
    a = np.array([1.0 if i % 2 == 0 else -0.7 for i in range(inputs)]) / np.sqrt(0.25 * inputs + 1.0)
    t = (np.sin(x @ a) + 0.5 * np.cos(2.0 * x[:, 0] * x[:, 1])).reshape(-1, 1)
    return np.ascontiguousarray(x), np.ascontiguousarray(t)


def make_dataset(rows, noise, seed, out_dir, wide=False):
    x, t = make_wide_data(rows, seed) if wide else make_data(rows, seed)
    t = t + noise * np.random.default_rng(seed + 1).standard_normal(t.shape)
    order = np.random.default_rng(seed + 2).permutation(rows)
    n_train, n_val = int(round(0.70 * rows)), int(round(0.15 * rows))
    split = {"train": np.sort(order[:n_train]), "validation": np.sort(order[n_train:n_train + n_val]),
             "test": np.sort(order[n_train + n_val:])}
    csv = os.path.join(out_dir, "data.csv")
    header = ",".join(f"x{i + 1}" for i in range(x.shape[1])) + ",y"
    np.savetxt(csv, np.hstack([x, t]), delimiter=",", header=header, comments="", fmt="%.17g")
    files = {}
    for name, idx in split.items():
        files[name] = os.path.join(out_dir, f"{name}.idx")
        np.savetxt(files[name], idx, fmt="%d")
    return x, t, split, csv, files


def mapminmax(train_rows):
    lo, hi = train_rows.min(axis=0), train_rows.max(axis=0)
    return lambda v: 2.0 * (v - lo) / (hi - lo) - 1.0   # MATLAB mapminmax to [-1, 1]


class LbfgsTrace:
    """Wraps scipy.optimize.minimize to add a per-iteration callback (time, validation MSE)."""

    def __init__(self, x_val, t_val, layer_units, ftol=None):
        self.ftol = ftol
        self.x_val, self.t_val = x_val, t_val
        n_in, n_hid, n_out = layer_units
        self.sl = [(0, n_in * n_hid, (n_in, n_hid)),
                   (n_in * n_hid, n_in * n_hid + n_hid * n_out, (n_hid, n_out))]
        off = n_in * n_hid + n_hid * n_out
        self.bl = [(off, off + n_hid), (off + n_hid, off + n_hid + n_out)]   # sklearn _pack layout
        self.times, self.mses = [], []
        self.excluded = 0.0
        self.t0 = None

    def val_mse(self, w):
        (a, b, s1), (c, d, s2) = self.sl
        (e, f), (g, h) = self.bl
        hid = np.tanh(self.x_val @ w[a:b].reshape(s1) + w[e:f])
        return float(np.mean((hid @ w[c:d].reshape(s2) + w[g:h] - self.t_val) ** 2))

    def callback(self, xk):
        now = time.perf_counter()
        self.times.append(now - self.t0 - self.excluded)
        self.mses.append(self.val_mse(xk))
        self.excluded += time.perf_counter() - now

    def __enter__(self):
        self.original = scipy.optimize.minimize

        def wrapped(*args, **kwargs):
            kwargs["callback"] = self.callback
            if self.ftol is not None:   # --sk-ftol: below scipy's default 2.2e-9, not an sklearn option
                kwargs["options"] = dict(kwargs["options"], ftol=self.ftol)
            return self.original(*args, **kwargs)
        scipy.optimize.minimize = wrapped   # sklearn calls scipy.optimize.minimize(...)
        return self

    def __exit__(self, *exc):
        scipy.optimize.minimize = self.original


def sklearn_regressor(seed, max_iter):
    return MLPRegressor(hidden_layer_sizes=(HIDDEN,), activation="tanh", solver="lbfgs", alpha=0.0,
                        tol=1e-12, max_iter=max_iter, max_fun=10 * max_iter + 15000,
                        random_state=seed)


def run_sklearn(xs, ts, split, seed, max_iter, ftol=None):
    x_tr, t_tr = xs[split["train"]], ts[split["train"]].ravel()
    x_va, t_va = xs[split["validation"]], ts[split["validation"]]
    mlp = sklearn_regressor(seed, max_iter)
    with LbfgsTrace(x_va, t_va, [xs.shape[1], HIDDEN, 1], ftol) as trace:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            trace.t0 = time.perf_counter()
            mlp.fit(x_tr, t_tr)
            fit_s = time.perf_counter() - trace.t0 - trace.excluded
    final = float(np.mean((mlp.predict(x_va).reshape(-1, 1) - t_va) ** 2))
    return np.array(trace.times), np.array(trace.mses), final, mlp.n_iter_, fit_s


def check_prefix(xs, ts, split, seed, iters, trace_mses):
    x_tr, t_tr = xs[split["train"]], ts[split["train"]].ravel()
    x_va, t_va = xs[split["validation"]], ts[split["validation"]]
    for k in iters:
        mlp = sklearn_regressor(seed, k)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            t0 = time.perf_counter()
            mlp.fit(x_tr, t_tr)
            fit_s = time.perf_counter() - t0
        mse = float(np.mean((mlp.predict(x_va).reshape(-1, 1) - t_va) ** 2))
        print(f"# prefix check seed={seed} max_iter={k}: fit {fit_s:.4f} s, val MSE {mse:.10g}, "
              f"callback at iteration {k}: {trace_mses[k - 1]:.10g}", flush=True)


def run_propsense(binary, csv, files, algorithm, seed, epochs, out_dir, inputs=2):
    rec = os.path.join(out_dir, f"rec_{algorithm}_{seed}.csv")
    names = ",".join(f"x{i + 1}" for i in range(inputs))
    cmd = [binary, "train", "--data", csv, "--inputs", names, "--outputs", "y",
           "--hidden", str(HIDDEN), "--algorithm", algorithm,
           "--division", f"index:{files['train']},{files['validation']},{files['test']}",
           "--seed", str(seed), "--threads", "1", "--max-fail", "0", "--epochs", str(epochs),
           "--record", rec, "--out", os.path.join(out_dir, f"model_{algorithm}.json"),
           "--json", "--quiet"]
    summary = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    r = np.genfromtxt(rec, delimiter=",", names=True)
    return r["time_s"], r["validation_perf"], summary


def time_to(times, mses, target):
    hit = np.nonzero(mses <= target)[0]
    return float(times[hit[0]]) if hit.size else float("nan")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser()
    p.add_argument("--propsense", default=os.path.join(here, "..", "..", "build", "apps", "propsense"))
    p.add_argument("--problem", choices=("narrow", "wide"), default="narrow",
                   help="narrow: 2-10-1 on sin(2 x1) cos(x2); wide: 16-50-1 on a 16-input smooth target")
    p.add_argument("--algorithms", default="",
                   help="propsense algorithms (default scg,lm; wide: lm,scg,bfgs,lbfgs)")
    p.add_argument("--epochs", type=int, default=0,
                   help="epochs for the algorithms other than scg and lm (default: --scg-epochs)")
    p.add_argument("--rows", type=int, default=10000)
    p.add_argument("--noise", type=float, default=0.02)
    p.add_argument("--data-seed", type=int, default=2024)
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--sk-max-iter", type=int, default=20000)
    p.add_argument("--scg-epochs", type=int, default=5000)
    p.add_argument("--lm-epochs", type=int, default=1000)
    p.add_argument("--sk-ftol", type=float, default=None,
                   help="scipy L-BFGS-B ftol for sklearn (default: scipy's 2.2e-9, as sklearn uses)")
    p.add_argument("--factors", default="1.01,1.05,1.2")
    p.add_argument("--check-prefix", default="5,50", help="max_iter values to re-run, '' = none")
    p.add_argument("--out-dir", default="")
    args = p.parse_args()
    out_dir = args.out_dir or tempfile.mkdtemp(prefix="time_to_mse_")
    os.makedirs(out_dir, exist_ok=True)
    factors = [float(v) for v in args.factors.split(",") if v]
    seeds = [int(v) for v in args.seeds.split(",")]
    global HIDDEN
    wide = args.problem == "wide"
    HIDDEN = 50 if wide else 10
    algorithms = [a for a in (args.algorithms or ("lm,scg,bfgs,lbfgs" if wide else "scg,lm")).split(",") if a]
    epochs_of = {"scg": args.scg_epochs, "lm": args.lm_epochs}

    x, t, split, csv, files = make_dataset(args.rows, args.noise, args.data_seed, out_dir, wide)
    n_inputs = x.shape[1]
    sx, st = mapminmax(x[split["train"]]), mapminmax(t[split["train"]])
    xs, ts = sx(x), st(t)
    target = "sin(x . a) + 0.5 cos(2 x1 x2)" if wide else "sin(2 x1) cos(x2)"
    print(f"# data: {args.rows} rows, y = {target} + N(0, {args.noise}^2), x ~ U[-1,1]^{n_inputs}, "
          f"data seed {args.data_seed}; split {len(split['train'])}/{len(split['validation'])}/"
          f"{len(split['test'])} (index files in {out_dir}); net {n_inputs}-{HIDDEN}-1 tanh/linear; "
          f"MSE of targets scaled by mapminmax on training rows; one thread each", flush=True)
    noise_floor = args.noise ** 2 * (2.0 / np.ptp(t[split["train"]])) ** 2
    print(f"# noise floor in scaled units: {noise_floor:.6g}", flush=True)

    rows = []
    for seed in seeds:
        runs = {}
        sk = [run_sklearn(xs, ts, split, seed, args.sk_max_iter, args.sk_ftol) for _ in range(args.repeats)]
        assert all(np.array_equal(s[1], sk[0][1]) for s in sk), "sklearn trajectory not deterministic"
        runs["sklearn-lbfgs"] = (np.min([s[0] for s in sk], axis=0), sk[0][1])
        sk_final = sk[0][2]
        print(f"# seed {seed} sklearn: {sk[0][3]} iterations, fit {min(s[4] for s in sk):.3f} s, "
              f"final val MSE {sk_final:.6g}, min val MSE {sk[0][1].min():.6g}", flush=True)
        if args.check_prefix and seed == seeds[0]:
            check_prefix(xs, ts, split, seed, [int(v) for v in args.check_prefix.split(",")], sk[0][1])
        for algorithm in algorithms:
            epochs = epochs_of.get(algorithm, args.epochs or args.scg_epochs)
            ps = [run_propsense(args.propsense, csv, files, algorithm, seed, epochs, out_dir, n_inputs)
                  for _ in range(args.repeats)]
            assert all(np.array_equal(q[1], ps[0][1]) for q in ps), "propsense not deterministic"
            n = min(len(q[0]) for q in ps)
            runs[f"propsense-{algorithm}"] = (np.min([q[0][:n] for q in ps], axis=0), ps[0][1][:n])
            s = ps[0][2]
            print(f"# seed {seed} propsense {algorithm}: {s['restarts'][0]['epochs']} epochs, "
                  f"stop {s['stop_reason']}, {runs[f'propsense-{algorithm}'][0][-1]:.3f} s, "
                  f"min val MSE {ps[0][1].min():.6g}", flush=True)
        best = min(m.min() for _, m in runs.values())
        targets = [("sk-final", sk_final)] + [(f"{f:g}x best", f * best) for f in factors]
        for label, target in targets:
            tt = {name: time_to(tm, ms, target) for name, (tm, ms) in runs.items()}
            rows.append((seed, label, target, tt))
            print(f"RESULT seed={seed} target={label.replace(' ', '')} mse={target:.6g} "
                  + " ".join(f"{k}={v:.6g}" for k, v in tt.items()), flush=True)

    print("\nwall time (s) to first reach the target validation MSE; ratio = sklearn / propsense")
    print(f"{'seed':>4} {'target':>10} {'MSE':>10} {'sklearn':>9} "
          + " ".join(f"{a:>9}" for a in algorithms) + " " + " ".join(f"{'sk/' + a:>9}" for a in algorithms))
    for seed, label, target, tt in rows:
        sk = tt["sklearn-lbfgs"]
        times = [tt[f"propsense-{a}"] for a in algorithms]
        print(f"{seed:>4} {label:>10} {target:10.4g} {sk:9.4f} " + " ".join(f"{v:9.4f}" for v in times)
              + " " + " ".join(f"{sk / v:9.1f}" for v in times))
    print("\nover seeds (seeds where both reached the target): median and geometric mean of the "
          "ratio; count with ratio >= 5")
    for label in dict.fromkeys(r[1] for r in rows):
        cells = []
        for name in (f"propsense-{a}" for a in algorithms):
            ratio = np.array([tt["sklearn-lbfgs"] / tt[name] for _, lab, _, tt in rows if lab == label])
            ratio = ratio[np.isfinite(ratio)]
            cells.append(f"sk/{name[10:]}: " + (f"median {np.median(ratio):5.1f} geomean "
                         f"{np.exp(np.mean(np.log(ratio))):5.1f} >=5 in {np.sum(ratio >= 5)}/"
                         f"{ratio.size}" if ratio.size else "never both reached"))
        print(f"{label:>10}  " + "   ".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
