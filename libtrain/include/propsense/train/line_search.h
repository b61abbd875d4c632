#pragma once
// One-dimensional line searches along a direction d from x, in the style of the MATLAB
// shallow-network toolbox (srchcha, srchbac, srchgol, srchbre; training-reference §2b).
// Written from the published algorithm descriptions:
//   srchcha  Charalambous (1992), IEE Proc. G 139(3): cubic interpolation + sectioning;
//   srchbac  Dennis & Schnabel (1983), Numerical Methods for Unconstrained Optimization,
//            Alg. A6.3.1 (backtracking) with the A6.3.1mod beta-condition extension;
//   srchgol  golden-section search (Scales 1985, Introduction to Non-linear Optimization);
//   srchbre  Brent (1973), Algorithms for Minimization without Derivatives, ch. 5
//            (golden section + parabolic interpolation; Scales 1985 p. 46).
#include <optional>
#include <string>
#include <string_view>

#include "propsense/train/objective.h"

namespace propsense::train {

enum class LineSearchType {
  kCharalambous,   // srchcha: cubic interpolation + sectioning (CG default)
  kBacktracking,   // srchbac: Dennis & Schnabel (BFGS / OSS default)
  kGoldenSection,  // srchgol
  kBrent,          // srchbre
};
// "cha", "bac", "gol", "bre"; FromString also accepts the MATLAB names ("srchcha", ...).
std::string_view ToString(LineSearchType type);
std::string_view MatlabName(LineSearchType type);
std::optional<LineSearchType> LineSearchTypeFromString(std::string_view name);

struct LineSearchOptions {  // training-reference §2b (MATLAB defaults)
  double scale_tolerance = 20.0;  // scal_tol (source: scale_tol): tolerance = delta / scal_tol
  double alpha = 0.001;           // sufficient decrease: E(a) <= E(0) + alpha a E'(0)
  double beta = 0.1;              // sufficiently large step (curvature condition)
  double delta = 0.01;            // initial step of interval location
  double gamma = 0.1;             // srchcha: new points kept >= gamma*(b-a) from the ends
  double low_limit = 0.1;         // srchbac: lower bound on the step reduction factor
  double up_limit = 0.5;          // srchbac: upper bound on the step reduction factor
  double max_step = 100.0;        // srchbac: longest step length |a d|
  double min_step = 1.0e-6;       // srchbac: shortest step length |a d| before giving up
  double bmax = 26.0;             // srchbre, srchgol: largest step a tried
  int max_iterations = 50;        // evaluations per search before the best point is returned
  bool IsValid(std::string* error) const;
};

struct LineSearchResult {
  double step = 0.0;        // a >= 0; 0 means no point with lower cost was found
  double cost = 0.0;        // E(x + a d)
  bool sufficient_decrease = false;  // E(a) <= E(0) + alpha a E'(0) holds at the returned a
  int num_cost_evaluations = 0;
  int num_gradient_evaluations = 0;
  int num_non_finite = 0;   // trial points whose cost or gradient was not finite
};

// Searches along `direction` from x (cost0 = E(x), gradient0 = grad E(x); direction must be a
// descent direction, gradient0 . direction < 0). `initial_step` is the first trial a (callers
// pass delta, or a Fletcher estimate). On return *x_new = x + a d, *gradient_new = grad E(x_new)
// (always evaluated at the returned point) and the result's cost = E(x_new). Non-finite trial
// costs count as +infinity (the point is rejected). When step == 0, *x_new = x and
// *gradient_new = gradient0.
LineSearchResult LineSearch(LineSearchType type, const LineSearchOptions& options,
                            DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                            const Eigen::Ref<const Vector>& direction, double cost0,
                            const Eigen::Ref<const Vector>& gradient0, double initial_step,
                            Vector* x_new, Vector* gradient_new);

}  // namespace propsense::train
