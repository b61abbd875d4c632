/* Full-batch gradient epochs of a 2-H-1 net in FANN (libdoublefann, double precision):
 * fann_train_epoch with FANN_TRAIN_BATCH (forward, MSE, back-propagation, slope accumulation
 * over all rows, then one weight update). Hidden FANN_SIGMOID_SYMMETRIC (tanh), output linear,
 * linear error function (plain MSE), and a small learning rate: FANN's default 0.7 diverges on
 * this problem and only the speed of an epoch is measured.
 *   fann_batch ROWS_LIST HIDDEN_LIST SECONDS     e.g. fann_batch 1000,10000 10,30 1.0 */
#include <doublefann.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts); /* CPU time, as the other benchmarks */
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static unsigned long long state = 2024;
static double uniform_pm1(void) { /* splitmix64 */
  unsigned long long z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return -1.0 + 2.0 * (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static double run(unsigned hidden, unsigned rows, double seconds) {
  struct fann *ann = fann_create_standard(3, 2, hidden, 1);
  struct fann_train_data *data = fann_create_train(rows, 2, 1);
  for (unsigned i = 0; i < rows; ++i) {
    const double x1 = uniform_pm1(), x2 = uniform_pm1();
    data->input[i][0] = x1;
    data->input[i][1] = x2;
    data->output[i][0] = sin(2.0 * x1) * cos(x2);
  }
  fann_set_activation_function_hidden(ann, FANN_SIGMOID_SYMMETRIC);
  fann_set_activation_function_output(ann, FANN_LINEAR);
  fann_set_activation_steepness_hidden(ann, 1.0);
  fann_set_train_error_function(ann, FANN_ERRORFUNC_LINEAR);
  fann_set_training_algorithm(ann, FANN_TRAIN_BATCH);
  fann_set_learning_rate(ann, 1e-3f);
  fann_randomize_weights(ann, -0.5, 0.5);
  fann_train_epoch(ann, data); /* warm-up */
  double best = 1e300;
  const double start = now_s();
  float mse = 0.0f;
  while (now_s() - start < seconds) {
    const double t0 = now_s();
    long count = 0;
    do {
      mse = fann_train_epoch(ann, data);
      ++count;
    } while (now_s() - t0 < 0.02);
    const double per = (now_s() - t0) / (double)count;
    if (per < best) best = per;
  }
  if (!isfinite(mse)) fprintf(stderr, "fann: non-finite MSE\n");
  fann_destroy_train(data);
  fann_destroy(ann);
  return best;
}

int main(int argc, char **argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s ROWS_LIST HIDDEN_LIST SECONDS\n", argv[0]);
    return 2;
  }
  const double seconds = atof(argv[3]);
  char hidden_list[256];
  strncpy(hidden_list, argv[2], sizeof hidden_list - 1);
  hidden_list[sizeof hidden_list - 1] = '\0';
  for (char *h = strtok(hidden_list, ","); h != NULL; h = strtok(NULL, ",")) {
    char rows_list[256];
    strncpy(rows_list, argv[1], sizeof rows_list - 1);
    rows_list[sizeof rows_list - 1] = '\0';
    char *save = NULL;
    for (char *r = strtok_r(rows_list, ",", &save); r != NULL; r = strtok_r(NULL, ",", &save)) {
      const unsigned hidden = (unsigned)atoi(h), rows = (unsigned)atoi(r);
      const double epoch = run(hidden, rows, seconds);
      printf("RESULT impl=fann net=2-%u-1 rows=%u samples_per_s=%.6g\n", hidden, rows,
             (double)rows / epoch);
      fflush(stdout);
    }
  }
  return 0;
}
