"""Shared helpers of the python peers: data, timing, result lines (see scripts/bench_peers.sh)."""
import time

import numpy as np


def make_data(rows, seed=2024):
    """y = sin(2 x1) cos(x2) on inputs uniform in [-1, 1]; samples are rows (numpy's natural layout)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, size=(rows, 2))
    t = (np.sin(2.0 * x[:, 0]) * np.cos(x[:, 1])).reshape(-1, 1)
    return np.ascontiguousarray(x), np.ascontiguousarray(t)


def best_epoch_seconds(epoch, seconds):
    """Best process-CPU time of one call of epoch() over batches of >= 0.02 s, for `seconds` of
    CPU time in total (CPU time, as the C++ benchmark: the machine may be shared)."""
    clock = time.process_time
    epoch()  # warm-up
    best = float("inf")
    start = clock()
    while clock() - start < seconds:
        t0 = clock()
        count = 0
        while True:
            epoch()
            count += 1
            if clock() - t0 >= 0.02:
                break
        best = min(best, (clock() - t0) / count)
    return best


def report(impl, hidden, rows, epoch_seconds):
    print(f"RESULT impl={impl} net=2-{hidden}-1 rows={rows} samples_per_s={rows / epoch_seconds:.6g}",
          flush=True)


def parse_args():
    import argparse
    parser = argparse.ArgumentParser()
    parser.add_argument("--rows", default="1000,10000,100000")
    parser.add_argument("--hidden", default="10,30")
    parser.add_argument("--seconds", type=float, default=1.0)
    args = parser.parse_args()
    return ([int(v) for v in args.rows.split(",")], [int(v) for v in args.hidden.split(",")],
            args.seconds)
