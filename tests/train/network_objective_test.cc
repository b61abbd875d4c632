#include "propsense/train/network_objective.h"

#include <atomic>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "propsense/train/error.h"
#include "propsense/train/gradient_check.h"

namespace propsense::train {
namespace {

const std::vector<Activation> kAll = {Activation::kTanh, Activation::kLogistic,
                                      Activation::kLinear, Activation::kRelu,
                                      Activation::kElliott};

Matrix RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
  return m;
}

struct Case {
  NetworkSpec spec;
  double regularization = 0.0;
  std::string name;
};

// Every activation (hidden, and as output), 1-3 hidden layers, shortcut on/off, r = 0 and 0.2.
std::vector<Case> AllCases() {
  std::vector<Case> cases;
  const std::vector<std::vector<int>> depths = {{4}, {4, 3}, {3, 4, 2}};
  for (Activation hidden : kAll) {
    for (Activation output : {Activation::kLinear, hidden}) {
      for (const std::vector<int>& sizes : depths) {
        for (bool shortcut : {false, true}) {
          for (double r : {0.0, 0.2}) {
            Case c;
            c.spec.num_inputs = 3;
            c.spec.hidden_sizes = sizes;
            c.spec.num_outputs = 2;
            c.spec.hidden_activations.assign(sizes.size(), hidden);
            c.spec.output_activation = output;
            c.spec.shortcut = shortcut;
            c.regularization = r;
            c.name = c.spec.ToString() + " r=" + std::to_string(r);
            cases.push_back(c);
          }
        }
      }
    }
  }
  return cases;
}

Vector InitialParameters(const NetworkSpec& spec, std::uint64_t seed) {
  Vector x;
  InitializeParameters(spec, {Initialization::kUniform, 0.9, seed}, &x);
  return x;
}

NetworkObjective MakeObjective(const Case& c, Eigen::Index samples, std::uint64_t seed) {
  return NetworkObjective(c.spec, RandomMatrix(c.spec.num_inputs, samples, seed),
                          RandomMatrix(c.spec.num_outputs, samples, seed + 1), c.regularization);
}

TEST(NetworkObjective, GradientMatchesCentralDifferencesForEveryConfiguration) {
  std::uint64_t seed = 100;
  for (const Case& c : AllCases()) {
    // Blocks of 16 and a last one of 13: full SIMD vectors plus scalar tails for every
    // instruction set (2, 4 or 8 doubles per vector).
    NetworkObjective objective = MakeObjective(c, 29, seed);
    objective.set_block_size(16);
    const Vector x = InitialParameters(c.spec, seed++);
    const GradientCheckResult check = CheckGradient(objective, x, {1e-6, 1e-7});
    EXPECT_TRUE(check.passed) << c.name << ": " << check.ToString();
  }
}

// Both back ends (the BLAS one where built; the Eigen one always), Jacobian slices of 8 samples
// made of forward blocks of 3 (ragged last block and slice), and two chunks.
TEST(NetworkObjective, NormalEquationsMatchAFiniteDifferenceJacobianForEveryConfiguration) {
  std::uint64_t seed = 500;
  for (const Case& c : AllCases()) {
    for (bool blas : {false, true}) {
      NetworkObjectiveOptions options;
      options.regularization = c.regularization;
      options.use_blas = blas;
      options.threads = 2;
      options.min_work_per_chunk = 0.0;
      options.first_layer_pairs = NetworkObjectiveOptions::FirstLayerPairs::kAlways;
      NetworkObjective objective(c.spec, RandomMatrix(c.spec.num_inputs, 21, seed),
                                 RandomMatrix(c.spec.num_outputs, 21, seed + 1), options);
      objective.set_block_size(3);
      objective.set_jacobian_block_size(8);
      const Vector x = InitialParameters(c.spec, seed);
      const ResidualFunction residuals = [&objective](const Eigen::Ref<const Vector>& p,
                                                      Vector* r) { objective.Residuals(p, r); };
      const NormalEquationsCheckResult check =
          CheckNormalEquations(objective, residuals, x, {1e-6, 1e-7});
      EXPECT_TRUE(check.passed) << c.name << " blas " << blas << ": " << check.ToString();
      EXPECT_EQ(objective.last_chunks(), 2);
      EXPECT_EQ(objective.uses_blas(), blas && NetworkObjectiveHasBlas());
      EXPECT_EQ(objective.uses_first_layer_pairs(), objective.uses_blas()) << c.name;
    }
    ++seed;
  }
}

// One test per SIMD kernel set (1 = AVX2+FMA, 2 = AVX-512F) against the SSE2 kernel and central
// differences; a CPU without the instructions shows the test as SKIPPED with the reason.
void ExpectKernelMatchesSse2(int kernel, const char* name) {
  NetworkSpec spec;
  spec.num_inputs = 3;
  spec.hidden_sizes = {6, 5};
  spec.num_outputs = 2;
  spec.shortcut = true;
  NetworkObjective objective(spec, RandomMatrix(3, 61, 31), RandomMatrix(2, 61, 32));
  objective.set_block_size(24);
  const Vector x = InitialParameters(spec, 33);
  double reference_cost = 0.0;
  Vector reference;
  ASSERT_TRUE(SetNetworkKernelForTesting(0));
  objective.Evaluate(x, &reference_cost, &reference);
  EXPECT_TRUE(CheckGradient(objective, x, {1e-6, 1e-7}).passed) << NetworkKernelName();
  if (!SetNetworkKernelForTesting(kernel)) {
    ASSERT_TRUE(SetNetworkKernelForTesting(-1));
    GTEST_SKIP() << "this CPU lacks " << name << "; its kernel cannot run here";
  }
  double cost = 0.0;
  Vector gradient;
  objective.Evaluate(x, &cost, &gradient);
  EXPECT_NEAR(cost, reference_cost, 1e-14) << NetworkKernelName();
  EXPECT_LT((gradient - reference).cwiseAbs().maxCoeff(), 1e-13) << NetworkKernelName();
  const GradientCheckResult check = CheckGradient(objective, x, {1e-6, 1e-7});
  EXPECT_TRUE(check.passed) << NetworkKernelName() << ": " << check.ToString();
  ASSERT_TRUE(SetNetworkKernelForTesting(-1));
}

TEST(NetworkObjective, Avx2KernelGivesTheSse2CheckedGradient) {
  ExpectKernelMatchesSse2(1, "AVX2+FMA");
}

TEST(NetworkObjective, Avx512KernelGivesTheSse2CheckedGradient) {
  ExpectKernelMatchesSse2(2, "AVX-512F");
}

TEST(NetworkObjective, WideLayersWithRaggedNeuronBlocksHaveCorrectGradients) {
  NetworkSpec spec;
  spec.num_inputs = 7;
  spec.hidden_sizes = {13, 9};
  spec.num_outputs = 3;
  spec.shortcut = true;
  NetworkObjective objective(spec, RandomMatrix(7, 53, 77), RandomMatrix(3, 53, 78), 0.05);
  const Vector x = InitialParameters(spec, 79);
  const GradientCheckResult check = CheckGradient(objective, x, {1e-6, 1e-7});
  EXPECT_TRUE(check.passed) << check.ToString();
  const ResidualFunction residuals = [&objective](const Eigen::Ref<const Vector>& p, Vector* r) {
    objective.Residuals(p, r);
  };
  const NormalEquationsCheckResult normal = CheckNormalEquations(objective, residuals, x, {1e-6, 1e-7});
  EXPECT_TRUE(normal.passed) << normal.ToString();
}

TEST(NetworkObjective, CostIsTheRegularisedMeanSquaredErrorOfThePredictions) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {6};
  spec.num_outputs = 2;
  const Matrix inputs = RandomMatrix(2, 1500, 1);
  const Matrix targets = RandomMatrix(2, 1500, 2);
  const double r = 0.3;
  NetworkObjective objective(spec, inputs, targets, r);
  const Vector x = InitialParameters(spec, 3);
  Network net(spec);
  net.set_parameters(x);
  Matrix y;
  net.Predict(inputs, &y);
  const double mse = (y - targets).squaredNorm() / 3000.0;
  const double msw = x.squaredNorm() / static_cast<double>(x.size());
  double cost = 0.0;
  ASSERT_TRUE(objective.Evaluate(x, &cost, nullptr));
  EXPECT_NEAR(cost, (1 - r) * mse + r * msw, 1e-14);  // MATLAB performParam.regularization
  EXPECT_NEAR(objective.last_mse(), mse, 1e-14);
  EXPECT_EQ(objective.num_residuals(), 3000);
  EXPECT_EQ(objective.num_samples(), 1500);
}

TEST(NetworkObjective, NormalEquationsAreConsistentWithCostAndGradient) {
  for (double r : {0.0, 0.25}) {
    NetworkSpec spec;
    spec.num_inputs = 2;
    spec.hidden_sizes = {5, 3};
    spec.num_outputs = 2;
    spec.shortcut = true;
    NetworkObjective objective(spec, RandomMatrix(2, 700, 4), RandomMatrix(2, 700, 5), r);
    const Vector x = InitialParameters(spec, 6);
    double cost = 0.0;
    Vector gradient;
    ASSERT_TRUE(objective.Evaluate(x, &cost, &gradient));
    double sum_squares = 0.0;
    Vector jt_r;
    Matrix jt_j;
    ASSERT_TRUE(objective.EvaluateNormalEquations(x, &sum_squares, &jt_r, &jt_j));
    const double m = static_cast<double>(objective.num_residuals());
    EXPECT_NEAR(sum_squares / m, cost, 1e-13);
    EXPECT_LT((2.0 / m * jt_r - gradient).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_EQ((jt_j - jt_j.transpose()).cwiseAbs().maxCoeff(), 0.0);  // exactly symmetric
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(jt_j);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-10 * eigen.eigenvalues().maxCoeff());
  }
}

TEST(NetworkObjective, BlockSizeDoesNotChangeTheResult) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {10};
  spec.num_outputs = 1;
  NetworkObjective objective(spec, RandomMatrix(2, 2049, 7), RandomMatrix(1, 2049, 8));
  const Vector x = InitialParameters(spec, 9);
  double cost_default = 0.0;
  Vector gradient_default;
  objective.Evaluate(x, &cost_default, &gradient_default);
  for (Eigen::Index block : {1, 7, 64, 5000}) {
    objective.set_block_size(block);
    double cost = 0.0;
    Vector gradient;
    objective.Evaluate(x, &cost, &gradient);
    EXPECT_NEAR(cost, cost_default, 1e-14) << block;
    EXPECT_LT((gradient - gradient_default).cwiseAbs().maxCoeff(), 1e-14) << block;
  }
}

// One sample's cost as a DifferentiableFunction, to check EvaluateSample with central differences.
class SampleCost final : public DifferentiableFunction {
 public:
  SampleCost(NetworkObjective* objective, Eigen::Index sample)
      : objective_(objective), sample_(sample) {}
  Eigen::Index num_parameters() const override { return objective_->num_parameters(); }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    return objective_->EvaluateSample(x, sample_, cost, gradient);
  }

 private:
  NetworkObjective* objective_;
  Eigen::Index sample_;
};

TEST(NetworkObjective, SampleGradientMatchesCentralDifferencesAndAveragesToTheBatch) {
  std::uint64_t seed = 900;
  for (const Case& c : AllCases()) {
    if (c.spec.hidden_sizes.size() == 2) continue;  // 1 and 3 hidden layers suffice here
    NetworkObjective objective = MakeObjective(c, 6, seed);
    const Vector x = InitialParameters(c.spec, seed++);
    SampleCost sample(&objective, 4);
    const GradientCheckResult check = CheckGradient(sample, x, {1e-6, 1e-7});
    EXPECT_TRUE(check.passed) << c.name << ": " << check.ToString();

    double mean_cost = 0.0;
    Vector mean_gradient = Vector::Zero(x.size());
    for (Eigen::Index s = 0; s < 6; ++s) {
      double cost = 0.0;
      Vector gradient;
      ASSERT_TRUE(objective.EvaluateSample(x, s, &cost, &gradient));
      mean_cost += cost / 6.0;
      mean_gradient += gradient / 6.0;
    }
    double batch_cost = 0.0;
    Vector batch_gradient;
    ASSERT_TRUE(objective.Evaluate(x, &batch_cost, &batch_gradient));
    EXPECT_NEAR(mean_cost, batch_cost, 1e-14) << c.name;
    EXPECT_LT((mean_gradient - batch_gradient).cwiseAbs().maxCoeff(), 1e-14) << c.name;
  }
}

TEST(NetworkObjective, RejectsInconsistentDataWithAClearMessage) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {3};
  spec.num_outputs = 1;
  auto message = [&](const Matrix& in, const Matrix& out, double r) {
    try {
      NetworkObjective objective(spec, in, out, r);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Matrix::Zero(3, 5), Matrix::Zero(1, 5), 0).find("num_inputs"), std::string::npos);
  EXPECT_NE(message(Matrix::Zero(2, 5), Matrix::Zero(2, 5), 0).find("num_outputs"), std::string::npos);
  EXPECT_NE(message(Matrix::Zero(2, 5), Matrix::Zero(1, 4), 0).find("samples"), std::string::npos);
  EXPECT_NE(message(Matrix::Zero(2, 0), Matrix::Zero(1, 0), 0).find("no samples"), std::string::npos);
  EXPECT_NE(message(Matrix::Zero(2, 5), Matrix::Zero(1, 5), 1.5).find("regularization"),
            std::string::npos);
  NetworkObjective objective(spec, Matrix::Zero(2, 5), Matrix::Zero(1, 5));
  double cost = 0.0;
  EXPECT_THROW(objective.EvaluateSample(Vector::Zero(13), 5, &cost, nullptr), InputError);
}

TEST(NetworkObjective, ReportsNonFiniteCost) {
  NetworkSpec spec;
  spec.num_inputs = 1;
  spec.hidden_sizes = {2};
  spec.num_outputs = 1;
  NetworkObjective objective(spec, Matrix::Ones(1, 3), Matrix::Ones(1, 3));
  Vector x = Vector::Zero(7);
  x(6) = std::numeric_limits<double>::infinity();  // output bias
  double cost = 0.0;
  Vector gradient;
  EXPECT_FALSE(objective.Evaluate(x, &cost, &gradient));
}

// Everything one evaluation returns, to compare bit for bit or to a tolerance.
struct Evaluation {
  double cost = 0.0;
  Vector gradient;
  double forward_cost = 0.0;
  double sum_squares = 0.0;
  Vector jt_r;
  Matrix jt_j;
};

Evaluation EvaluateAll(NetworkObjective& objective, const Vector& x) {
  Evaluation e;
  EXPECT_TRUE(objective.Evaluate(x, &e.cost, &e.gradient));
  EXPECT_TRUE(objective.Evaluate(x, &e.forward_cost, nullptr));
  EXPECT_TRUE(objective.EvaluateNormalEquations(x, &e.sum_squares, &e.jt_r, &e.jt_j));
  return e;
}

double Relative(const Matrix& a, const Matrix& b) { return (a - b).norm() / b.norm(); }

NetworkSpec WideSpec() {
  NetworkSpec spec;
  spec.num_inputs = 4;
  spec.hidden_sizes = {9, 5};
  spec.num_outputs = 2;
  spec.shortcut = true;
  return spec;
}

// A starter whose every start fails as under a PID limit (std::system_error, EAGAIN).
std::thread NeverStarts(std::function<void()>) {
  throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
}

// The same thread count gives the same bits (run to run, and whether or not the threads could be
// started: the chunks are fixed by the count); 1, 2 and 3 threads agree to rounding; both back
// ends agree to rounding.
TEST(NetworkObjective, ThreadCountFixesTheBitsAndAnyCountAgreesToRounding) {
  const NetworkSpec spec = WideSpec();
  const Matrix inputs = RandomMatrix(4, 3001, 41);
  const Matrix targets = RandomMatrix(2, 3001, 42);
  const Vector x = InitialParameters(spec, 43);
  for (double r : {0.0, 0.1}) {
    for (bool blas : {false, true}) {
      NetworkObjectiveOptions options;
      options.regularization = r;
      options.use_blas = blas;
      options.min_work_per_chunk = 0.0;
      options.first_layer_pairs = NetworkObjectiveOptions::FirstLayerPairs::kAlways;
      NetworkObjective single(spec, inputs, targets, options);
      single.set_block_size(40);
      const Evaluation one = EvaluateAll(single, x);
      EXPECT_EQ(single.last_chunks(), 1);
      for (int threads : {2, 3}) {
        options.threads = threads;
        NetworkObjective multi(spec, inputs, targets, options);
        multi.set_block_size(40);
        const Evaluation a = EvaluateAll(multi, x);
        EXPECT_EQ(multi.last_chunks(), threads);
        EXPECT_FALSE(multi.last_thread_start_failed());
        const Evaluation b = EvaluateAll(multi, x);
        options.start_thread = NeverStarts;
        NetworkObjective failing(spec, inputs, targets, options);
        failing.set_block_size(40);
        const Evaluation c = EvaluateAll(failing, x);
        EXPECT_TRUE(failing.last_thread_start_failed());
        options.start_thread = StartStdThread;
        for (const Evaluation* e : {&b, &c}) {
          EXPECT_EQ(e->cost, a.cost);
          EXPECT_EQ(e->forward_cost, a.forward_cost);
          EXPECT_EQ(e->sum_squares, a.sum_squares);
          EXPECT_TRUE(e->gradient == a.gradient) << threads;
          EXPECT_TRUE(e->jt_r == a.jt_r) << threads;
          EXPECT_TRUE(e->jt_j == a.jt_j) << threads;
        }
        EXPECT_NEAR(a.cost, one.cost, 1e-13 * one.cost);
        EXPECT_NEAR(a.forward_cost, one.forward_cost, 1e-13 * one.cost);
        EXPECT_NEAR(a.sum_squares, one.sum_squares, 1e-13 * one.sum_squares);
        EXPECT_LT(Relative(a.gradient, one.gradient), 1e-12) << threads;
        EXPECT_LT(Relative(a.jt_r, one.jt_r), 1e-12) << threads;
        EXPECT_LT(Relative(a.jt_j, one.jt_j), 1e-12) << threads;
        EXPECT_EQ((a.jt_j - a.jt_j.transpose()).cwiseAbs().maxCoeff(), 0.0);
      }
    }
    // The BLAS and the Eigen back ends: the same sums in a different order.
    NetworkObjectiveOptions eigen;
    eigen.regularization = r;
    eigen.use_blas = false;
    NetworkObjectiveOptions blas = eigen;
    blas.use_blas = true;
    NetworkObjective by_eigen(spec, inputs, targets, eigen);
    NetworkObjective by_blas(spec, inputs, targets, blas);
    blas.first_layer_pairs = NetworkObjectiveOptions::FirstLayerPairs::kNever;
    NetworkObjective by_plain_dsyrk(spec, inputs, targets, blas);
    EXPECT_FALSE(by_blas.uses_first_layer_pairs());  // automatic: too small to pay
    blas.first_layer_pairs = NetworkObjectiveOptions::FirstLayerPairs::kAlways;
    NetworkObjective by_pairs(spec, inputs, targets, blas);
    EXPECT_EQ(by_pairs.uses_first_layer_pairs(), NetworkObjectiveHasBlas());
    EXPECT_FALSE(by_plain_dsyrk.uses_first_layer_pairs());
    EXPECT_FALSE(by_eigen.uses_first_layer_pairs());
    const Evaluation e = EvaluateAll(by_eigen, x);
    for (NetworkObjective* objective : {&by_blas, &by_plain_dsyrk, &by_pairs}) {
      const Evaluation b = EvaluateAll(*objective, x);
      EXPECT_LT(Relative(b.jt_j, e.jt_j), 1e-12);
      EXPECT_LT(Relative(b.jt_r, e.jt_r), 1e-12);
      EXPECT_NEAR(b.sum_squares, e.sum_squares, 1e-13 * e.sum_squares);
    }
  }
}

// Below the threshold a chunk would not pay for its thread: the count follows
// floor(samples x work per sample / min_work_per_chunk), at least 1, at most the count asked for.
TEST(NetworkObjective, SmallProblemsStaySingleThreaded) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {10};
  spec.num_outputs = 1;  // P = 41
  const Eigen::Index p = 41;
  NetworkObjectiveOptions options;
  options.threads = 4;
  options.min_work_per_chunk = 1000.0 * p;  // 1000 samples per chunk for Evaluate
  for (Eigen::Index samples : {500, 1999, 2000, 3500, 9000}) {
    NetworkObjective objective(spec, RandomMatrix(2, samples, 1), RandomMatrix(1, samples, 2),
                               options);
    ASSERT_EQ(objective.num_parameters(), p);
    const Vector x = InitialParameters(spec, 3);
    double cost = 0.0;
    Vector gradient;
    ASSERT_TRUE(objective.Evaluate(x, &cost, &gradient));
    const int expected = static_cast<int>(std::clamp<Eigen::Index>(samples / 1000, 1, 4));
    EXPECT_EQ(objective.last_chunks(), expected) << samples;
    // The normal equations weigh a sample by P^2 / 10 + 2 P.
    double sum_squares = 0.0;
    Vector jt_r;
    Matrix jt_j;
    ASSERT_TRUE(objective.EvaluateNormalEquations(x, &sum_squares, &jt_r, &jt_j));
    const double ne_work = static_cast<double>(samples) * (41.0 * 41.0 / 10.0 + 2.0 * 41.0);
    const int ne_expected =
        static_cast<int>(std::clamp(std::floor(ne_work / (1000.0 * 41.0)), 1.0, 4.0));
    EXPECT_EQ(objective.last_chunks(), ne_expected) << samples;
  }
  // The default threshold keeps a 2-10-1 net's gradient on 10 000 rows on one thread and splits
  // 50 000 rows.
  options = NetworkObjectiveOptions{};
  options.threads = 2;
  for (const auto& [rows, chunks] : std::vector<std::pair<Eigen::Index, int>>{{10000, 1}, {50000, 2}}) {
    NetworkObjective objective(spec, RandomMatrix(2, rows, 1), RandomMatrix(1, rows, 2), options);
    double cost = 0.0;
    Vector gradient;
    objective.Evaluate(InitialParameters(spec, 3), &cost, &gradient);
    EXPECT_EQ(objective.last_chunks(), chunks) << rows;
  }
}

// The automatic choice of the pair products (BLAS path): wide inputs and many neurons qualify.
TEST(NetworkObjective, FirstLayerPairsAreUsedWhereTheySaveWork) {
  for (const auto& [inputs, hidden, expected] :
       std::vector<std::tuple<int, int, bool>>{{16, 50, true}, {16, 10, true}, {2, 10, false},
                                               {2, 30, false}, {4, 20, false}}) {
    NetworkSpec spec;
    spec.num_inputs = inputs;
    spec.hidden_sizes = {hidden};
    spec.num_outputs = 1;
    NetworkObjective objective(spec, RandomMatrix(inputs, 10, 1), RandomMatrix(1, 10, 2));
    EXPECT_EQ(objective.uses_first_layer_pairs(), expected && NetworkObjectiveHasBlas())
        << inputs << "-" << hidden << "-1";
  }
}

TEST(NetworkObjective, RejectsANegativeThreadCount) {
  NetworkSpec spec;
  spec.num_inputs = 1;
  spec.hidden_sizes = {2};
  spec.num_outputs = 1;
  NetworkObjectiveOptions options;
  options.threads = -1;
  try {
    NetworkObjective objective(spec, Matrix::Ones(1, 3), Matrix::Ones(1, 3), options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  NetworkObjective objective(spec, Matrix::Ones(1, 3), Matrix::Ones(1, 3));
  EXPECT_THROW(objective.set_threads(-2), InputError);
  objective.set_threads(0);  // every hardware thread: accepted
}

}  // namespace
}  // namespace propsense::train
