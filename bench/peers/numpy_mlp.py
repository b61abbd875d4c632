"""Full-batch MSE gradient of a 2-H-1 tanh/linear MLP in vectorised numpy (float64), written for
speed: preallocated buffers and in-place ufuncs/matmuls (out=), so no temporaries per epoch."""
import numpy as np

from common import best_epoch_seconds, make_data, parse_args, report


def run(hidden, rows, seconds):
    x, t = make_data(rows)
    rng = np.random.default_rng(1)
    w1 = rng.uniform(-0.5, 0.5, (2, hidden))
    b1 = rng.uniform(-0.5, 0.5, hidden)
    w2 = rng.uniform(-0.5, 0.5, (hidden, 1))
    b2 = rng.uniform(-0.5, 0.5, 1)
    a1 = np.empty((rows, hidden))
    d1 = np.empty((rows, hidden))
    y = np.empty((rows, 1))
    g_w1 = np.empty_like(w1)
    g_w2 = np.empty_like(w2)
    scale = 2.0 / rows

    def epoch():
        np.matmul(x, w1, out=a1)
        np.add(a1, b1, out=a1)
        np.tanh(a1, out=a1)
        np.matmul(a1, w2, out=y)
        np.add(y, b2, out=y)
        np.subtract(y, t, out=y)    # y now holds the error e
        cost = np.dot(y[:, 0], y[:, 0]) / rows
        np.multiply(y, scale, out=y)  # dcost/dy
        np.matmul(a1.T, y, out=g_w2)
        g_b2 = y.sum(axis=0)
        np.matmul(y, w2.T, out=d1)
        np.multiply(a1, a1, out=a1)  # a1 <- a1^2 (a1 not needed afterwards)
        np.subtract(1.0, a1, out=a1)
        np.multiply(d1, a1, out=d1)
        np.matmul(x.T, d1, out=g_w1)
        g_b1 = d1.sum(axis=0)
        return cost, g_b1, g_b2

    return best_epoch_seconds(epoch, seconds)


def dgemm_probe(seconds):
    """numpy's (OpenBLAS) 384^3 dgemm rate: the machine's attainable GEMM rate on one thread."""
    a = np.random.default_rng(3).uniform(-1, 1, (384, 384))
    b = np.random.default_rng(4).uniform(-1, 1, (384, 384))
    c = np.empty((384, 384))
    best = best_epoch_seconds(lambda: np.matmul(a, b, out=c), seconds)
    return 2.0 * 384 ** 3 / best


if __name__ == "__main__":
    rows_list, hidden_list, seconds = parse_args()
    print(f"RESULT impl=numpy_dgemm gflops={dgemm_probe(max(0.3, seconds / 2)) * 1e-9:.4f}", flush=True)
    for h in hidden_list:
        for n in rows_list:
            report("numpy", h, n, run(h, n, seconds))
