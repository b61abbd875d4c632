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
                                  // (the original searches only; the MATLAB forms below have
                                  // MATLAB's own limits)
  // Which MATLAB release the stateful LineSearch overload (LineSearchState) follows; the
  // original overload ignores it.
  enum class MatlabRelease {
    kR2012b,  // R2012b and later (training-reference §2b; the parity reference's default)
    kNnt4,    // NNT 4 (2002): srchcha without abs() on the first-step estimate, without the
              // minimum-step guard, pass cap and equal-cost stop, and with tol only ever
              // decreased; the other searches are the same as R2012b's there
  };
  MatlabRelease matlab_release = MatlabRelease::kR2012b;
  bool IsValid(std::string* error) const;
};

// What MATLAB's line-search functions carry from one epoch to the next (their delta and tol
// arguments and return values) and the cost change ch_perf the trainer passes in. A trainer
// keeps one state for the whole run: Start() before the first epoch, then every epoch either
// Restart(E) (the first epoch, and a quasi-Newton reset: ch_perf = E) or Advance(E)
// (ch_perf = E - E_previous) before the search, which then updates delta and tol.
struct LineSearchState {
  double delta = 0.01;          // MATLAB delta: the search's first step is at least this
  double tolerance = 0.0005;    // MATLAB tol: the search stops when its interval is shorter
  double cost_change = 0.0;     // MATLAB ch_perf: first trial max(delta, |2 ch_perf / E'(0)|)
  double previous_cost = 0.0;   // MATLAB perf_old: the cost at the start of the last epoch
  // delta = options.delta, tol = delta / scale_tolerance (MATLAB's trainers' initial values).
  static LineSearchState Start(const LineSearchOptions& options);
  void Restart(double cost) {  // ch_perf = perf; perf_old = perf
    cost_change = cost;
    previous_cost = cost;
  }
  void Advance(double cost) {  // ch_perf = perf - perf_old; perf_old = perf
    cost_change = cost - previous_cost;
    previous_cost = cost;
  }
};

struct LineSearchResult {
  double step = 0.0;        // a >= 0; 0 means no point with lower cost was found
  double cost = 0.0;        // E(x + a d)
  bool sufficient_decrease = false;  // E(a) <= E(0) + alpha a E'(0) holds at the returned a
  int num_cost_evaluations = 0;
  int num_gradient_evaluations = 0;
  int num_non_finite = 0;   // trial points whose cost or gradient was not finite
  // Stateful (MATLAB) overload only: MATLAB's srchgol may move its origin to x - tol d before
  // searching; the returned step is then measured from there while *x_new = x + step d (what
  // MATLAB's trainers apply). cost and *gradient_new belong to x + (origin_offset + step) d.
  // 0 everywhere else.
  double origin_offset = 0.0;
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

// The same searches as MATLAB's srchcha, srchbac, srchgol and srchbre do them, in the release
// options.matlab_release names, with the delta, tol and ch_perf MATLAB carries in *state
// (read, then delta and tol updated as MATLAB returns them). Unlike the overload above:
//  - the first trial is MATLAB's: max(delta, |2 ch_perf / E'(0)|) (srchcha, srchgol, srchbre),
//    max(1, |2 ch_perf / E'(0)|) (srchbac, which ignores delta);
//  - MATLAB's stopping rules and limits (tol, srchcha's 100 sections, bmax, minstep, maxstep)
//    replace max_iterations; a step with a cost equal to E(0) can be returned, as in MATLAB;
//  - non-finite trial costs count as +infinity (MATLAB would propagate NaN).
// *x_new = x + step d; *gradient_new = grad E at the point the cost belongs to (see
// origin_offset). step == 0 (from an unmoved origin) leaves *x_new = x, *gradient_new =
// gradient0 and cost = cost0; an ascent direction (gradient0 . d >= 0) does so without a search
// and leaves *state unchanged.
LineSearchResult LineSearch(LineSearchType type, const LineSearchOptions& options,
                            DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                            const Eigen::Ref<const Vector>& direction, double cost0,
                            const Eigen::Ref<const Vector>& gradient0, LineSearchState* state,
                            Vector* x_new, Vector* gradient_new);

}  // namespace propsense::train
