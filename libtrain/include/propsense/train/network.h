#pragma once
// Feed-forward networks whose weights live in one flat parameter vector.
//
// Parameter layout (the model file stores this vector as is): layer by layer, input side first,
// each layer l with n_l neurons fed by m_l inputs stored as ONE column-major n_l x (m_l + 1)
// matrix [W_l | b_l] (weights, then the bias column). With `shortcut`, the output layer's
// matrix is n_out x (m_L + 1 + num_inputs) = [W_L | b_L | S]: S holds the direct
// input->output weights. So the flat order is W_1, b_1, W_2, b_2, ..., W_L, b_L[, S].
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "propsense/train/activation.h"
#include "propsense/train/objective.h"

namespace propsense::train {

struct NetworkSpec {
  int num_inputs = 0;
  std::vector<int> hidden_sizes;  // empty: no hidden layer (a linear model if output is linear)
  int num_outputs = 0;
  std::vector<Activation> hidden_activations;  // empty: tansig for every hidden layer; else one per layer
  Activation output_activation = Activation::kLinear;
  bool shortcut = false;  // direct input->output connections (Proben1 "all shortcuts" uses this);
                          // needs at least one hidden layer
  bool IsValid(std::string* error) const;  // names the bad field
  Eigen::Index num_parameters() const;
  Activation hidden_activation(std::size_t layer) const;

  // Added by the owner: number of weight layers (hidden layers + output layer).
  std::size_t num_layers() const { return hidden_sizes.size() + 1; }
  // Neurons of weight layer l (l = num_layers() - 1 is the output layer).
  int layer_size(std::size_t layer) const;
  // Inputs feeding weight layer l (num_inputs for l = 0), excluding bias and shortcut columns.
  int layer_fan_in(std::size_t layer) const;
  Activation layer_activation(std::size_t layer) const;
  // "2-10-1 tansig/purelin" style description (shortcut appended as " +shortcut").
  std::string ToString() const;
};

// Where one weight layer sits in the flat parameter vector.
struct LayerLayout {
  Eigen::Index offset = 0;   // first parameter of the layer's [W | b (| S)] matrix
  int rows = 0;              // neurons
  int fan_in = 0;            // columns of W
  int shortcut_columns = 0;  // columns of S (num_inputs on the output layer with shortcut, else 0)
  Activation activation = Activation::kLinear;
  Eigen::Index cols() const { return fan_in + 1 + shortcut_columns; }
  Eigen::Index size() const { return rows * cols(); }
  Eigen::Index bias_offset() const { return offset + Eigen::Index{rows} * fan_in; }
  Eigen::Index shortcut_offset() const { return bias_offset() + rows; }
};
// Layouts of all weight layers of a valid spec, in order.
std::vector<LayerLayout> ComputeLayout(const NetworkSpec& spec);

enum class Initialization { kNguyenWidrow, kGlorot, kUniform, kNguyenWidrowMatlab };
std::string_view ToString(Initialization initialization);
// "nguyen-widrow-matlab" (also "initnw", MATLAB's name) "nguyen-widrow" (also "nw", the 1990
// paper's) "glorot" (also "xavier") "uniform"
std::optional<Initialization> InitializationFromString(std::string_view name);

struct InitializationOptions {
  Initialization method = Initialization::kNguyenWidrowMatlab;  // MATLAB initnw
  double uniform_range = 0.5;                              // kUniform: weights in [-r, r]
  std::uint64_t seed = 1;
  bool IsValid(std::string* error) const;
};
// Initialisation methods (all draws from one std::mt19937_64 seeded with `seed`, mapped to
// doubles bit-exactly so results do not depend on the standard library):
//  kNguyenWidrow (Nguyen & Widrow 1990, IJCNN, the paper's form): every hidden layer (and a
//    bounded non-linear output layer) with H neurons and n inputs gets random unit directions
//    scaled to |w_j| = beta = 0.7 H^(1/n), and biases spread evenly over [-beta, beta] with the
//    sign of w_j1 (calcnw); the sizes assume inputs in [-1, 1] (mapminmax). Layers with a
//    linear or ReLU output, and shortcut weights, get uniform values in [-0.5, 0.5].
//  kGlorot (Glorot & Bengio 2010, eq. 16): W ~ U[-sqrt(6/(fan_in+fan_out)), +...], biases 0.
//  kUniform (Proben1, Prechelt 1994): every weight, bias and shortcut in [-r, r].
//  kNguyenWidrowMatlab (MATLAB R2012b initnw/calcnw): a layer whose transfer function has a
//    finite active input region [n1, n2] (tansig [-2, 2], logsig [-4, 4], elliotsig taken as
//    tansig's) gets kNguyenWidrow's rows and biases with beta = 0.7 S^(1/R) (R counting the
//    shortcut inputs of the output layer), mapped to that region: weights times (n2 - n1) / 2,
//    biases times (n2 - n1) / 2 plus (n1 + n2) / 2 (so tansig rows have norm 1.4 S^(1/R)), then
//    rescaled for inputs whose range is not [-1, 1] (a logsig layer's [0, 1]; an unbounded
//    layer's range is taken as [0, 1], as calcnw does for a non-finite range). Layers without a
//    finite active region (purelin, poslin) get MATLAB's rands: every weight, bias and shortcut
//    uniform in [-1, 1]. Network inputs are assumed in [-1, 1] (mapminmax).

// A feed-forward network. Inputs and outputs here are already scaled (the scalers live in the model).
class Network {
 public:
  explicit Network(NetworkSpec spec);  // throws InputError when !spec.IsValid
  const NetworkSpec& spec() const;
  Eigen::Index num_parameters() const;
  const Vector& parameters() const;
  void set_parameters(const Eigen::Ref<const Vector>& parameters);  // size-checked (InputError)
  void Initialize(const InitializationOptions& options);            // deterministic given seed
  // outputs (num_outputs x N) for inputs (num_inputs x N); resizes *outputs if needed.
  // Throws InputError when inputs.rows() != num_inputs.
  void Predict(const Eigen::Ref<const Matrix>& inputs, Matrix* outputs) const;

  // Added by the owner.
  const std::vector<LayerLayout>& layout() const { return layout_; }
  // Read-only views of layer l: weights (rows x fan_in), bias (rows), shortcut (rows x num_inputs,
  // only on the output layer of a shortcut net).
  Eigen::Map<const Matrix> weights(std::size_t layer) const;
  Eigen::Map<const Vector> bias(std::size_t layer) const;
  Eigen::Map<const Matrix> shortcut_weights() const;

 private:
  NetworkSpec spec_;
  std::vector<LayerLayout> layout_;
  Vector parameters_;
};

// Writes initial parameters for `spec` into *parameters (resized), as Network::Initialize.
void InitializeParameters(const NetworkSpec& spec, const InitializationOptions& options,
                          Vector* parameters);

}  // namespace propsense::train
