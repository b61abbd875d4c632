#include "propsense/train/network.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

NetworkSpec Spec(int inputs, std::vector<int> hidden, int outputs, bool shortcut = false) {
  NetworkSpec spec;
  spec.num_inputs = inputs;
  spec.hidden_sizes = std::move(hidden);
  spec.num_outputs = outputs;
  spec.shortcut = shortcut;
  return spec;
}

std::string ErrorOf(const NetworkSpec& spec) {
  std::string error;
  EXPECT_FALSE(spec.IsValid(&error));
  return error;
}

TEST(NetworkSpec, ValidationNamesTheBadField) {
  EXPECT_TRUE(Spec(2, {10}, 1).IsValid(nullptr));
  EXPECT_NE(ErrorOf(Spec(0, {10}, 1)).find("num_inputs"), std::string::npos);
  EXPECT_NE(ErrorOf(Spec(2, {10}, 0)).find("num_outputs"), std::string::npos);
  EXPECT_NE(ErrorOf(Spec(2, {10, 0}, 1)).find("hidden_sizes[1]"), std::string::npos);
  NetworkSpec activations = Spec(2, {4, 3}, 1);
  activations.hidden_activations = {Activation::kTanh};
  EXPECT_NE(ErrorOf(activations).find("hidden_activations"), std::string::npos);
  EXPECT_NE(ErrorOf(Spec(2, {}, 1, true)).find("shortcut"), std::string::npos);
  EXPECT_THROW(Network(Spec(2, {-1}, 1)), InputError);
}

TEST(NetworkSpec, CountsWeightsBiasesAndShortcuts) {
  EXPECT_EQ(Spec(2, {10}, 1).num_parameters(), 2 * 10 + 10 + 10 + 1);
  EXPECT_EQ(Spec(2, {30}, 1).num_parameters(), 121);
  EXPECT_EQ(Spec(2, {10}, 1, true).num_parameters(), 41 + 2);
  EXPECT_EQ(Spec(3, {5, 4}, 2).num_parameters(), (3 + 1) * 5 + (5 + 1) * 4 + (4 + 1) * 2);
  EXPECT_EQ(Spec(4, {}, 3).num_parameters(), (4 + 1) * 3);
  EXPECT_EQ(Spec(2, {10}, 1).hidden_activation(0), Activation::kTanh);
  EXPECT_EQ(Spec(2, {10}, 1).ToString(), "2-10-1 tansig/purelin");
}

TEST(NetworkSpec, LayoutPlacesEachLayerAsWeightsThenBiasThenShortcut) {
  const std::vector<LayerLayout> layout = ComputeLayout(Spec(2, {3}, 1, true));
  ASSERT_EQ(layout.size(), 2u);
  EXPECT_EQ(layout[0].offset, 0);
  EXPECT_EQ(layout[0].bias_offset(), 6);
  EXPECT_EQ(layout[1].offset, 9);
  EXPECT_EQ(layout[1].bias_offset(), 12);
  EXPECT_EQ(layout[1].shortcut_offset(), 13);
  EXPECT_EQ(layout[1].offset + layout[1].size(), 15);
}

// A 2-2-1 tansig/purelin net evaluated by hand with std::tanh.
TEST(Network, PredictMatchesAHandComputedTwoTwoOneNet) {
  Network net(Spec(2, {2}, 1));
  Vector p(9);
  // W1 (column-major) = [0.5 -1; 2 0.25], b1 = [0.1, -0.2], W2 = [1.5 -0.5], b2 = 0.3.
  p << 0.5, 2.0, -1.0, 0.25, 0.1, -0.2, 1.5, -0.5, 0.3;
  net.set_parameters(p);
  Matrix x(2, 2);
  x << 1.0, -0.5,
       2.0, 0.75;
  Matrix y;
  net.Predict(x, &y);
  ASSERT_EQ(y.rows(), 1);
  ASSERT_EQ(y.cols(), 2);
  const double y0 = 1.5 * std::tanh(0.5 * 1 - 1 * 2 + 0.1) - 0.5 * std::tanh(2 * 1 + 0.25 * 2 - 0.2) + 0.3;
  const double y1 = 1.5 * std::tanh(0.5 * -0.5 - 1 * 0.75 + 0.1) -
                    0.5 * std::tanh(2 * -0.5 + 0.25 * 0.75 - 0.2) + 0.3;
  EXPECT_NEAR(y(0, 0), y0, 1e-15);
  EXPECT_NEAR(y(0, 1), y1, 1e-15);
  EXPECT_NEAR(net.weights(0)(0, 1), -1.0, 0.0);
  EXPECT_EQ(net.bias(1)(0), 0.3);
}

TEST(Network, ShortcutWeightsAddTheInputsDirectlyToTheOutput) {
  Network net(Spec(2, {2}, 1, true));
  Vector p(11);
  p << 0.5, 2.0, -1.0, 0.25, 0.1, -0.2, 1.5, -0.5, 0.3, 0.7, -0.9;
  net.set_parameters(p);
  Matrix x(2, 1);
  x << 1.0, 2.0;
  Matrix y;
  net.Predict(x, &y);
  const double expected = 1.5 * std::tanh(-1.4) - 0.5 * std::tanh(2.3) + 0.3 + 0.7 * 1.0 - 0.9 * 2.0;
  EXPECT_NEAR(y(0, 0), expected, 1e-15);
  EXPECT_EQ(net.shortcut_weights()(0, 1), -0.9);
}

TEST(Network, PredictHandlesManyColumnsAndDeepNets) {
  NetworkSpec spec = Spec(3, {4, 5, 3}, 2);
  spec.hidden_activations = {Activation::kElliott, Activation::kLogistic, Activation::kRelu};
  spec.output_activation = Activation::kTanh;
  Network net(spec);
  net.Initialize({Initialization::kUniform, 0.8, 5});
  Matrix x = Matrix::Random(3, 1300);
  Matrix y;
  net.Predict(x, &y);
  // Column 1234 recomputed one layer at a time with the scalar definitions.
  Vector a = x.col(1234);
  for (std::size_t l = 0; l < 4; ++l) {
    Vector z = net.weights(l) * a + net.bias(l);
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = ActivationValue(spec.layer_activation(l), z(i));
    a = z;
  }
  EXPECT_NEAR((y.col(1234) - a).cwiseAbs().maxCoeff(), 0.0, 1e-14);
}

TEST(Network, RejectsWrongSizedParametersAndInputs) {
  Network net(Spec(2, {3}, 1));
  EXPECT_THROW(net.set_parameters(Vector::Zero(12)), InputError);
  Matrix y;
  EXPECT_THROW(net.Predict(Matrix::Zero(3, 4), &y), InputError);
}

TEST(Network, NguyenWidrowGivesEachHiddenNeuronTheMethodsWeightNorm) {
  for (const auto& [inputs, hidden] : {std::pair{2, 10}, std::pair{3, 20}, std::pair{1, 5}}) {
    Network net(Spec(inputs, {hidden}, 1));
    net.Initialize({Initialization::kNguyenWidrow, 0.5, 42});
    // Nguyen & Widrow (1990): beta = 0.7 H^(1/n).
    const double beta = 0.7 * std::pow(hidden, 1.0 / inputs);
    const Eigen::Map<const Matrix> w = net.weights(0);
    for (int j = 0; j < hidden; ++j) EXPECT_NEAR(w.row(j).norm(), beta, 1e-12);
    const Eigen::Map<const Vector> b = net.bias(0);
    // Biases spread evenly over [-beta, beta] (MATLAB calcnw): |b_j| = beta |2j/(H-1) - 1|.
    for (int j = 0; j < hidden; ++j) {
      EXPECT_NEAR(std::abs(b(j)), beta * std::abs(2.0 * j / (hidden - 1) - 1.0), 1e-12);
    }
    // Linear output layer: uniform in [-0.5, 0.5].
    EXPECT_LE(net.weights(1).cwiseAbs().maxCoeff(), 0.5);
  }
}

TEST(Network, NguyenWidrowDirectionsAreSpreadNotAligned) {
  Network net(Spec(2, {200}, 1));
  net.Initialize({Initialization::kNguyenWidrow, 0.5, 3});
  const Eigen::Map<const Matrix> w = net.weights(0);
  // Uniform random directions on the circle: the mean of the unit vectors is near 0.
  const Vector mean_direction = (w.array().colwise() / w.rowwise().norm().array()).colwise().mean();
  EXPECT_LT(mean_direction.norm(), 0.2);
}

TEST(Network, InitializationIsDeterministicGivenTheSeed) {
  for (Initialization method :
       {Initialization::kNguyenWidrow, Initialization::kGlorot, Initialization::kUniform}) {
    Network a(Spec(3, {7, 4}, 2, true));
    Network b(Spec(3, {7, 4}, 2, true));
    Network c(Spec(3, {7, 4}, 2, true));
    a.Initialize({method, 0.5, 11});
    b.Initialize({method, 0.5, 11});
    c.Initialize({method, 0.5, 12});
    EXPECT_EQ(a.parameters(), b.parameters()) << ToString(method);
    EXPECT_NE(a.parameters(), c.parameters()) << ToString(method);
  }
}

TEST(Network, GlorotUsesTheFanInPlusFanOutLimitAndZeroBiases) {
  Network net(Spec(60, {40}, 1));
  net.Initialize({Initialization::kGlorot, 0.5, 9});
  const double limit = std::sqrt(6.0 / (60 + 40));  // Glorot & Bengio (2010), eq. 16
  const Eigen::Map<const Matrix> w = net.weights(0);
  EXPECT_LE(w.cwiseAbs().maxCoeff(), limit);
  EXPECT_GT(w.cwiseAbs().maxCoeff(), 0.95 * limit);
  // Variance of U[-a, a] is a^2 / 3; 2400 draws give ~3 % standard error.
  const double variance = w.array().square().mean();
  EXPECT_NEAR(variance, limit * limit / 3.0, 0.1 * limit * limit / 3.0);
  EXPECT_EQ(net.bias(0).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Network, UniformInitializationStaysWithinTheRange) {
  Network net(Spec(4, {16, 8}, 3, true));
  net.Initialize({Initialization::kUniform, 0.25, 2});
  EXPECT_LE(net.parameters().cwiseAbs().maxCoeff(), 0.25);
  EXPECT_GT(net.parameters().cwiseAbs().maxCoeff(), 0.2);
  EXPECT_NEAR(net.parameters().mean(), 0.0, 0.05);
  std::string error;
  EXPECT_FALSE((InitializationOptions{Initialization::kUniform, -1.0, 1}).IsValid(&error));
  EXPECT_NE(error.find("uniform_range"), std::string::npos);
  EXPECT_THROW(net.Initialize({Initialization::kUniform, 0.0, 1}), InputError);
}

TEST(Initialization, NamesRoundTrip) {
  for (Initialization m :
       {Initialization::kNguyenWidrow, Initialization::kGlorot, Initialization::kUniform,
        Initialization::kNguyenWidrowMatlab}) {
    EXPECT_EQ(InitializationFromString(ToString(m)), m);
  }
  // MATLAB's name means MATLAB's variant; "nw" the 1990 paper's.
  EXPECT_EQ(InitializationFromString("initnw"), Initialization::kNguyenWidrowMatlab);
  EXPECT_EQ(InitializationFromString("nw"), Initialization::kNguyenWidrow);
  EXPECT_FALSE(InitializationFromString("he").has_value());
}

// --- MATLAB's initnw (kNguyenWidrowMatlab) -----------------------------------------------------

InitializationOptions MatlabInit(std::uint64_t seed) {
  InitializationOptions init;
  init.method = Initialization::kNguyenWidrowMatlab;
  init.seed = seed;
  return init;
}

// The Nguyen-Widrow pattern mapped to the active region [-h, h]: rows of norm h 0.7 S^(1/R), biases
// h 0.7 S^(1/R) linspace(-1, 1, S) sign(w_i1).
void ExpectMatlabPattern(const Matrix& w, const Vector& b, double half_width, int fan_in,
                         const std::string& label) {
  const auto s = static_cast<double>(w.rows());
  const double magnitude = half_width * 0.7 * std::pow(s, 1.0 / fan_in);
  for (Eigen::Index j = 0; j < w.rows(); ++j) {
    EXPECT_NEAR(w.row(j).norm(), magnitude, 1e-12 * magnitude) << label << " neuron " << j;
    const double spread = w.rows() == 1 ? 0.0 : -1.0 + 2.0 * static_cast<double>(j) / (s - 1);
    const double sign = w(j, 0) > 0 ? 1.0 : (w(j, 0) < 0 ? -1.0 : 0.0);
    EXPECT_NEAR(b(j), magnitude * spread * sign, 1e-12 * magnitude) << label << " neuron " << j;
  }
}

TEST(Network, MatlabNguyenWidrowScalesToTheActiveRegion) {
  for (const auto& [activation, half_width] :
       {std::pair{Activation::kTanh, 2.0}, std::pair{Activation::kLogistic, 4.0}}) {
    for (const auto& [inputs, hidden] : {std::pair{2, 5}, std::pair{3, 20}, std::pair{1, 1}}) {
      NetworkSpec spec = Spec(inputs, {hidden}, 1);
      spec.hidden_activations = {activation};
      Network net(spec);
      net.Initialize(MatlabInit(7));
      ExpectMatlabPattern(net.weights(0), net.bias(0), half_width, inputs,
                          std::string(ToString(activation)) + " " + std::to_string(inputs) + "-" +
                              std::to_string(hidden));
    }
  }
}

// A tansig layer fed by a logsig layer sees inputs in [0, 1]: calcnw maps them to [-1, 1], so
// W = 2 W' and b = b' - W' 1 with (W', b') the pattern above.
TEST(Network, MatlabNguyenWidrowRescalesForALogsigLayersOutputRange) {
  NetworkSpec spec = Spec(2, {4, 6}, 1);
  spec.hidden_activations = {Activation::kLogistic, Activation::kTanh};
  Network net(spec);
  net.Initialize(MatlabInit(3));
  ExpectMatlabPattern(net.weights(0), net.bias(0), 4.0, 2, "first (logsig) layer");
  const Matrix w_before = 0.5 * Matrix(net.weights(1));
  const Vector b_before = Vector(net.bias(1)) + w_before.rowwise().sum();
  ExpectMatlabPattern(w_before, b_before, 2.0, 4, "second (tansig) layer");
}

// A tansig output layer with shortcuts sees fan_in + num_inputs inputs, all in [-1, 1].
TEST(Network, MatlabNguyenWidrowCountsShortcutInputsOfABoundedOutputLayer) {
  NetworkSpec spec = Spec(2, {3}, 2, true);
  spec.output_activation = Activation::kTanh;
  Network net(spec);
  net.Initialize(MatlabInit(5));
  Matrix all(2, 5);
  all << Matrix(net.weights(1)), Matrix(net.shortcut_weights());
  ExpectMatlabPattern(all, net.bias(1), 2.0, 5, "output layer");
}

// purelin and poslin layers get rands: weights, biases and shortcuts uniform in [-1, 1].
TEST(Network, MatlabNguyenWidrowGivesUnboundedLayersRands) {
  NetworkSpec spec = Spec(2, {30}, 3, true);
  spec.hidden_activations = {Activation::kRelu};
  double largest = 0.0, sum = 0.0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Network net(spec);
    net.Initialize(MatlabInit(seed));
    largest = std::max(largest, net.parameters().cwiseAbs().maxCoeff());
    sum += net.parameters().sum();
    count += static_cast<int>(net.parameters().size());
  }
  // 10 x 189 draws uniform on [-1, 1]: all inside, the largest above 0.99 (probability
  // 1 - 0.99^1890), mean 0 within about 5 standard errors (0.577 / sqrt(1890) = 0.013).
  EXPECT_LE(largest, 1.0);
  EXPECT_GT(largest, 0.99);
  EXPECT_NEAR(sum / count, 0.0, 0.07);
}

TEST(Network, MatlabNguyenWidrowIsDeterministicAndLeavesThePapersVersionAlone) {
  const NetworkSpec spec = Spec(3, {7, 4}, 2, true);
  Network a(spec), b(spec), c(spec), paper(spec);
  a.Initialize(MatlabInit(11));
  b.Initialize(MatlabInit(11));
  c.Initialize(MatlabInit(12));
  paper.Initialize({Initialization::kNguyenWidrow, 0.5, 11});
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_NE(a.parameters(), c.parameters());
  // The first layer is the same draw in both (same directions), twice as long here.
  EXPECT_LE((Matrix(a.weights(0)) - 2.0 * Matrix(paper.weights(0))).cwiseAbs().maxCoeff(),
            1e-14);
  EXPECT_EQ(ToString(Initialization::kNguyenWidrowMatlab), "nguyen-widrow-matlab");
  EXPECT_EQ(InitializationFromString("nguyen-widrow-matlab"), Initialization::kNguyenWidrowMatlab);
  EXPECT_EQ(InitializationFromString("nguyen-widrow"), Initialization::kNguyenWidrow);
}

}  // namespace
}  // namespace propsense::train
