#include "propsense/train/line_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/option_check.h"

namespace propsense::train {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Golden-section ratio tau = (sqrt(5) - 1) / 2 (golden-section search; MATLAB srchgol's 0.618).
constexpr double kTau = 0.6180339887498949;

// E(x + a d) and dE/da = grad E(x + a d) . d, with the work vectors of the caller.
class LineFunction {
 public:
  LineFunction(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
               const Eigen::Ref<const Vector>& d, Vector* x_work, Vector* gradient_work)
      : f_(f), x_(x), d_(d), x_work_(*x_work), gradient_work_(*gradient_work) {}

  // Cost at step a (+inf when not finite); derivative when requested.
  double Value(double a, double* derivative = nullptr) {
    x_work_.noalias() = x_ + a * d_;
    double cost = 0.0;
    const bool ok = f_.Evaluate(x_work_, &cost, derivative ? &gradient_work_ : nullptr);
    ++num_cost_;
    if (derivative) ++num_gradient_;
    last_step_ = a;
    last_has_gradient_ = ok && derivative != nullptr;
    if (!ok || !std::isfinite(cost)) {
      ++num_non_finite_;
      if (derivative) *derivative = kInf;
      last_cost_ = kInf;
      return kInf;
    }
    last_cost_ = cost;
    if (derivative) *derivative = gradient_work_.dot(d_);
    return cost;
  }

  // Leaves x_work = x + a d and gradient_work = its gradient; returns the cost.
  double Finish(double a, double cost0, const Eigen::Ref<const Vector>& gradient0) {
    if (a == 0.0) {
      x_work_ = x_;
      gradient_work_ = gradient0;
      return cost0;
    }
    if (last_step_ == a && last_has_gradient_) return last_cost_;
    double derivative = 0.0;
    return Value(a, &derivative);
  }

  int num_cost() const { return num_cost_; }
  int num_gradient() const { return num_gradient_; }
  int num_non_finite() const { return num_non_finite_; }

 private:
  DifferentiableFunction& f_;
  const Eigen::Ref<const Vector>& x_;
  const Eigen::Ref<const Vector>& d_;
  Vector& x_work_;
  Vector& gradient_work_;
  int num_cost_ = 0;
  int num_gradient_ = 0;
  int num_non_finite_ = 0;
  double last_step_ = std::numeric_limits<double>::quiet_NaN();
  double last_cost_ = kInf;
  bool last_has_gradient_ = false;
};

// Minimiser of the cubic through (a, fa, da), (b, fb, db); NaN when it has none
// (Nocedal & Wright 2006, eq. 3.59).
double CubicMinimizer(double a, double fa, double da, double b, double fb, double db) {
  const double d1 = da + db - 3.0 * (fa - fb) / (a - b);
  const double radicand = d1 * d1 - da * db;
  if (!(radicand >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double d2 = std::copysign(std::sqrt(radicand), b - a);
  const double denominator = db - da + 2.0 * d2;
  if (denominator == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return b - (b - a) * (db + d2 - d1) / denominator;
}

struct Search {
  double step = 0.0;
  double cost = 0.0;
};

// srchcha: Charalambous (1992). Interval location by doubling the step until the minimum is
// bracketed, then sectioning with safeguarded cubic interpolation (new point at least
// gamma*(b-a) from either end) until the sufficient-decrease (alpha) and curvature
// |E'(a)| <= beta |E'(0)| conditions hold or the interval is shorter than tol. (The bracketing
// and sectioning logic is the one Fletcher 1987 ch. 2 and Nocedal & Wright 2006 ch. 3
// also describe.)
Search Charalambous(LineFunction& line, const LineSearchOptions& o, double phi0, double dphi0,
                    double initial_step) {
  const double tol = o.delta / o.scale_tolerance;
  const auto decrease_ok = [&](double a, double fa) { return fa <= phi0 + o.alpha * a * dphi0; };
  double lo = 0.0, f_lo = phi0, d_lo = dphi0;
  double hi = 0.0, f_hi = kInf, d_hi = kInf;
  double b = initial_step;
  bool bracketed = false;
  int evaluations = 0;
  // Interval location.
  while (evaluations < o.max_iterations) {
    double db = 0.0;
    const double fb = line.Value(b, &db);
    ++evaluations;
    if (!decrease_ok(b, fb) || fb >= f_lo) {
      hi = b, f_hi = fb, d_hi = db;
      bracketed = true;
      break;
    }
    if (std::abs(db) <= -o.beta * dphi0) return {b, fb};
    if (db >= 0.0) {  // slope changed sign: minimum between the previous point and b
      hi = lo, f_hi = f_lo, d_hi = d_lo;
      lo = b, f_lo = fb, d_lo = db;
      bracketed = true;
      break;
    }
    lo = b, f_lo = fb, d_lo = db;
    b *= 2.0;
  }
  if (!bracketed) return {lo, f_lo};
  // Sectioning. The tol test only ends the search once some decrease was found (lo > 0);
  // until then the interval keeps shrinking towards 0 (up to max_iterations evaluations).
  while (evaluations < o.max_iterations && (std::abs(hi - lo) >= tol || lo == 0.0)) {
    const double left = std::min(lo, hi), right = std::max(lo, hi);
    const double width = right - left;
    double c = std::isfinite(f_hi) && std::isfinite(d_hi)
                   ? CubicMinimizer(lo, f_lo, d_lo, hi, f_hi, d_hi)
                   : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(c)) c = 0.5 * (left + right);
    c = std::clamp(c, left + o.gamma * width, right - o.gamma * width);
    double dc = 0.0;
    const double fc = line.Value(c, &dc);
    ++evaluations;
    if (!decrease_ok(c, fc) || fc >= f_lo) {
      hi = c, f_hi = fc, d_hi = dc;
    } else {
      if (std::abs(dc) <= -o.beta * dphi0) return {c, fc};
      if (dc * (hi - lo) >= 0.0) hi = lo, f_hi = f_lo, d_hi = d_lo;
      lo = c, f_lo = fc, d_lo = dc;
    }
  }
  return {lo, f_lo};
}

// srchbac: Dennis & Schnabel (1983) A6.3.1 backtracking (quadratic, then cubic model of
// E(a), new step limited to [low_limit, up_limit] times the old), with the A6.3.1mod
// extension: when the first step already decreases E sufficiently but E'(a) < beta E'(0), the
// step is doubled (up to max_step) and then refined between the last good and the first bad
// step.
Search Backtracking(LineFunction& line, const LineSearchOptions& o, double phi0, double dphi0,
                    double initial_step, double direction_norm) {
  const auto decrease_ok = [&](double a, double fa) { return fa <= phi0 + o.alpha * a * dphi0; };
  const double max_a = o.max_step / direction_norm;
  const double min_a = o.min_step / direction_norm;
  double a = std::min(initial_step, max_a);
  double a_prev = 0.0, f_prev = 0.0;
  bool first = true;
  for (int evaluation = 0; evaluation < o.max_iterations; ++evaluation) {
    const double fa = line.Value(a);
    if (decrease_ok(a, fa)) {
      if (!first || a >= max_a) return {a, fa};
      double da = 0.0;
      line.Value(a, &da);
      if (da >= o.beta * dphi0) return {a, fa};
      // A6.3.1mod: extrapolate while alpha holds and beta fails.
      double a_lo = a, f_lo = fa, d_lo = da;
      double a_hi = a, f_hi = fa;
      while (evaluation < o.max_iterations && a_lo < max_a) {
        a_hi = std::min(2.0 * a_lo, max_a);
        double d_hi = 0.0;
        f_hi = line.Value(a_hi, &d_hi);
        ++evaluation;
        if (!decrease_ok(a_hi, f_hi)) break;
        if (d_hi >= o.beta * dphi0) return {a_hi, f_hi};
        a_lo = a_hi, f_lo = f_hi, d_lo = d_hi;
      }
      if (a_lo >= max_a || a_hi == a_lo) return {a_lo, f_lo};
      // Refine in (a_lo, a_hi): a_lo satisfies alpha but not beta, a_hi fails alpha.
      while (evaluation < o.max_iterations && (a_hi - a_lo) > min_a) {
        const double width = a_hi - a_lo;
        double increment = std::isfinite(f_hi)
                               ? -d_lo * width * width / (2.0 * (f_hi - (f_lo + d_lo * width)))
                               : 0.5 * width;
        if (!(increment >= 0.2 * width)) increment = 0.2 * width;
        if (increment > 0.8 * width) increment = 0.8 * width;
        const double c = a_lo + increment;
        double dc = 0.0;
        const double fc = line.Value(c, &dc);
        ++evaluation;
        if (!decrease_ok(c, fc)) {
          a_hi = c, f_hi = fc;
        } else {
          if (dc >= o.beta * dphi0) return {c, fc};
          a_lo = c, f_lo = fc, d_lo = dc;
        }
      }
      return {a_lo, f_lo};
    }
    // Backtrack.
    if (a < min_a) break;
    double a_new;
    if (!std::isfinite(fa)) {
      a_new = o.up_limit * a;
    } else if (first) {
      a_new = -dphi0 * a * a / (2.0 * (fa - phi0 - dphi0 * a));  // minimiser of the quadratic
    } else {
      // Minimiser of the cubic through E(0), E'(0), E(a), E(a_prev) (D&S A6.3.1).
      const double t1 = fa - phi0 - a * dphi0;
      const double t2 = f_prev - phi0 - a_prev * dphi0;
      const double ca = (t1 / (a * a) - t2 / (a_prev * a_prev)) / (a - a_prev);
      const double cb = (-a_prev * t1 / (a * a) + a * t2 / (a_prev * a_prev)) / (a - a_prev);
      if (ca == 0.0) {
        a_new = -dphi0 / (2.0 * cb);
      } else {
        const double discriminant = cb * cb - 3.0 * ca * dphi0;
        a_new = discriminant >= 0.0 ? (-cb + std::sqrt(discriminant)) / (3.0 * ca)
                                    : o.up_limit * a;
      }
    }
    if (!std::isfinite(a_new)) a_new = o.up_limit * a;
    a_prev = a;
    f_prev = fa;
    a = std::clamp(a_new, o.low_limit * a, o.up_limit * a);
    first = false;
  }
  return {0.0, phi0};
}

// Interval location shared by srchgol and srchbre: steps delta, 2 delta, 4 delta, ... (capped
// at bmax) until E rises; the minimum then lies in [lo, hi] with E(mid) below both ends.
struct Bracket {
  double lo, mid, hi;
  double f_mid;
  bool found;      // false: E still falling at bmax (mid = bmax is returned)
};
Bracket LocateInterval(LineFunction& line, const LineSearchOptions& o, double phi0,
                       double initial_step, int* evaluations) {
  double a = 0.0, b = std::min(initial_step, o.bmax);
  double fb = line.Value(b);
  ++*evaluations;
  if (fb >= phi0) {
    // The minimum lies in (0, b): start sectioning with the golden point as the middle.
    return {0.0, -1.0, b, kInf, true};
  }
  while (*evaluations < o.max_iterations) {
    if (b >= o.bmax) return {a, b, b, fb, false};
    const double c = std::min(2.0 * b, o.bmax);
    const double fc = line.Value(c);
    ++*evaluations;
    if (fc >= fb) return {a, b, c, fb, true};
    a = b;
    b = c, fb = fc;
  }
  return {a, b, b, fb, false};
}

// srchgol: golden-section reduction of the bracket until it is shorter than tol.
Search GoldenSection(LineFunction& line, const LineSearchOptions& o, double phi0,
                     double initial_step) {
  const double tol = o.delta / o.scale_tolerance;
  int evaluations = 0;
  const Bracket bracket = LocateInterval(line, o, phi0, initial_step, &evaluations);
  if (!bracket.found) return {bracket.mid, bracket.f_mid};
  double best = 0.0, f_best = phi0;
  if (bracket.mid > 0.0 && bracket.f_mid < f_best) best = bracket.mid, f_best = bracket.f_mid;
  double lo = bracket.lo, hi = bracket.hi;
  double x1 = hi - kTau * (hi - lo), x2 = lo + kTau * (hi - lo);
  double f1 = line.Value(x1), f2 = line.Value(x2);
  evaluations += 2;
  // As in srchcha, the tol test only ends the search once a point below E(0) is known.
  while ((hi - lo >= tol || !(std::min(f1, f2) < f_best)) && evaluations < o.max_iterations) {
    if (f1 <= f2) {  // ties (two non-finite points too) shrink towards the start
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kTau * (hi - lo);
      f1 = line.Value(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kTau * (hi - lo);
      f2 = line.Value(x2);
    }
    ++evaluations;
  }
  if (f1 < f_best) best = x1, f_best = f1;
  if (f2 < f_best) best = x2, f_best = f2;
  return {best, f_best};
}

// srchbre: Brent (1973) ch. 5 localmin on the located interval: parabolic interpolation through
// the three best points when it falls inside the interval and moves less than half the step
// before last, golden section otherwise; stops when the interval is within tol of the best x.
Search Brent(LineFunction& line, const LineSearchOptions& o, double phi0, double initial_step) {
  const double tol = o.delta / o.scale_tolerance;
  const double golden = 1.0 - kTau;  // 0.381966
  int evaluations = 0;
  const Bracket bracket = LocateInterval(line, o, phi0, initial_step, &evaluations);
  if (!bracket.found) return {bracket.mid, bracket.f_mid};
  double lo = bracket.lo, hi = bracket.hi;
  double xb, fb;  // best point so far
  if (bracket.mid > 0.0) {
    xb = bracket.mid, fb = bracket.f_mid;
  } else {
    xb = lo + golden * (hi - lo);
    fb = line.Value(xb);
    ++evaluations;
  }
  double w = xb, fw = fb, v = xb, fv = fb;
  double step = 0.0, step_before = 0.0;
  while (evaluations < o.max_iterations) {
    const double middle = 0.5 * (lo + hi);
    const double tol1 = fb < phi0 ? 0.5 * tol : 0.5 * std::min(tol, 0.25 * (hi - lo));
    if (fb < phi0 && std::abs(xb - middle) <= 2.0 * tol1 - 0.5 * (hi - lo)) break;
    bool parabolic = false;
    if (std::abs(step_before) > tol1) {
      // Parabola through (v, fv), (w, fw), (xb, fb).
      double r = (xb - w) * (fb - fv);
      double q = (xb - v) * (fb - fw);
      double p = (xb - v) * q - (xb - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double previous = step_before;
      step_before = step;
      if (std::abs(p) < std::abs(0.5 * q * previous) && p > q * (lo - xb) &&
          p < q * (hi - xb)) {
        step = p / q;
        const double u = xb + step;
        if (u - lo < 2.0 * tol1 || hi - u < 2.0 * tol1) step = xb < middle ? tol1 : -tol1;
        parabolic = true;
      }
    }
    if (!parabolic) {
      step_before = (xb >= middle) ? lo - xb : hi - xb;
      step = golden * step_before;
    }
    const double u = std::abs(step) >= tol1 ? xb + step : xb + std::copysign(tol1, step);
    const double fu = line.Value(u);
    ++evaluations;
    if (fu < fb || (fu == fb && std::isfinite(fu))) {
      if (u >= xb) lo = xb; else hi = xb;
      v = w, fv = fw;
      w = xb, fw = fb;
      xb = u, fb = fu;
    } else {
      if (u < xb) lo = u; else hi = u;
      if (fu <= fw || w == xb) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == xb || v == w) {
        v = u, fv = fu;
      }
    }
  }
  if (!(fb < phi0)) return {0.0, phi0};
  return {xb, fb};
}

// ---------------------------------------------------------------------------------------------
// The MATLAB forms (stateful overload). Each follows the function file's published description
// as training-reference §2b and issue 13 summarise it, with MATLAB's first steps, carried delta
// and tol, and guards.

// MATLAB's min and max ignore NaN operands (std::min/max do not); the MATLAB forms use these so
// that a NaN interpolation falls back to the other bound as MATLAB's would.
double MatlabMin(double p, double q) {
  if (std::isnan(p)) return q;
  if (std::isnan(q)) return p;
  return std::min(p, q);
}
double MatlabMax(double p, double q) {
  if (std::isnan(p)) return q;
  if (std::isnan(q)) return p;
  return std::max(p, q);
}

// Largest number of passes of srchbac's main loop. MATLAB has none; its loop cannot end when
// the first step is exactly 1, satisfies the alpha but not the beta condition, and cannot be
// extended (|d| >= maxstep). The cap only ends that case (no evaluations happen in it).
constexpr int kMatlabBacktrackingPassCap = 10000;
// Safety cap on the evaluations of srchgol's and srchbre's reductions (MATLAB has none; tol
// ends them after a few dozen at most in every finite case).
constexpr int kMatlabReductionEvaluationCap = 10000;
// srchcha's section-step cap (R2012b).
constexpr int kMatlabCharalambousSectionCap = 100;

// E(origin + a d) and its slope, origin = x (+ a shift srchgol may apply), with evaluation
// counts; non-finite costs are +infinity (slope +infinity too).
class MatlabLine {
 public:
  MatlabLine(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
             const Eigen::Ref<const Vector>& d, Vector* point, Vector* gradient)
      : f_(f), origin_(x), d_(d), point_(*point), gradient_(*gradient) {}

  double Cost(double a) { return Evaluate(a, false, nullptr); }
  double CostAndSlope(double a, double* slope) { return Evaluate(a, true, slope); }
  // origin <- origin + s d (srchgol's probe behind the start).
  void ShiftOrigin(double s) {
    origin_ += s * d_;
    shifted_ = true;
    shift_ += s;
    has_last_ = false;
  }
  bool shifted() const { return shifted_; }
  double shift() const { return shift_; }

  // Leaves point = origin + a d and gradient = its gradient (reusing the last evaluation when
  // it was there with a gradient); returns the cost. a == 0 from the unshifted origin is the
  // start: (cost0, gradient0), no evaluation.
  double Finish(double a, double cost0, const Eigen::Ref<const Vector>& gradient0) {
    if (a == 0.0 && !shifted_) {
      point_ = origin_;
      gradient_ = gradient0;
      return cost0;
    }
    if (has_last_ && last_step_ == a && last_has_gradient_) return last_cost_;
    double slope = 0.0;
    return CostAndSlope(a, &slope);
  }

  int num_cost() const { return num_cost_; }
  int num_gradient() const { return num_gradient_; }
  int num_non_finite() const { return num_non_finite_; }

 private:
  double Evaluate(double a, bool with_gradient, double* slope) {
    point_.noalias() = origin_ + a * d_;
    double cost = 0.0;
    const bool ok = f_.Evaluate(point_, &cost, with_gradient ? &gradient_ : nullptr);
    ++num_cost_;
    if (with_gradient) ++num_gradient_;
    has_last_ = true;
    last_step_ = a;
    last_has_gradient_ = with_gradient && ok;
    if (!ok || !std::isfinite(cost)) {
      ++num_non_finite_;
      last_has_gradient_ = false;
      last_cost_ = kInf;
      if (slope) *slope = kInf;
      return kInf;
    }
    last_cost_ = cost;
    if (slope) *slope = gradient_.dot(d_);
    return cost;
  }

  DifferentiableFunction& f_;
  Vector origin_;
  Eigen::Ref<const Vector> d_;
  Vector& point_;
  Vector& gradient_;
  bool shifted_ = false;
  double shift_ = 0.0;
  bool has_last_ = false;
  bool last_has_gradient_ = false;
  double last_step_ = 0.0;
  double last_cost_ = kInf;
  int num_cost_ = 0;
  int num_gradient_ = 0;
  int num_non_finite_ = 0;
};

// MATLAB's estimate of the first step from the last epoch's cost change: |2 ch_perf / E'(0)|
// (Fletcher 1987, Practical Methods of Optimization, ch. 2: a = 2 dE / E'(0)); NNT 4's srchcha
// takes -2 ch_perf / E'(0) without the abs().
double FirstStepEstimate(double cost_change, double dphi0, bool with_abs) {
  const double estimate = -2.0 * cost_change / dphi0;
  return with_abs ? std::abs(estimate) : estimate;
}

// srchcha (Charalambous 1992, IEE Proc. G 139(3)): from b = max(delta, |2 ch_perf / E'(0)|),
// while the slope at b is negative the step changes by a factor 3 (up when E(b) <= E(a),
// down otherwise; R2012b only while delta > minstep); once it is not, a cubic through
// (a, E, E') and (b, E, E') gives the next point, kept within [gamma, 1 - gamma] of [a, b].
// Ends when the best point meets E <= E(0) + alpha a E'(0) and |E'| <= beta |E'(0)|, or b - a
// <= tol (R2012b also: E(a) == E(b), or 100 sections). Returns the best of a and b.
Search MatlabCharalambous(MatlabLine& line, const LineSearchOptions& o, double phi0,
                          double dphi0, LineSearchState* state) {
  const bool r2012b = o.matlab_release == LineSearchOptions::MatlabRelease::kR2012b;
  constexpr double kScale = 3.0;  // srchcha's expansion factor
  const double gamma_far = 1.0 - o.gamma;
  double delta = MatlabMax(state->delta, FirstStepEstimate(state->cost_change, dphi0, r2012b));
  double a = 0.0, fa = phi0, da = dphi0;
  double b = delta, db = 0.0;
  double fb = line.CostAndSlope(b, &db);
  double best = 0.0, f_best = 0.0, d_best = 0.0;
  const auto take_best = [&] {
    if (fa < fb) {
      best = a, f_best = fa, d_best = da;
    } else {
      best = b, f_best = fb, d_best = db;
    }
  };
  take_best();
  const auto acceptable = [&] {
    return f_best <= phi0 + o.alpha * best * dphi0 && std::abs(d_best) <= std::abs(o.beta * dphi0);
  };
  int sections = 0;
  while (b - a > state->tolerance &&
         (!r2012b || (fb != fa && sections < kMatlabCharalambousSectionCap)) && !acceptable()) {
    const double width = b - a;
    if (db < 0.0 && (!r2012b || delta > o.min_step)) {
      delta = fb > fa ? delta / kScale : delta * kScale;
    } else {
      // Minimiser of the cubic through (a, fa, da), (b, fb, db) as an offset from a (the point
      // of Nocedal & Wright 2006, eq. 3.59), safeguarded to [gamma, 1 - gamma] (b - a).
      const double z = 3.0 * (fa - fb) / width + da + db;
      const double w = std::sqrt(z * z - da * db);
      const double denominator = db - da + 2.0 * w;
      const double cubic = (r2012b && denominator == 0.0)
                               ? gamma_far * width
                               : width * (1.0 - (db + w - z) / denominator);
      delta = MatlabMax(o.gamma * width, MatlabMin(cubic, gamma_far * width));
    }
    const double t = a + delta;
    double dt = 0.0;
    const double ft = line.CostAndSlope(t, &dt);
    ++sections;
    if (t > b) {
      a = b, fa = fb, da = db;
      b = t, fb = ft, db = dt;
    } else if (dt > 0.0 || ft > fa) {
      b = t, fb = ft, db = dt;
    } else {
      a = t, fa = ft, da = dt;
    }
    take_best();
  }
  state->delta = std::max(best, o.delta);
  const double tolerance = state->delta / o.scale_tolerance;
  if (r2012b || tolerance < state->tolerance) state->tolerance = tolerance;
  return {best, f_best};
}

// srchbac (Dennis & Schnabel 1983, A6.3.1mod): first trial lambda = max(1, |2 ch_perf /
// E'(0)|); while the alpha condition fails, backtrack to the minimiser of a quadratic (first
// time) or cubic model, limited to [low_limit, up_limit] lambda, until lambda < minlambda.
// When alpha holds and beta fails on the first pass, lambda doubles (up to maxstep / |d|) while
// both stay so, then the step is refined between the last good and the first bad lambda.
// Returns lambda when E(lambda) <= E(0), else 0; delta = max(a, options.delta), tol =
// delta / scal_tol.
Search MatlabBacktracking(MatlabLine& line, const LineSearchOptions& o, double phi0,
                          double dphi0, double direction_norm, LineSearchState* state) {
  const double min_lambda = std::min(o.min_step / direction_norm, o.min_step / std::abs(dphi0));
  const double max_lambda = o.max_step / direction_norm;
  // alpha condition, with Dennis & Schnabel's allowance for a decrease below alpha lambda E'(0)
  // in absolute terms.
  const auto alpha_holds = [&](double lambda, double f_lambda) {
    return f_lambda <= phi0 + o.alpha * lambda * dphi0 ||
           (f_lambda < phi0 && phi0 < -o.alpha * lambda * dphi0);
  };
  double lambda = std::max(1.0, FirstStepEstimate(state->cost_change, dphi0, true));
  double f_lambda = line.Cost(lambda);
  double d_lambda = 0.0;
  bool slope_known = false;
  const auto slope_at = [&](double at) {
    line.CostAndSlope(at, &d_lambda);
    slope_known = true;
  };
  double lambda_prev = 0.0, f_prev = 0.0;
  bool first = true;
  bool done = false;
  for (int pass = 0; !done && pass < kMatlabBacktrackingPassCap; ++pass) {
    if (alpha_holds(lambda, f_lambda)) {
      if (!slope_known) slope_at(lambda);
      if (d_lambda < o.beta * dphi0) {
        if (first && direction_norm < o.max_step) {  // extend while alpha holds, beta fails
          while (alpha_holds(lambda, f_lambda) && d_lambda < o.beta * dphi0 &&
                 lambda < max_lambda) {
            lambda_prev = lambda, f_prev = f_lambda;
            lambda = std::min(2.0 * lambda, max_lambda);
            f_lambda = line.Cost(lambda);
            slope_known = false;
            if (alpha_holds(lambda, f_lambda)) slope_at(lambda);
          }
        }
        if (lambda < 1.0 || (lambda > 1.0 && f_lambda > phi0 + o.alpha * lambda * dphi0)) {
          // Refine between lo (alpha holds, beta fails) and lo + width (alpha fails) by the
          // minimiser of the quadratic through E(lo), E'(lo), E(hi), at least 0.2 width in.
          double lo = std::min(lambda, lambda_prev);
          double width = std::abs(lambda_prev - lambda);
          double f_lo = lambda < lambda_prev ? f_lambda : f_prev;
          double f_hi = lambda < lambda_prev ? f_prev : f_lambda;
          while (d_lambda < o.beta * dphi0 && width > min_lambda) {
            double increment =
                -d_lambda * width * width / (2.0 * (f_hi - (f_lo + d_lambda * width)));
            if (increment < 0.2 * width) increment = 0.2 * width;
            lambda = lo + increment;
            f_lambda = line.Cost(lambda);
            slope_known = false;
            if (f_lambda > phi0 + o.alpha * lambda * dphi0 &&
                (f_lambda >= phi0 || phi0 >= -o.alpha * lambda * dphi0)) {
              width = increment;
              f_hi = f_lambda;
            } else {
              slope_at(lambda);
              if (d_lambda < o.beta * dphi0) {
                lo = lambda;
                width -= increment;
                f_lo = f_lambda;
              }
            }
          }
          if (d_lambda < o.beta * dphi0 || f_lo < f_lambda) {  // fall back to the good end
            lambda = lo;
            f_lambda = line.Cost(lambda);
            slope_known = false;
          }
          done = true;
        } else if (lambda > 1.0 && f_lambda <= phi0 + o.alpha * lambda * dphi0) {
          done = true;
        }
      } else {
        done = true;
      }
    } else if (lambda < min_lambda) {
      done = true;  // no acceptable step (MATLAB retcode 1)
    } else {
      double candidate;
      if (first) {
        // Minimiser of the quadratic through E(0), E'(0), E(lambda) (D&S A6.3.1).
        candidate = -dphi0 / (2.0 * (f_lambda - phi0 - dphi0));
      } else {
        // Minimiser of the cubic through E(0), E'(0), E(lambda), E(lambda_prev) (D&S A6.3.1).
        const double l = lambda, p = lambda_prev;
        const double t1 = f_lambda - phi0 - dphi0 * l;
        const double t2 = f_prev - phi0 - dphi0 * p;
        const double c3 = (t1 / (l * l) - t2 / (p * p)) / (l - p);
        const double c2 = (-p * t1 / (l * l) + l * t2 / (p * p)) / (l - p);
        candidate = c3 == 0.0 ? -dphi0 / (2.0 * c2)
                              : (-c2 + std::sqrt(c2 * c2 - 3.0 * c3 * dphi0)) / (3.0 * c3);
      }
      // A non-finite cost makes both models meaningless (MATLAB's would give NaN and stop):
      // take the largest reduction allowed instead.
      if (!std::isfinite(f_lambda)) candidate = o.up_limit * lambda;
      if (candidate > o.up_limit * lambda) candidate = o.up_limit * lambda;
      lambda_prev = lambda, f_prev = f_lambda;
      lambda = candidate < o.low_limit * lambda ? o.low_limit * lambda : candidate;
      if (std::isnan(lambda)) return {0.0, phi0};  // MATLAB: a NaN step ends with a = 0
      f_lambda = line.Cost(lambda);
      slope_known = false;
    }
    first = false;
  }
  const double step = f_lambda <= phi0 ? lambda : 0.0;
  state->delta = std::max(step, o.delta);
  state->tolerance = state->delta / o.scale_tolerance;
  return {step, step > 0.0 ? f_lambda : phi0};
}

// srchgol (golden section, Scales 1985 p. 33; tau = 0.618 as MATLAB): first trial b = max(delta,
// |2 ch_perf / E'(0)|); a probe at -tol d becomes the origin (and b = 2 delta) when it is lower;
// interval location by doubling b up to bmax while E falls; golden-section reduction while b - a
// > tol and the best point misses sufficient decrease.
Search MatlabGoldenSection(MatlabLine& line, const LineSearchOptions& o, double phi0,
                           double dphi0, LineSearchState* state) {
  constexpr double kTauMatlab = 1.0 - 0.618;  // srchgol's tau1 (0.618 rounded as in MATLAB)
  state->delta = MatlabMax(state->delta, FirstStepEstimate(state->cost_change, dphi0, true));
  const double tol = state->tolerance;
  double a = 0.0, a_prev = 0.0, b = state->delta;
  double fa = phi0, fa_prev = phi0;
  const double f_behind = line.Cost(-tol);
  if (f_behind < fa) {
    fa = f_behind;
    line.ShiftOrigin(-tol);
    b = 2.0 * state->delta;
  }
  double fb = line.Cost(b);
  while (fa > fb && b < o.bmax) {  // interval location
    a_prev = a, fa_prev = fa;
    a = b, fa = fb;
    b *= 2.0;
    fb = line.Cost(b);
  }
  double c, fc;
  if (a == a_prev) {
    c = a + kTauMatlab * (b - a);
    fc = line.Cost(c);
  } else {
    c = a, fc = fa;
    a = a_prev, fa = fa_prev;
  }
  double e = b - kTauMatlab * (b - a);
  double fe = line.Cost(e);
  double f_best = std::min(std::min(fa, fb), std::min(fc, fe));
  // Ties go to b, then c, then e, then a (MATLAB's selection order).
  double best = fb <= f_best ? b : fc <= f_best ? c : fe <= f_best ? e : a;
  for (int evaluations = 0; b - a > tol && f_best >= phi0 + o.alpha * best * dphi0 &&
                            evaluations < kMatlabReductionEvaluationCap;
       ++evaluations) {
    if ((fc < fe && fb >= std::min(fa, std::min(fc, fe))) ||
        fa < std::min(fb, std::min(fc, fe))) {  // the minimum lies in [a, e]
      b = e, fb = fe;
      e = c, fe = fc;
      c = a + kTauMatlab * (b - a);
      if (c == a) b = c = e = a;  // the interval is below round-off
      fc = line.Cost(c);
      if (fc < f_best) f_best = fc, best = c;
    } else {  // in [c, b]
      a = c, fa = fc;
      c = e, fc = fe;
      e = b - kTauMatlab * (b - a);
      if (e == b) b = c = e = a;
      fe = line.Cost(e);
      if (fe < f_best) f_best = fe, best = e;
    }
  }
  state->delta = std::max(best, o.delta);
  state->tolerance = state->delta / o.scale_tolerance;
  return {best, f_best};
}

// srchbre (Brent 1973 ch. 5 as MATLAB varies it; Scales 1985 p. 46): first trial b =
// max(delta, |2 ch_perf / E'(0)|), interval location by doubling up to bmax; an interior point
// by golden sections of [a, b] while it is not below E(b); then quadratic interpolation through
// the three interior points (golden section when it falls outside (a, b) or the points are too
// close), keeping E(a) at or above the new points (else b moves in and a new golden interior
// point is taken), while b - a > tol and the current point misses sufficient decrease.
Search MatlabBrent(MatlabLine& line, const LineSearchOptions& o, double phi0, double dphi0,
                   LineSearchState* state) {
  constexpr double kTauMatlab = 1.0 - 0.618;
  state->delta = MatlabMax(state->delta, FirstStepEstimate(state->cost_change, dphi0, true));
  const double tol = state->tolerance;
  double a = 0.0, a_prev = 0.0, b = state->delta;
  double fa = phi0, fa_prev = phi0;
  double fb = line.Cost(b);
  while (fa > fb && b < o.bmax) {
    a_prev = a, fa_prev = fa;
    a = b, fa = fb;
    b *= 2.0;
    fb = line.Cost(b);
  }
  // v, w, u: Brent's three interior points (u the current, w the one before, v the oldest).
  double v = a, w = a, u = a, fv = fa, fw = fa, fu = fa;
  const auto golden_interior = [&] {
    v = a + kTauMatlab * (b - a);
    w = u = v;
    fv = line.Cost(v);
    fw = fu = fv;
  };
  if (a == a_prev) {  // E rose at the first trial: find an interior point below E(b)
    fv = fb;
    v = b;
    while (fv >= fb && v == b && b - a > tol) {
      golden_interior();
      if (fv >= fb && fa <= fv) b = v, fb = fv;
    }
  } else {
    v = w = u = a;
    fv = fw = fu = fa;
    a = a_prev, fa = fa_prev;
  }
  double span_max = w, span_min = w;
  for (int evaluations = 0; b - a > tol && fu >= phi0 + o.alpha * u * dphi0 &&
                            evaluations < kMatlabReductionEvaluationCap;
       ++evaluations) {
    double trial = 0.0;
    bool golden = true;
    if (w != u && w != v && u != v && span_max - span_min > 0.02 * (b - a)) {
      // Vertex of the parabola through the three points, sorted by abscissa (ties keep order).
      double z[3] = {v, w, u}, fz[3] = {fv, fw, fu};
      for (int i = 0; i < 3; ++i) {
        for (int j = 2; j > i; --j) {
          if (z[j] < z[j - 1]) {
            std::swap(z[j], z[j - 1]);
            std::swap(fz[j], fz[j - 1]);
          }
        }
      }
      const double numerator = (z[2] * z[2] - z[1] * z[1]) * fz[0] +
                               (z[1] * z[1] - z[0] * z[0]) * fz[2] +
                               (z[0] * z[0] - z[2] * z[2]) * fz[1];
      const double denominator =
          (z[2] - z[1]) * fz[0] + (z[1] - z[0]) * fz[2] + (z[0] - z[2]) * fz[1];
      if (denominator == 0.0) break;  // MATLAB ends the search on a flat parabola
      const double vertex = 0.5 * numerator / denominator;
      if (vertex < b && a < vertex) trial = vertex, golden = false;
    }
    if (golden) trial = u >= 0.5 * (a + b) ? u - kTauMatlab * (u - a) : u + kTauMatlab * (b - u);
    const double f_trial = line.Cost(trial);
    if (f_trial <= fu) {
      if (trial < u) {
        b = u, fb = fu;
      } else if (fa >= f_trial) {
        a = u, fa = fu;
      } else {
        b = u, fb = fu;
        golden_interior();
      }
      v = w, fv = fw;
      w = u, fw = fu;
      u = trial, fu = f_trial;
    } else {
      if (trial < u) {
        if (fa >= f_trial) {
          a = trial, fa = f_trial;
        } else {
          b = trial, fb = f_trial;
          golden_interior();
        }
      } else {
        b = trial, fb = f_trial;
      }
      if (f_trial <= fw || w == u) {
        v = w, fv = fw;
        w = trial, fw = f_trial;
      } else if (f_trial <= fv || v == u || v == w) {
        v = trial, fv = f_trial;
      }
    }
    span_min = std::min(w, std::min(u, v));
    span_max = std::max(w, std::max(u, v));
  }
  // The lowest of a, b, v, w, u (the first of them on ties).
  const double points[5] = {a, b, v, w, u}, costs[5] = {fa, fb, fv, fw, fu};
  int lowest = 0;
  for (int i = 1; i < 5; ++i) {
    if (costs[i] < costs[lowest]) lowest = i;
  }
  state->delta = std::max(points[lowest], o.delta);
  state->tolerance = state->delta / o.scale_tolerance;
  return {points[lowest], costs[lowest]};
}

}  // namespace

std::string_view ToString(LineSearchType type) {
  switch (type) {
    case LineSearchType::kCharalambous: return "cha";
    case LineSearchType::kBacktracking: return "bac";
    case LineSearchType::kGoldenSection: return "gol";
    case LineSearchType::kBrent: return "bre";
  }
  return "unknown";
}

std::string_view MatlabName(LineSearchType type) {
  switch (type) {
    case LineSearchType::kCharalambous: return "srchcha";
    case LineSearchType::kBacktracking: return "srchbac";
    case LineSearchType::kGoldenSection: return "srchgol";
    case LineSearchType::kBrent: return "srchbre";
  }
  return "unknown";
}

std::optional<LineSearchType> LineSearchTypeFromString(std::string_view name) {
  for (LineSearchType type : {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                              LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    if (name == ToString(type) || name == MatlabName(type)) return type;
  }
  return std::nullopt;
}

bool LineSearchOptions::IsValid(std::string* error) const {
  using internal::Require;
  return Require(scale_tolerance > 0.0, "line_search.scale_tolerance", "must be > 0", error) &&
         Require(alpha > 0.0 && alpha < 1.0, "line_search.alpha", "must be in (0, 1)", error) &&
         Require(beta > 0.0 && beta < 1.0, "line_search.beta", "must be in (0, 1)", error) &&
         Require(alpha < beta, "line_search.alpha", "must be < line_search.beta", error) &&
         Require(delta > 0.0 && std::isfinite(delta), "line_search.delta", "must be > 0", error) &&
         Require(gamma > 0.0 && gamma < 0.5, "line_search.gamma", "must be in (0, 0.5)", error) &&
         Require(low_limit > 0.0 && low_limit <= up_limit, "line_search.low_limit",
                 "must be in (0, line_search.up_limit]", error) &&
         Require(up_limit < 1.0, "line_search.up_limit", "must be < 1", error) &&
         Require(max_step > 0.0, "line_search.max_step", "must be > 0", error) &&
         Require(min_step > 0.0 && min_step < max_step, "line_search.min_step",
                 "must be in (0, line_search.max_step)", error) &&
         Require(bmax > 0.0, "line_search.bmax", "must be > 0", error) &&
         Require(max_iterations >= 3, "line_search.max_iterations", "must be >= 3", error);
}

LineSearchResult LineSearch(LineSearchType type, const LineSearchOptions& options,
                            DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                            const Eigen::Ref<const Vector>& direction, double cost0,
                            const Eigen::Ref<const Vector>& gradient0, double initial_step,
                            Vector* x_new, Vector* gradient_new) {
  LineSearchResult result;
  const double dphi0 = gradient0.dot(direction);
  const double direction_norm = direction.norm();
  x_new->resize(x.size());
  gradient_new->resize(x.size());
  LineFunction line(f, x, direction, x_new, gradient_new);
  Search search{0.0, cost0};
  if (dphi0 < 0.0 && direction_norm > 0.0 && std::isfinite(dphi0)) {
    const double a0 = initial_step > 0.0 && std::isfinite(initial_step) ? initial_step
                                                                         : options.delta;
    switch (type) {
      case LineSearchType::kCharalambous:
        search = Charalambous(line, options, cost0, dphi0, a0);
        break;
      case LineSearchType::kBacktracking:
        search = Backtracking(line, options, cost0, dphi0, a0, direction_norm);
        break;
      case LineSearchType::kGoldenSection:
        search = GoldenSection(line, options, cost0, a0);
        break;
      case LineSearchType::kBrent:
        search = Brent(line, options, cost0, a0);
        break;
    }
  }
  if (!(search.cost < cost0) || !(search.step > 0.0)) search = {0.0, cost0};
  result.step = search.step;
  result.cost = line.Finish(search.step, cost0, gradient0);
  if (!std::isfinite(result.cost)) {  // the gradient failed at the accepted point
    result.step = 0.0;
    result.cost = line.Finish(0.0, cost0, gradient0);
  }
  result.sufficient_decrease =
      result.step > 0.0 && result.cost <= cost0 + options.alpha * result.step * dphi0;
  result.num_cost_evaluations = line.num_cost();
  result.num_gradient_evaluations = line.num_gradient();
  result.num_non_finite = line.num_non_finite();
  return result;
}

LineSearchState LineSearchState::Start(const LineSearchOptions& options) {
  LineSearchState state;
  state.delta = options.delta;
  state.tolerance = options.delta / options.scale_tolerance;
  return state;
}

LineSearchResult LineSearch(LineSearchType type, const LineSearchOptions& options,
                            DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                            const Eigen::Ref<const Vector>& direction, double cost0,
                            const Eigen::Ref<const Vector>& gradient0, LineSearchState* state,
                            Vector* x_new, Vector* gradient_new) {
  LineSearchResult result;
  const double dphi0 = gradient0.dot(direction);
  const double direction_norm = direction.norm();
  x_new->resize(x.size());
  gradient_new->resize(x.size());
  MatlabLine line(f, x, direction, x_new, gradient_new);
  Search search{0.0, cost0};
  // MATLAB's searches assume a descent direction; without one there is nothing to search
  // (MATLAB's trainers reset the direction before calling).
  if (dphi0 < 0.0 && direction_norm > 0.0 && std::isfinite(dphi0)) {
    switch (type) {
      case LineSearchType::kCharalambous:
        search = MatlabCharalambous(line, options, cost0, dphi0, state);
        break;
      case LineSearchType::kBacktracking:
        search = MatlabBacktracking(line, options, cost0, dphi0, direction_norm, state);
        break;
      case LineSearchType::kGoldenSection:
        search = MatlabGoldenSection(line, options, cost0, dphi0, state);
        break;
      case LineSearchType::kBrent:
        search = MatlabBrent(line, options, cost0, dphi0, state);
        break;
    }
  }
  result.step = search.step;
  result.origin_offset = line.shift();
  result.cost = line.Finish(search.step, cost0, gradient0);
  result.sufficient_decrease =
      result.step > 0.0 && result.cost <= cost0 + options.alpha * result.step * dphi0;
  result.num_cost_evaluations = line.num_cost();
  result.num_gradient_evaluations = line.num_gradient();
  result.num_non_finite = line.num_non_finite();
  // MATLAB's trainers apply the step from x whatever origin the search measured it from.
  x_new->noalias() = x + result.step * direction;
  return result;
}

}  // namespace propsense::train
