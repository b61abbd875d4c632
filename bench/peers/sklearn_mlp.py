"""The gradient scikit-learn's MLPRegressor evaluates once per L-BFGS function call
(MLPRegressor._backprop: forward pass, squared loss, back-propagation), tanh hidden layer,
alpha = 0, float64. Uses the estimator's internal methods after its own initialisation."""
import numpy as np
from sklearn.neural_network import MLPRegressor

from common import best_epoch_seconds, make_data, parse_args, report


def run(hidden, rows, seconds):
    x, t = make_data(rows)
    mlp = MLPRegressor(hidden_layer_sizes=(hidden,), activation="tanh", solver="lbfgs", alpha=0.0,
                       random_state=1)
    layer_units = [x.shape[1], hidden, 1]
    mlp._random_state = np.random.RandomState(1)  # what fit() sets up before _initialize
    mlp._initialize(t, layer_units, x.dtype)
    activations = [x] + [None] * (len(layer_units) - 1)
    deltas = [None] * (len(activations) - 1)
    coef_grads = [np.empty((n_in, n_out), dtype=x.dtype)
                  for n_in, n_out in zip(layer_units[:-1], layer_units[1:])]
    intercept_grads = [np.empty(n_out, dtype=x.dtype) for n_out in layer_units[1:]]

    def epoch():
        return mlp._backprop(x, t, activations, deltas, coef_grads, intercept_grads)

    return best_epoch_seconds(epoch, seconds)


if __name__ == "__main__":
    rows_list, hidden_list, seconds = parse_args()
    for h in hidden_list:
        for n in rows_list:
            report("sklearn", h, n, run(h, n, seconds))
