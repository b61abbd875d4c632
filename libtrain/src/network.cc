#include "propsense/train/network.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <optional>
#include <utility>
#include <vector>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw (bit-exact everywhere,
// unlike std::uniform_real_distribution whose algorithm is implementation-defined).
double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
double UniformIn(std::mt19937_64& rng, double low, double high) {
  return low + (high - low) * Uniform01(rng);
}
// Standard normal by Box–Muller (Box & Muller 1958), one value per call.
double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

bool IsBoundedNonlinear(Activation a) {
  return a == Activation::kTanh || a == Activation::kLogistic || a == Activation::kElliott;
}

void FillUniform(std::mt19937_64& rng, double range, double* begin, Eigen::Index count) {
  for (Eigen::Index i = 0; i < count; ++i) begin[i] = UniformIn(rng, -range, range);
}

// Nguyen & Widrow (1990): beta = 0.7 H^(1/n); each neuron's weight vector gets a random
// direction and norm beta; biases evenly spaced in [-beta, beta] times sign(w_j1) (MATLAB calcnw).
void NguyenWidrowLayer(std::mt19937_64& rng, const LayerLayout& layer, double* parameters) {
  const int h = layer.rows;
  const int n = layer.fan_in;
  Eigen::Map<Matrix> w(parameters + layer.offset, h, n);
  Eigen::Map<Vector> b(parameters + layer.bias_offset(), h);
  const double beta = 0.7 * std::pow(static_cast<double>(h), 1.0 / static_cast<double>(n));
  for (int j = 0; j < h; ++j) {
    double norm = 0.0;
    do {
      for (int i = 0; i < n; ++i) w(j, i) = StandardNormal(rng);
      norm = w.row(j).norm();
    } while (norm < 1e-12);
    w.row(j) *= beta / norm;
  }
  for (int j = 0; j < h; ++j) {
    const double spread = h == 1 ? 0.0 : -1.0 + 2.0 * static_cast<double>(j) / (h - 1);
    b(j) = beta * spread * (w(j, 0) < 0.0 ? -1.0 : 1.0);
  }
}

// MATLAB's initnw/calcnw form of Nguyen & Widrow (1990) for a layer whose transfer function has
// a finite active input region [n1, n2] (tansig [-2, 2], logsig [-4, 4]; training-reference,
// issue 13 parity notes): rows of norm wMag = 0.7 S^(1/R) (S neurons, R inputs including the
// shortcut columns) in random directions, biases wMag linspace(-1, 1, S) sign(w_i1) (0 when
// S = 1), both mapped from [-1, 1] to [n1, n2] (w *= (n2 - n1) / 2, b = b (n2 - n1) / 2 +
// (n1 + n2) / 2), then from the inputs' ranges [lo_j, hi_j] to [-1, 1] (calcnw: x_j = 2 /
// (hi_j - lo_j), y_j = 1 - hi_j x_j, b += W y, W(:, j) *= x_j; identity for [-1, 1]).
double MatlabSign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

struct ActiveRegion {
  double low, high;
};
// The transfer function's active input region; nullopt when it is not finite (MATLAB: rands).
std::optional<ActiveRegion> MatlabActiveRegion(Activation a) {
  switch (a) {
    case Activation::kTanh: return ActiveRegion{-2.0, 2.0};      // tansig
    case Activation::kLogistic: return ActiveRegion{-4.0, 4.0};  // logsig
    // elliotsig: not in the parity notes; tansig's region (same output range and shape).
    case Activation::kElliott: return ActiveRegion{-2.0, 2.0};
    case Activation::kLinear:
    case Activation::kRelu: return std::nullopt;  // purelin, poslin: infinite active region
  }
  return std::nullopt;
}
// Output range of a layer feeding the next one, as calcnw's input range: [-1, 1] for tansig
// and elliotsig, [0, 1] for logsig, and [0, 1] for the unbounded ones (calcnw replaces a
// non-finite range by [0, 1]).
ActiveRegion FeedRange(Activation a) {
  switch (a) {
    case Activation::kTanh:
    case Activation::kElliott: return {-1.0, 1.0};
    case Activation::kLogistic:
    case Activation::kLinear:
    case Activation::kRelu: return {0.0, 1.0};
  }
  return {-1.0, 1.0};
}

void NguyenWidrowMatlabLayer(std::mt19937_64& rng, const LayerLayout& layer,
                             const std::vector<ActiveRegion>& input_ranges,
                             const ActiveRegion& region, double* parameters) {
  const int s = layer.rows;
  const int r = layer.fan_in + layer.shortcut_columns;
  // W (fan_in columns), then the bias column, then S (shortcut columns): gather W and S into one
  // s x r matrix, as MATLAB's layer sees all its input weights.
  Matrix w(s, r);
  const double magnitude = 0.7 * std::pow(static_cast<double>(s), 1.0 / static_cast<double>(r));
  for (int j = 0; j < s; ++j) {
    double norm = 0.0;
    do {
      for (int i = 0; i < r; ++i) w(j, i) = StandardNormal(rng);
      norm = w.row(j).norm();
    } while (norm < 1e-12);
    w.row(j) *= magnitude / norm;
  }
  Vector b(s);
  for (int j = 0; j < s; ++j) {
    const double spread = s == 1 ? 0.0 : -1.0 + 2.0 * static_cast<double>(j) / (s - 1);
    b(j) = magnitude * spread * MatlabSign(w(j, 0));
  }
  const double half_width = 0.5 * (region.high - region.low);
  const double centre = 0.5 * (region.high + region.low);
  w *= half_width;
  b = half_width * b + Vector::Constant(s, centre);
  for (int i = 0; i < r; ++i) {
    const ActiveRegion& in = input_ranges[static_cast<std::size_t>(i)];
    const double scale = 2.0 / (in.high - in.low);
    const double shift = 1.0 - in.high * scale;
    b += w.col(i) * shift;
    w.col(i) *= scale;
  }
  Eigen::Map<Matrix>(parameters + layer.offset, s, layer.fan_in) = w.leftCols(layer.fan_in);
  Eigen::Map<Vector>(parameters + layer.bias_offset(), s) = b;
  Eigen::Map<Matrix>(parameters + layer.shortcut_offset(), s, layer.shortcut_columns) =
      w.rightCols(layer.shortcut_columns);
}

}  // namespace

int NetworkSpec::layer_size(std::size_t layer) const {
  return layer < hidden_sizes.size() ? hidden_sizes[layer] : num_outputs;
}
int NetworkSpec::layer_fan_in(std::size_t layer) const {
  return layer == 0 ? num_inputs : hidden_sizes[layer - 1];
}
Activation NetworkSpec::layer_activation(std::size_t layer) const {
  return layer < hidden_sizes.size() ? hidden_activation(layer) : output_activation;
}

Activation NetworkSpec::hidden_activation(std::size_t layer) const {
  if (hidden_activations.empty()) return Activation::kTanh;
  return hidden_activations.at(layer);
}

bool NetworkSpec::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (num_inputs < 1) {
    return fail("num_inputs must be >= 1, got " + std::to_string(num_inputs));
  }
  if (num_outputs < 1) {
    return fail("num_outputs must be >= 1, got " + std::to_string(num_outputs));
  }
  for (std::size_t i = 0; i < hidden_sizes.size(); ++i) {
    if (hidden_sizes[i] < 1) {
      return fail("hidden_sizes[" + std::to_string(i) + "] must be >= 1, got " +
                  std::to_string(hidden_sizes[i]));
    }
  }
  if (!hidden_activations.empty() && hidden_activations.size() != hidden_sizes.size()) {
    return fail("hidden_activations must be empty or have one entry per hidden layer (" +
                std::to_string(hidden_sizes.size()) + "), got " +
                std::to_string(hidden_activations.size()));
  }
  if (shortcut && hidden_sizes.empty()) {
    return fail("shortcut needs at least one hidden layer (without one the output layer is "
                "already connected to the inputs)");
  }
  return true;
}

Eigen::Index NetworkSpec::num_parameters() const {
  Eigen::Index total = 0;
  for (std::size_t l = 0; l < num_layers(); ++l) {
    total += Eigen::Index{layer_size(l)} * (layer_fan_in(l) + 1);
  }
  if (shortcut) total += Eigen::Index{num_outputs} * num_inputs;
  return total;
}

std::string NetworkSpec::ToString() const {
  std::ostringstream out;
  out << num_inputs;
  for (int h : hidden_sizes) out << '-' << h;
  out << '-' << num_outputs << ' ';
  for (std::size_t l = 0; l < hidden_sizes.size(); ++l) {
    out << propsense::train::ToString(hidden_activation(l)) << '/';
  }
  out << propsense::train::ToString(output_activation);
  if (shortcut) out << " +shortcut";
  return out.str();
}

std::vector<LayerLayout> ComputeLayout(const NetworkSpec& spec) {
  std::vector<LayerLayout> layout;
  Eigen::Index offset = 0;
  for (std::size_t l = 0; l < spec.num_layers(); ++l) {
    LayerLayout layer;
    layer.offset = offset;
    layer.rows = spec.layer_size(l);
    layer.fan_in = spec.layer_fan_in(l);
    layer.activation = spec.layer_activation(l);
    layer.shortcut_columns = (spec.shortcut && l + 1 == spec.num_layers()) ? spec.num_inputs : 0;
    offset += layer.size();
    layout.push_back(layer);
  }
  return layout;
}

std::string_view ToString(Initialization initialization) {
  switch (initialization) {
    case Initialization::kNguyenWidrow: return "nguyen-widrow";
    case Initialization::kNguyenWidrowMatlab: return "nguyen-widrow-matlab";
    case Initialization::kGlorot: return "glorot";
    case Initialization::kUniform: return "uniform";
  }
  return "unknown";
}

std::optional<Initialization> InitializationFromString(std::string_view name) {
  if (name == "nguyen-widrow" || name == "nw") return Initialization::kNguyenWidrow;
  if (name == "nguyen-widrow-matlab" || name == "initnw") return Initialization::kNguyenWidrowMatlab;
  if (name == "glorot" || name == "xavier") return Initialization::kGlorot;
  if (name == "uniform") return Initialization::kUniform;
  return std::nullopt;
}

bool InitializationOptions::IsValid(std::string* error) const {
  if (!(uniform_range > 0.0) || !std::isfinite(uniform_range)) {
    if (error != nullptr) {
      *error = "uniform_range must be finite and > 0, got " + std::to_string(uniform_range);
    }
    return false;
  }
  return true;
}

void InitializeParameters(const NetworkSpec& spec, const InitializationOptions& options,
                          Vector* parameters) {
  std::string error;
  if (!spec.IsValid(&error)) throw InputError("network spec: " + error);
  if (!options.IsValid(&error)) throw InputError("initialization options: " + error);
  const std::vector<LayerLayout> layout = ComputeLayout(spec);
  parameters->resize(spec.num_parameters());
  double* p = parameters->data();
  std::mt19937_64 rng(options.seed);
  for (const LayerLayout& layer : layout) {
    const Eigen::Index weights_and_bias = Eigen::Index{layer.rows} * (layer.fan_in + 1);
    switch (options.method) {
      case Initialization::kUniform:
        FillUniform(rng, options.uniform_range, p + layer.offset, layer.size());
        break;
      case Initialization::kGlorot: {
        // Glorot & Bengio (2010), eq. 16: U[-sqrt(6/(n_j + n_{j+1})), +sqrt(...)].
        const double limit = std::sqrt(6.0 / (layer.fan_in + layer.rows));
        FillUniform(rng, limit, p + layer.offset, Eigen::Index{layer.rows} * layer.fan_in);
        Eigen::Map<Vector>(p + layer.bias_offset(), layer.rows).setZero();
        const double shortcut_limit = std::sqrt(6.0 / (layer.shortcut_columns + layer.rows));
        FillUniform(rng, shortcut_limit, p + layer.shortcut_offset(),
                    Eigen::Index{layer.rows} * layer.shortcut_columns);
        break;
      }
      case Initialization::kNguyenWidrowMatlab: {
        const std::optional<ActiveRegion> region = MatlabActiveRegion(layer.activation);
        if (!region) {  // MATLAB initnw: rands, uniform in [-1, 1], for every weight and bias
          FillUniform(rng, 1.0, p + layer.offset, layer.size());
          break;
        }
        // Inputs of layer 0 (and the shortcut inputs) are mapminmax-scaled: [-1, 1].
        std::vector<ActiveRegion> ranges(
            static_cast<std::size_t>(layer.fan_in + layer.shortcut_columns),
            ActiveRegion{-1.0, 1.0});
        if (&layer != &layout.front()) {
          const ActiveRegion feed = FeedRange((&layer - 1)->activation);
          std::fill(ranges.begin(), ranges.begin() + layer.fan_in, feed);
        }
        NguyenWidrowMatlabLayer(rng, layer, ranges, *region, p);
        break;
      }
      case Initialization::kNguyenWidrow:
        if (IsBoundedNonlinear(layer.activation)) {
          NguyenWidrowLayer(rng, layer, p);
        } else {
          FillUniform(rng, 0.5, p + layer.offset, weights_and_bias);
        }
        FillUniform(rng, 0.5, p + layer.shortcut_offset(),
                    Eigen::Index{layer.rows} * layer.shortcut_columns);
        break;
    }
  }
}

Network::Network(NetworkSpec spec) : spec_(std::move(spec)) {
  std::string error;
  if (!spec_.IsValid(&error)) throw InputError("network spec: " + error);
  layout_ = ComputeLayout(spec_);
  parameters_ = Vector::Zero(spec_.num_parameters());
}

const NetworkSpec& Network::spec() const { return spec_; }
Eigen::Index Network::num_parameters() const { return parameters_.size(); }
const Vector& Network::parameters() const { return parameters_; }

void Network::set_parameters(const Eigen::Ref<const Vector>& parameters) {
  if (parameters.size() != parameters_.size()) {
    throw InputError("network parameters: expected " + std::to_string(parameters_.size()) +
                     " values for " + spec_.ToString() + ", got " +
                     std::to_string(parameters.size()));
  }
  parameters_ = parameters;
}

void Network::Initialize(const InitializationOptions& options) {
  InitializeParameters(spec_, options, &parameters_);
}

Eigen::Map<const Matrix> Network::weights(std::size_t layer) const {
  const LayerLayout& l = layout_.at(layer);
  return Eigen::Map<const Matrix>(parameters_.data() + l.offset, l.rows, l.fan_in);
}
Eigen::Map<const Vector> Network::bias(std::size_t layer) const {
  const LayerLayout& l = layout_.at(layer);
  return Eigen::Map<const Vector>(parameters_.data() + l.bias_offset(), l.rows);
}
Eigen::Map<const Matrix> Network::shortcut_weights() const {
  const LayerLayout& l = layout_.back();
  return Eigen::Map<const Matrix>(parameters_.data() + l.shortcut_offset(), l.rows,
                                  l.shortcut_columns);
}

void Network::Predict(const Eigen::Ref<const Matrix>& inputs, Matrix* outputs) const {
  if (inputs.rows() != spec_.num_inputs) {
    throw InputError("network inputs: expected " + std::to_string(spec_.num_inputs) +
                     " rows (one per input), got " + std::to_string(inputs.rows()));
  }
  const Eigen::Index n = inputs.cols();
  outputs->resize(spec_.num_outputs, n);
  // Column blocks keep the intermediate activations in cache.
  constexpr Eigen::Index kBlock = 512;
  Matrix current;
  Matrix next;
  for (Eigen::Index begin = 0; begin < n; begin += kBlock) {
    const Eigen::Index count = std::min(kBlock, n - begin);
    for (std::size_t l = 0; l < layout_.size(); ++l) {
      const LayerLayout& layer = layout_[l];
      next.resize(layer.rows, count);
      if (l == 0) {
        next.noalias() = weights(l) * inputs.middleCols(begin, count);
      } else {
        next.noalias() = weights(l) * current;
      }
      next.colwise() += bias(l);
      if (layer.shortcut_columns > 0) {
        next.noalias() += shortcut_weights() * inputs.middleCols(begin, count);
      }
      ApplyActivation(layer.activation, next.data(), next.size());
      std::swap(current, next);
    }
    outputs->middleCols(begin, count) = current;
  }
}

}  // namespace propsense::train
