"""Full-batch MSE gradient of a 2-H-1 tanh/linear MLP in PyTorch (float64, one thread):
forward + loss.backward() per epoch, gradients reset with set_to_none."""
import torch

from common import best_epoch_seconds, make_data, parse_args, report


def run(hidden, rows, seconds):
    x_np, t_np = make_data(rows)
    x = torch.from_numpy(x_np)
    t = torch.from_numpy(t_np)
    torch.manual_seed(1)
    model = torch.nn.Sequential(torch.nn.Linear(2, hidden), torch.nn.Tanh(),
                                torch.nn.Linear(hidden, 1)).double()
    loss_fn = torch.nn.MSELoss()

    def epoch():
        for p in model.parameters():
            p.grad = None
        loss = loss_fn(model(x), t)
        loss.backward()
        return loss

    return best_epoch_seconds(epoch, seconds)


if __name__ == "__main__":
    torch.set_num_threads(1)
    rows_list, hidden_list, seconds = parse_args()
    for h in hidden_list:
        for n in rows_list:
            report("pytorch", h, n, run(h, n, seconds))
