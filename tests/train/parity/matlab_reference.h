#pragma once
// A small, plain reference implementation of the MATLAB shallow-network training functions'
// epochs, for the parity tests (issue 13 part 2). Written from the published algorithms
// (training-reference §2; Moller 1993 for trainscg; Charalambous 1992 for srchcha; Dennis &
// Schnabel 1983 A6.3.1mod for srchbac; Scales 1985 pp. 33, 46, 78 for srchgol, srchbre and the
// CG family; Powell 1977 for traincgb; Battiti 1992 for trainoss; Gill, Murray & Wright 1981
// p. 119 for trainbfg; Riedmiller & Braun 1993 for trainrp; Hagan & Menhaj 1994 for trainlm;
// Foresee & Hagan 1997 for trainbr; Nguyen & Widrow 1990 for initnw) with MATLAB's own choices
// (first steps, carried tolerances, restart counters, guards) as its function files describe
// them where training-reference is silent: the current (R2012b and later) form unless a
// function says NNT 4 (2002). Deliberately independent of libtrain: no libtrain header is
// included here. Everything is plain loops and dense matrices, for networks of a dozen weights.
//
// Conventions: g is the gradient of the performance (mse), d the search direction, "epoch" the
// 0-based loop counter of MATLAB's `for epoch = 0:epochs` (the update done in loop pass e turns
// the weights of epoch e into those of epoch e + 1).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace propsense::train::parity {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

// One hidden tansig layer and a purelin output layer, in the flat parameter order of a
// column-major [W1 | b1] (hidden x (inputs + 1)) followed by [W2 | b2] (outputs x (hidden + 1)):
// the order MATLAB's getwb uses per layer as well.
struct TinyProblem {
  int inputs = 1;
  int hidden = 2;
  int outputs = 1;
  Mat p;  // inputs x Q
  Mat t;  // outputs x Q

  int num_parameters() const { return hidden * (inputs + 1) + outputs * (hidden + 1); }
  int num_errors() const { return outputs * static_cast<int>(p.cols()); }
  int w1(int i, int j) const { return i + hidden * j; }
  int b1(int i) const { return hidden * inputs + i; }
  int w2(int k, int i) const { return hidden * (inputs + 1) + k + outputs * i; }
  int b2(int k) const { return hidden * (inputs + 1) + outputs * hidden + k; }

  // Residuals r = y - t (outputs of sample 0, then sample 1, ...) and J = dr/dx (m x n).
  void Jacobian(const Vec& x, Vec* r, Mat* jac) const {
    const int m = num_errors();
    r->setZero(m);
    if (jac) jac->setZero(m, num_parameters());
    std::vector<double> a(static_cast<std::size_t>(hidden));
    for (Eigen::Index q = 0; q < p.cols(); ++q) {
      for (int i = 0; i < hidden; ++i) {
        double n = x[b1(i)];
        for (int j = 0; j < inputs; ++j) n += x[w1(i, j)] * p(j, q);
        a[static_cast<std::size_t>(i)] = std::tanh(n);  // tansig
      }
      for (int k = 0; k < outputs; ++k) {
        const auto row = static_cast<Eigen::Index>(q * outputs + k);
        double y = x[b2(k)];
        for (int i = 0; i < hidden; ++i) y += x[w2(k, i)] * a[static_cast<std::size_t>(i)];
        (*r)[row] = y - t(k, q);
        if (!jac) continue;
        (*jac)(row, b2(k)) = 1.0;
        for (int i = 0; i < hidden; ++i) {
          const double ai = a[static_cast<std::size_t>(i)];
          (*jac)(row, w2(k, i)) = ai;
          const double back = x[w2(k, i)] * (1.0 - ai * ai);  // tansig' = 1 - a^2
          (*jac)(row, b1(i)) = back;
          for (int j = 0; j < inputs; ++j) (*jac)(row, w1(i, j)) = back * p(j, q);
        }
      }
    }
  }
  double Perf(const Vec& x) const {  // mse: sum of squared errors / number of error elements
    Vec r;
    Jacobian(x, &r, nullptr);
    return r.squaredNorm() / num_errors();
  }
  Vec Gradient(const Vec& x) const {  // d mse / dx = (2/m) J^T r
    Vec r;
    Mat jac;
    Jacobian(x, &r, &jac);
    return (2.0 / num_errors()) * jac.transpose() * r;
  }
};

// Weights and performance after 0, 1, ..., K epochs.
struct Trajectory {
  std::vector<Vec> x;
  std::vector<double> perf;
  void Add(const Vec& xk, double perfk) {
    x.push_back(xk);
    perf.push_back(perfk);
  }
};

// ---------------------------------------------------------------------------------------------
// traingd, traingdm, traingda, traingdx (training-reference §2a defaults).
struct GdParams {
  double lr = 0.01, mc = 0.9, lr_inc = 1.05, lr_dec = 0.7, max_perf_inc = 1.04;
};

// traingd: dX = -lr g.
inline Trajectory TrainGd(const TinyProblem& f, Vec x, int epochs, const GdParams& q = {}) {
  Trajectory tr;
  tr.Add(x, f.Perf(x));
  for (int e = 0; e < epochs; ++e) {
    x -= q.lr * f.Gradient(x);
    tr.Add(x, f.Perf(x));
  }
  return tr;
}

// traingdm: dX starts at -lr g(x0) and is dX = mc dX - (1 - mc) lr g every epoch, so the first
// step is -lr g (not -(1 - mc) lr g).
inline Trajectory TrainGdm(const TinyProblem& f, Vec x, int epochs, const GdParams& q = {}) {
  Trajectory tr;
  tr.Add(x, f.Perf(x));
  Vec dx = -q.lr * f.Gradient(x);
  for (int e = 0; e < epochs; ++e) {
    dx = q.mc * dx - (1.0 - q.mc) * q.lr * f.Gradient(x);
    x += dx;
    tr.Add(x, f.Perf(x));
  }
  return tr;
}

// traingda (momentum = false) and traingdx (momentum = true): a trial step; rejected (weights
// kept, lr *= lr_dec; traingdx resets dX to -lr_new g) when perf2 / perf > max_perf_inc; else
// accepted, with lr *= lr_inc when perf2 < perf. traingdx: dX = mc dX - (1 - mc) lr g, from
// dX = -lr g(x0). A rejected epoch counts as an epoch (weights repeated).
inline Trajectory TrainGdAdaptive(const TinyProblem& f, Vec x, int epochs, bool momentum,
                                  const GdParams& q = {}, std::vector<double>* lrs = nullptr) {
  Trajectory tr;
  double perf = f.Perf(x);
  tr.Add(x, perf);
  double lr = q.lr;
  Vec g = f.Gradient(x);
  Vec dx = -lr * g;
  for (int e = 0; e < epochs; ++e) {
    if (lrs) lrs->push_back(lr);
    dx = momentum ? Vec(q.mc * dx - (1.0 - q.mc) * lr * g) : Vec(-lr * g);
    const Vec x2 = x + dx;
    const double perf2 = f.Perf(x2);
    if (perf2 / perf > q.max_perf_inc) {
      lr *= q.lr_dec;
      dx = -lr * g;
    } else {
      if (perf2 < perf) lr *= q.lr_inc;
      x = x2;
      perf = perf2;
      g = f.Gradient(x);
    }
    tr.Add(x, perf);
  }
  return tr;
}

// ---------------------------------------------------------------------------------------------
// trainrp (Riedmiller & Braun 1993, as MATLAB): at epoch 0 the "previous" gradient is the
// current one, so every step size is already multiplied by delt_inc before the first step;
// a sign flip shrinks the step and the weight still moves (no backtracking, no zeroing).
struct RpParams {
  double delt_inc = 1.2, delt_dec = 0.5, delta0 = 0.07, deltamax = 50.0;
};

inline Trajectory TrainRp(const TinyProblem& f, Vec x, int epochs, const RpParams& q = {}) {
  Trajectory tr;
  tr.Add(x, f.Perf(x));
  Vec step = Vec::Constant(x.size(), q.delta0);
  Vec g = f.Gradient(x);
  Vec g_old = g;
  for (int e = 0; e < epochs; ++e) {
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double gg = g[i] * g_old[i];
      if (gg > 0) step[i] *= q.delt_inc;
      if (gg < 0) step[i] *= q.delt_dec;
      step[i] = std::min(step[i], q.deltamax);
      const double sign = g[i] > 0 ? 1.0 : (g[i] < 0 ? -1.0 : 0.0);
      x[i] -= step[i] * sign;
    }
    g_old = g;
    g = f.Gradient(x);
    tr.Add(x, f.Perf(x));
  }
  return tr;
}

// ---------------------------------------------------------------------------------------------
// trainscg: Moller (1993) steps 2-8 as training-reference §2d, with MATLAB's epoch counter: the
// restart test rem(epoch, N) == 0 uses the 0-based loop counter of the epoch in which the
// successful step was made (so the direction after the very first successful step is steepest
// descent), failed epochs count, and the lambda increase of step 8 is skipped when |p|^2 == 0
// (it divides by the norm of the direction in force after step 7).
inline Trajectory TrainScg(const TinyProblem& f, Vec x, int epochs, double sigma = 5.0e-5,
                           double lambda = 5.0e-7) {
  Trajectory tr;
  double perf = f.Perf(x);
  tr.Add(x, perf);
  const auto n = x.size();
  Vec g = f.Gradient(x);
  Vec d = -g;
  double nrmsqr = d.squaredNorm();
  bool success = true;
  double lambdab = 0.0, lambdak = lambda, deltak = 0.0;
  for (int e = 0; e < epochs; ++e) {
    if (success) {
      const double sigmak = sigma / std::sqrt(nrmsqr);
      const Vec s = (f.Gradient(x + sigmak * d) - g) / sigmak;
      deltak = d.dot(s);
    }
    deltak += (lambdak - lambdab) * nrmsqr;
    if (deltak <= 0) {
      lambdab = 2.0 * (lambdak - deltak / nrmsqr);
      deltak = -deltak + lambdak * nrmsqr;
      lambdak = lambdab;
    }
    const double muk = -d.dot(g);
    const double alphak = muk / deltak;
    const Vec x_trial = x + alphak * d;
    const double perf_trial = f.Perf(x_trial);
    const double difk = 2.0 * deltak * (perf - perf_trial) / (muk * muk);
    if (difk >= 0) {
      const Vec g_old = g;
      x = x_trial;
      perf = perf_trial;
      g = f.Gradient(x);
      lambdab = 0.0;
      success = true;
      if (e % n == 0) {
        d = -g;
      } else {
        const double betak = (g.dot(g) - g.dot(g_old)) / muk;
        d = -g + betak * d;
      }
      nrmsqr = d.squaredNorm();
      if (difk >= 0.75) lambdak *= 0.25;
    } else {
      lambdab = lambdak;
      success = false;
    }
    if (difk < 0.25 && nrmsqr != 0) lambdak += deltak * (1.0 - difk) / nrmsqr;
    tr.Add(x, perf);
  }
  return tr;
}

// ---------------------------------------------------------------------------------------------
// Line searches. Each returns the step a and updates g (gradient at the new point), perf, and
// the carried delta and tol, as MATLAB's search functions do. Problem: anything with
// double Perf(const Vec&) and Vec Gradient(const Vec&) (TinyProblem, or a 1-D test function).
struct LineParams {  // training-reference §2b
  double scale_tol = 20, alpha = 0.001, beta = 0.1, delta = 0.01, gama = 0.1, low_lim = 0.1,
         up_lim = 0.5, maxstep = 100, minstep = 1.0e-6, bmax = 26;
};
enum class Search { kCha, kCha2002, kBac, kGol, kBre };

// srchcha (Charalambous 1992, IEE Proc. G 139(3)): first trial b = max(delta, |2 ch_perf /
// dperf|); while the slope at b is negative the step is scaled by 3 (up when perf fell, down
// when it rose; R2012b: only while delta > minstep); else a cubic interpolation kept in
// [gama, 1 - gama] of the interval. Carries delta = max(a, param delta) and tol = delta /
// scale_tol (R2012b: always; NNT 4, 2002: only when smaller). R2012b also stops after 100
// section steps or when perf(a) == perf(b); NNT 4 takes -2 ch_perf / dperf without abs().
template <class Problem>
inline double SrchCha(const Problem& f, const Vec& x, const Vec& d, Vec* g, double* perf,
                      double dperf, double* delta, double* tol, double ch_perf,
                      const LineParams& q, bool r2012b) {
  const double scale = 3.0, gama1 = 1.0 - q.gama;
  double a = 0, perfa = *perf, dperfa = dperf;
  Vec ga = *g;
  const double delta_star = r2012b ? std::abs(-2.0 * ch_perf / dperf) : -2.0 * ch_perf / dperf;
  *delta = std::max(*delta, delta_star);
  double b = *delta;
  Vec gb = f.Gradient(x + b * d);
  double perfb = f.Perf(x + b * d);
  double dperfb = gb.dot(d);
  double amin, minperf, dperfmin;
  Vec gmin;
  const auto pick = [&] {
    if (perfa < perfb) {
      amin = a; minperf = perfa; dperfmin = dperfa; gmin = ga;
    } else {
      amin = b; minperf = perfb; dperfmin = dperfb; gmin = gb;
    }
  };
  pick();
  double bma = b - a;
  int cnt2 = 0;
  const auto not_done = [&] {
    return minperf > *perf + q.alpha * amin * dperf ||
           std::abs(dperfmin) > std::abs(q.beta * dperf);
  };
  while (bma > *tol && (!r2012b || (perfb != perfa && cnt2 < 100)) && not_done()) {
    if (dperfb < 0 && (!r2012b || *delta > q.minstep)) {
      *delta = perfb > perfa ? *delta / scale : scale * *delta;
    } else {
      const double ww = 3.0 * (perfa - perfb) / (b - a) + dperfa + dperfb;
      const double v = std::sqrt(ww * ww - dperfa * dperfb);
      const double denom = dperfb - dperfa + 2.0 * v;
      if (r2012b && denom == 0) {
        *delta = std::max(q.gama * bma, gama1 * bma);
      } else {
        const double star = (b - a) * (1.0 - (dperfb + v - ww) / denom);
        *delta = std::max(q.gama * bma, std::min(star, gama1 * bma));
      }
    }
    const double bt = a + *delta;
    const Vec gt = f.Gradient(x + bt * d);
    const double perft = f.Perf(x + bt * d);
    const double dperft = gt.dot(d);
    ++cnt2;
    if (bt > b) {
      a = b; perfa = perfb; dperfa = dperfb; ga = gb;
      b = bt; perfb = perft; dperfb = dperft; gb = gt;
    } else if (dperft > 0 || perft > perfa) {
      b = bt; perfb = perft; dperfb = dperft; gb = gt;
    } else {
      a = bt; perfa = perft; dperfa = dperft; ga = gt;
    }
    bma = b - a;
    pick();
  }
  *perf = minperf;
  *g = gmin;
  *delta = std::max(amin, q.delta);
  if (r2012b || *tol > *delta / q.scale_tol) *tol = *delta / q.scale_tol;
  return amin;
}

// srchgol (golden section, Scales 1985 p. 33), R2012b form: first trial b = max(delta,
// |2 ch_perf / dperf|); a probe at -tol d moves the origin there (and b to 2 delta) when it is
// lower; interval location by doubling up to bmax; golden-section reduction (tau = 0.618) while
// the interval exceeds tol and sufficient decrease is not met. As in MATLAB, the step returned is
// relative to the (possibly moved) origin while the trainer applies it from the original one.
template <class Problem>
inline double SrchGol(const Problem& f, const Vec& x_in, const Vec& d, Vec* g, double* perf,
                      double dperf, double* delta, double* tol, double ch_perf,
                      const LineParams& q) {
  const double tau1 = 1.0 - 0.618, scale = 2.0;
  Vec x = x_in;
  const auto pf = [&](double s) { return f.Perf(x + s * d); };
  *delta = std::max(*delta, std::abs(-2.0 * ch_perf / dperf));
  double a = 0, a_old = 0, b = *delta, perfa = *perf, perfa_old = perfa;
  const double perf_back = f.Perf(x - *tol * d);
  if (perf_back < perfa) {
    perfa = perf_back;
    x = x - *tol * d;
    b = *delta * 2;
  }
  double perfb = pf(b);
  while (!(perfa <= perfb || b >= q.bmax)) {
    a_old = a; perfa_old = perfa; perfa = perfb; a = b; b = scale * b; perfb = pf(b);
  }
  double c, perfc;
  if (a == a_old) {
    c = a + tau1 * (b - a);
    perfc = pf(c);
  } else {
    c = a; perfc = perfa; a = a_old; perfa = perfa_old;
  }
  double dd = b - tau1 * (b - a);
  double perfd = pf(dd);
  double minperf = std::min({perfa, perfb, perfc, perfd});
  double amin = perfb <= minperf ? b : perfc <= minperf ? c : perfd <= minperf ? dd : a;
  while (b - a > *tol && minperf >= *perf + q.alpha * amin * dperf) {
    if ((perfc < perfd && perfb >= std::min({perfa, perfc, perfd})) ||
        perfa < std::min({perfb, perfc, perfd})) {
      b = dd; dd = c; perfb = perfd; c = a + tau1 * (b - a);
      if (c == a) b = c = dd = a;  // round-off guard
      perfd = perfc; perfc = pf(c);
      if (perfc < minperf) { minperf = perfc; amin = c; }
    } else {
      a = c; c = dd; perfa = perfc; dd = b - tau1 * (b - a);
      if (dd == b) b = c = dd = a;  // round-off guard
      perfc = perfd; perfd = pf(dd);
      if (perfd < minperf) { minperf = perfd; amin = dd; }
    }
  }
  *perf = f.Perf(x + amin * d);
  *g = f.Gradient(x + amin * d);
  *delta = std::max(amin, q.delta);
  *tol = *delta / q.scale_tol;
  return amin;
}

// srchbre (Brent: golden section + quadratic interpolation, Scales 1985 p. 46), R2012b form:
// first trial b = max(delta, |2 ch_perf / dperf|), interval location by doubling up to bmax, an
// interior point found by golden sections of [a, b] while it is not below perf(b), then Brent's
// reduction keeping perf(a) at or above the new points (else b moves in and a new golden point
// is taken); stops on a zero quadratic denominator.
template <class Problem>
inline double SrchBre(const Problem& f, const Vec& x, const Vec& d, Vec* g, double* perf,
                      double dperf, double* delta, double* tol, double ch_perf,
                      const LineParams& q) {
  const double tau1 = 1.0 - 0.618, scale = 2.0;
  const auto pf = [&](double s) { return f.Perf(x + s * d); };
  *delta = std::max(*delta, std::abs(-2.0 * ch_perf / dperf));
  double a = 0, a_old = 0, b = *delta, perfa = *perf, perfa_old = perfa;
  double perfb = pf(b);
  while (perfa > perfb && b < q.bmax) {
    a_old = a; perfa_old = perfa; perfa = perfb; a = b; b = scale * b; perfb = pf(b);
  }
  double v = a, w = a, xx = a, perfv = perfa, perfw = perfa, perfx = perfa;
  if (!std::isnan(perfb)) {
    if (a == a_old) {
      perfv = perfb;
      v = b;
      while (perfv >= perfb && v == b && (b - a) > *tol) {
        v = a + tau1 * (b - a);
        w = xx = v;
        perfv = pf(v);
        perfw = perfx = perfv;
        if (perfv >= perfb && perfa <= perfv) {
          b = v;
          perfb = perfv;
        }
      }
    } else {
      v = w = xx = a;
      perfv = perfw = perfx = perfa;
      a = a_old;
      perfa = perfa_old;
    }
    double max_int = w, min_int = w;
    const auto golden_interior = [&] {
      v = a + tau1 * (b - a);
      w = xx = v;
      perfv = pf(v);
      perfw = perfx = perfv;
    };
    while (b - a > *tol && perfx >= *perf + q.alpha * xx * dperf) {
      double u = 0;
      bool gold = true;
      if (w != xx && w != v && xx != v && (max_int - min_int) > 0.02 * (b - a)) {
        double z[3] = {v, w, xx}, pp[3] = {perfv, perfw, perfx};
        for (int i = 0; i < 3; ++i)  // stable sort by abscissa, carrying the values
          for (int j = 2; j > i; --j)
            if (z[j] < z[j - 1]) { std::swap(z[j], z[j - 1]); std::swap(pp[j], pp[j - 1]); }
        const double num = (z[2] * z[2] - z[1] * z[1]) * pp[0] +
                           (z[1] * z[1] - z[0] * z[0]) * pp[2] +
                           (z[0] * z[0] - z[2] * z[2]) * pp[1];
        const double den = (z[2] - z[1]) * pp[0] + (z[1] - z[0]) * pp[2] + (z[0] - z[2]) * pp[1];
        if (den == 0) break;
        const double star = 0.5 * num / den;
        if (star < b && a < star) { u = star; gold = false; }
      }
      if (gold) u = xx >= (a + b) / 2 ? xx - tau1 * (xx - a) : xx + tau1 * (b - xx);
      const double perfu = pf(u);
      if (perfu <= perfx) {
        if (u < xx) {
          b = xx; perfb = perfx;
        } else if (perfa >= perfu) {
          a = xx; perfa = perfx;
        } else {
          b = xx; perfb = perfx;
          golden_interior();
        }
        v = w; perfv = perfw; w = xx; perfw = perfx; xx = u; perfx = perfu;
      } else {
        if (u < xx) {
          if (perfa >= perfu) {
            a = u; perfa = perfu;
          } else {
            b = u; perfb = perfu;
            golden_interior();
          }
        } else {
          b = u; perfb = perfu;
        }
        if (perfu <= perfw || w == xx) {
          v = w; perfv = perfw; w = u; perfw = perfu;
        } else if (perfu <= perfv || v == xx || v == w) {
          v = u; perfv = perfu;
        }
      }
      min_int = std::min({w, xx, v});
      max_int = std::max({w, xx, v});
    }
  }
  // The lowest of the five points, the first on ties in the order a b v w x (stable sort).
  const double pts[5] = {a, b, v, w, xx}, vals[5] = {perfa, perfb, perfv, perfw, perfx};
  int best = 0;
  for (int i = 1; i < 5; ++i)
    if (vals[i] < vals[best]) best = i;
  const double amin = pts[best];
  *perf = f.Perf(x + amin * d);
  *g = f.Gradient(x + amin * d);
  *delta = std::max(amin, q.delta);
  *tol = *delta / q.scale_tol;
  return amin;
}

// srchbac (Dennis & Schnabel 1983, A6.3.1mod): first trial lambda = max(1, |2 ch_perf / dperf|);
// backtracking by a quadratic, then cubic, fit limited to [low_lim, up_lim] of the step; when
// the alpha condition holds but the beta (curvature) condition does not, the step is doubled
// (first pass only, up to maxstep / |d|) and the bracket refined. A rejected search returns 0.
template <class Problem>
inline double SrchBac(const Problem& f, const Vec& x, const Vec& d, Vec* g, double* perf,
                      double dperfa, double* delta, double* tol, double ch_perf,
                      const LineParams& q) {
  const double perfa = *perf;
  const double norm_d = d.norm();
  const double minlambda = std::min(q.minstep / norm_d, q.minstep / std::abs(dperfa));
  const double maxlambda = q.maxstep / norm_d;
  bool start = true;
  double lambda = std::max(1.0, std::abs(-2.0 * ch_perf / dperfa));
  double perfb = f.Perf(x + lambda * d);
  Vec gb;
  bool have_g = false;
  double dperfb = 0, lambda_old = 0, perfb_old = 0;
  const auto alpha_ok = [&](double pb, double lam) {
    return pb <= perfa + q.alpha * lam * dperfa || (pb < perfa && perfa < -q.alpha * lam * dperfa);
  };
  const auto grad_at = [&](double lam) {
    gb = f.Gradient(x + lam * d);
    dperfb = gb.dot(d);
    have_g = true;
  };
  int retcode = 4;
  // MATLAB loops until retcode <= 3; the pass cap only keeps a pathological case (lambda == 1
  // with no expansion possible, which MATLAB would never leave) from hanging a test.
  for (int pass = 0; retcode > 3 && pass < 10000; ++pass) {
    if (std::isnan(perfb)) return 0.0;
    if (alpha_ok(perfb, lambda)) {
      if (!have_g) grad_at(lambda);
      if (dperfb < q.beta * dperfa) {
        if (start && norm_d < q.maxstep) {
          while (alpha_ok(perfb, lambda) && dperfb < q.beta * dperfa && lambda < maxlambda) {
            lambda_old = lambda;
            perfb_old = perfb;
            lambda = std::min(2.0 * lambda, maxlambda);
            perfb = f.Perf(x + lambda * d);
            have_g = false;
            if (alpha_ok(perfb, lambda)) grad_at(lambda);
          }
        }
        if (lambda < 1 || (lambda > 1 && perfb > perfa + q.alpha * lambda * dperfa)) {
          double lambda_lo = std::min(lambda, lambda_old);
          double lambda_diff = std::abs(lambda_old - lambda);
          double perf_lo, perf_hi;
          if (lambda < lambda_old) {
            perf_lo = perfb; perf_hi = perfb_old;
          } else {
            perf_lo = perfb_old; perf_hi = perfb;
          }
          while (dperfb < q.beta * dperfa && lambda_diff > minlambda) {
            double incr = -dperfb * lambda_diff * lambda_diff /
                          (2.0 * (perf_hi - (perf_lo + dperfb * lambda_diff)));
            if (incr < 0.2 * lambda_diff) incr = 0.2 * lambda_diff;
            lambda = lambda_lo + incr;
            perfb = f.Perf(x + lambda * d);
            have_g = false;
            if (perfb > perfa + q.alpha * lambda * dperfa &&
                (perfb >= perfa || perfa >= -q.alpha * lambda * dperfa)) {
              lambda_diff = incr;
              perf_hi = perfb;
            } else {
              grad_at(lambda);
              if (dperfb < q.beta * dperfa) {
                lambda_lo = lambda;
                lambda_diff -= incr;
                perf_lo = perfb;
              }
            }
          }
          retcode = 0;
          if (dperfb < q.beta * dperfa || perf_lo < perfb) {
            lambda = lambda_lo;
            perfb = f.Perf(x + lambda * d);
            have_g = false;
            retcode = 3;
          }
        } else if (lambda > 1 && perfb <= perfa + q.alpha * lambda * dperfa) {
          retcode = 0;
        }
        if (lambda * norm_d > 0.99 * q.maxstep) retcode = 2;
      } else {
        retcode = 0;
        if (lambda * norm_d > 0.99 * q.maxstep) retcode = 2;
      }
    } else if (lambda < minlambda) {
      retcode = 1;
    } else {
      double lambda_temp;
      if (start) {
        lambda_temp = -dperfa / (2.0 * (perfb - perfa - dperfa));
      } else {
        const double l = lambda, lo = lambda_old;
        const double v1 = perfb - perfa - dperfa * l, v2 = perfb_old - perfa - lo * dperfa;
        const double c1 = (v1 / (l * l) - v2 / (lo * lo)) / (l - lo);
        const double c2 = (-lo * v1 / (l * l) + l * v2 / (lo * lo)) / (l - lo);
        lambda_temp = c1 == 0 ? -dperfa / (2.0 * c2)
                              : (-c2 + std::sqrt(c2 * c2 - 3.0 * c1 * dperfa)) / (3.0 * c1);
      }
      if (lambda_temp > q.up_lim * lambda) lambda_temp = q.up_lim * lambda;
      lambda_old = lambda;
      perfb_old = perfb;
      lambda = lambda_temp < q.low_lim * lambda ? q.low_lim * lambda : lambda_temp;
      perfb = f.Perf(x + lambda * d);
      have_g = false;
      if (std::isnan(lambda)) return 0.0;
    }
    start = false;
  }
  double a = 0;
  if (perfb <= perfa) {
    if (!have_g) grad_at(lambda);
    *g = gb;
    *perf = perfb;
    a = lambda;
  }
  *delta = std::max(a, q.delta);
  *tol = *delta / q.scale_tol;
  return a;
}

template <class Problem>
inline double RunSearch(Search s, const Problem& f, const Vec& x, const Vec& d, Vec* g,
                        double* perf, double dperf, double* delta, double* tol, double ch_perf,
                        const LineParams& q) {
  switch (s) {
    case Search::kCha: return SrchCha(f, x, d, g, perf, dperf, delta, tol, ch_perf, q, true);
    case Search::kCha2002: return SrchCha(f, x, d, g, perf, dperf, delta, tol, ch_perf, q, false);
    case Search::kBac: return SrchBac(f, x, d, g, perf, dperf, delta, tol, ch_perf, q);
    case Search::kGol: return SrchGol(f, x, d, g, perf, dperf, delta, tol, ch_perf, q);
    case Search::kBre: return SrchBre(f, x, d, g, perf, dperf, delta, tol, ch_perf, q);
  }
  return 0.0;
}

// The search a trainer below calls: RunSearch unless a test substitutes another implementation
// with the same inputs and outputs (x, d, g, perf, dperf, delta, tol, ch_perf -> a), to check
// that a line search dropped into these trainers gives their trajectories.
using SearchFunction = std::function<double(Search, const Vec& x, const Vec& d, Vec* g,
                                            double* perf, double dperf, double* delta,
                                            double* tol, double ch_perf)>;

// ---------------------------------------------------------------------------------------------
// traincgf / traincgp / traincgb (Scales 1985 p. 78; Powell 1977; training-reference §2c). The
// direction is normalised to unit length before the search (the unnormalised one is kept for
// the next update); restart every N epochs (rem(epoch, N) == 0, 0-based) and whenever
// g.d >= -0.001 |g| (not a sufficient descent direction). Epoch 0 passes ch_perf = perf, so
// srchcha's first trial is max(delta, 2 perf / |g|).
enum class CgUpdate { kFletcherReeves, kPolakRibiere, kPowellBeale };

inline Trajectory TrainCg(const TinyProblem& f, Vec x, int epochs, CgUpdate update, Search search,
                          const LineParams& q = {}, const SearchFunction& searcher = nullptr) {
  Trajectory tr;
  const auto n = x.size();
  double perf = f.Perf(x);
  tr.Add(x, perf);
  double delta = q.delta, tol = q.delta / q.scale_tol;
  Vec g = f.Gradient(x), g_old, d, d_old, dg_t, d_t;
  double norm_sqr = 0, perf_old = 0, ch_perf = 0, d_gt = 1;
  int t = 1;
  for (int e = 0; e < epochs; ++e) {
    const double gradient = g.norm();
    if (e == 0) {
      perf_old = perf;
      ch_perf = perf;
      norm_sqr = g.squaredNorm();
      d_old = -g;
      g_old = g;
      dg_t = Vec::Zero(n);
      d_t = dg_t;
      d_gt = 1;
      t = 1;
      d = gradient == 0 ? Vec(-g) : Vec(-g / gradient);
    } else {
      const double normnew_sqr = g.squaredNorm();
      ch_perf = perf - perf_old;
      if (update == CgUpdate::kPowellBeale) {
        if (std::abs(g_old.dot(g)) >= 0.2 * normnew_sqr || (e - t) >= n) {
          t = e - 1;
          dg_t = g - g_old;
          d_t = d_old;
          d_gt = d_t.dot(dg_t);
        }
        const double z2 = (e == t + 1 || d_gt == 0) ? 0.0 : g.dot(dg_t) / d_gt;
        const Vec dg = g - g_old;
        const double denom = d_old.dot(dg);
        const double z1 = denom == 0 ? 0.0 : g.dot(dg) / denom;
        d = -g + z1 * d_old + z2 * d_t;
      } else {
        double z = 0;
        if (e % n != 0 && norm_sqr != 0) {
          z = update == CgUpdate::kFletcherReeves ? normnew_sqr / norm_sqr
                                                  : (g - g_old).dot(g) / norm_sqr;
        }
        d = -g + z * d_old;
      }
      g_old = g;
      d_old = d;
      norm_sqr = normnew_sqr;
      perf_old = perf;
      const double norm_d = d.norm();
      if (norm_d != 0) d /= norm_d;
      if (g.dot(d) >= -0.001 * gradient) {
        d = gradient == 0 ? Vec(-g) : Vec(-g / gradient);
        d_old = -g;
        if (update == CgUpdate::kPowellBeale) {
          t = e;
          dg_t = Vec::Zero(n);
          d_t = dg_t;
          d_gt = 1;
        }
      }
    }
    const double dperf = g.dot(d);
    const double a =
        searcher ? searcher(search, x, d, &g, &perf, dperf, &delta, &tol, ch_perf)
                 : RunSearch(search, f, x, d, &g, &perf, dperf, &delta, &tol, ch_perf, q);
    x += a * d;
    tr.Add(x, perf);
  }
  return tr;
}

// trainbfg (Gill, Murray & Wright 1981 p. 119), current form: the Hessian approximation H (not
// its inverse), H += g_old g_old^T / (g_old^T d_old) + y y^T / (y^T s) (each term only when its
// denominator is non-zero; H kept when the result has a NaN or is rank deficient), d = -H \ g,
// reset to I and -g when g.d > 0. The search gets the carried delta (srchbac ignores it), and a
// step a <= tol (the tol the search returns) restarts from I, -g and ch_perf = perf, as the very
// first epoch does. (NNT 4 reset delta to 1 before every search and had no guards.)
inline int MatlabRank(const Mat& h) {  // rank() with MATLAB's default tolerance
  Eigen::JacobiSVD<Mat> svd(h);
  const Vec sv = svd.singularValues();
  const double eps = std::nextafter(sv[0], std::numeric_limits<double>::infinity()) - sv[0];
  const double tol = static_cast<double>(std::max(h.rows(), h.cols())) * eps;
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > tol ? 1 : 0;
  return rank;
}

inline Trajectory TrainBfg(const TinyProblem& f, Vec x, int epochs, Search search,
                           const LineParams& q = {}, const SearchFunction& searcher = nullptr) {
  Trajectory tr;
  const auto n = x.size();
  double perf = f.Perf(x);
  tr.Add(x, perf);
  double delta = q.delta, tol = q.delta / q.scale_tol, perf_old = perf, ch_perf = perf, a = 0;
  Vec g = f.Gradient(x), g_old = g, d = -g, step = Vec::Zero(n);
  Mat h = Mat::Identity(n, n);
  for (int e = 0; e < epochs; ++e) {
    if (a <= tol) {  // first epoch, and after a (near) zero step
      perf_old = perf;
      ch_perf = perf;
      g_old = g;
      h = Mat::Identity(n, n);
      d = -g;
    } else {
      const Vec dg = g - g_old;
      ch_perf = perf - perf_old;
      perf_old = perf;
      const Mat h_before = h;
      const double den1 = g_old.dot(d), den2 = dg.dot(step);
      if (den1 != 0) h += g_old * g_old.transpose() / den1;
      if (den2 != 0) h += dg * dg.transpose() / den2;
      if (h.hasNaN() || MatlabRank(h) != n) h = h_before;
      d = -h.partialPivLu().solve(g);
      if (g.dot(d) > 0) {
        h = Mat::Identity(n, n);
        d = -g;
      }
      g_old = g;
    }
    a = searcher ? searcher(search, x, d, &g, &perf, g.dot(d), &delta, &tol, ch_perf)
                 : RunSearch(search, f, x, d, &g, &perf, g.dot(d), &delta, &tol, ch_perf, q);
    step = a * d;
    x += step;
    tr.Add(x, perf);
  }
  return tr;
}

// trainoss (Battiti 1992): d = -g + A s + B y with B = s.g / s.y, A = -(1 + y.y / s.y) B +
// y.g / s.y; restart when rem(epoch, N) == 0 or s.y == 0 or g.d > 0.
inline Trajectory TrainOss(const TinyProblem& f, Vec x, int epochs, Search search,
                           const LineParams& q = {}, const SearchFunction& searcher = nullptr) {
  Trajectory tr;
  const auto n = x.size();
  double perf = f.Perf(x);
  tr.Add(x, perf);
  double delta = q.delta, tol = q.delta / q.scale_tol, perf_old = perf, ch_perf = perf;
  Vec g = f.Gradient(x), g_old = g, d = -g, step;
  for (int e = 0; e < epochs; ++e) {
    if (e > 0) {
      const Vec dg = g - g_old;
      g_old = g;
      ch_perf = perf - perf_old;
      perf_old = perf;
      const double den = step.dot(dg), num = step.dot(g);
      if (e % n == 0 || den == 0) {
        d = -g;
      } else {
        const double bc = num / den;
        const double ac = -(1.0 + dg.dot(dg) / den) * bc + dg.dot(g) / den;
        d = -g + ac * step + bc * dg;
      }
      if (g.dot(d) > 0) d = -g;
    }
    const double a =
        searcher ? searcher(search, x, d, &g, &perf, g.dot(d), &delta, &tol, ch_perf)
                 : RunSearch(search, f, x, d, &g, &perf, g.dot(d), &delta, &tol, ch_perf, q);
    step = a * d;
    x += step;
    tr.Add(x, perf);
  }
  return tr;
}

// ---------------------------------------------------------------------------------------------
// trainlm (Hagan & Menhaj 1994): dX = -(jj + mu I) \ je, mu *= mu_inc until perf falls, then
// mu *= mu_dec (floor 1e-20). mean_normalised = true is the R2012b+ form, jj = J^T J / m and
// je = J^T e / m for mse (issue 13; m error elements); false the 2008 form with the plain sums.
struct LmParams {
  double mu = 0.001, mu_dec = 0.1, mu_inc = 10, mu_max = 1e10;
};

inline Trajectory TrainLm(const TinyProblem& f, Vec x, int epochs, bool mean_normalised,
                          const LmParams& q = {}, std::vector<double>* mus = nullptr) {
  Trajectory tr;
  double perf = f.Perf(x);
  tr.Add(x, perf);
  const auto n = x.size();
  const double scale = mean_normalised ? 1.0 / f.num_errors() : 1.0;
  double mu = q.mu;
  for (int e = 0; e < epochs; ++e) {
    Vec r;
    Mat jac;
    f.Jacobian(x, &r, &jac);
    const Mat jj = scale * jac.transpose() * jac;
    const Vec je = scale * jac.transpose() * r;
    while (mu <= q.mu_max) {
      const Vec x2 = x - (jj + mu * Mat::Identity(n, n)).llt().solve(je);
      const double perf2 = f.Perf(x2);
      if (perf2 < perf) {
        x = x2;
        perf = perf2;
        mu = std::max(mu * q.mu_dec, 1e-20);
        break;
      }
      mu *= q.mu_inc;
    }
    if (mus) mus->push_back(mu);
    tr.Add(x, perf);
  }
  return tr;
}

// trainlm's epoch count when mu passes mu_max (R2012b): each epoch starts with the stop test
// mu >= mu_max; inside the epoch mu is raised until the cost falls or mu > mu_max, and an epoch
// left by mu > mu_max still counts (its weights unchanged), the stop coming at the next test.
// Returns the number of epochs MATLAB reports.
inline int TrainLmEpochsToMuMax(const TinyProblem& f, Vec x, int max_epochs, bool mean_normalised,
                                const LmParams& q) {
  double perf = f.Perf(x);
  const auto n = x.size();
  const double scale = mean_normalised ? 1.0 / f.num_errors() : 1.0;
  double mu = q.mu;
  for (int e = 0; e < max_epochs; ++e) {
    if (mu >= q.mu_max) return e;
    Vec r;
    Mat jac;
    f.Jacobian(x, &r, &jac);
    const Mat jj = scale * jac.transpose() * jac;
    const Vec je = scale * jac.transpose() * r;
    while (mu <= q.mu_max) {
      const Vec x2 = x - (jj + mu * Mat::Identity(n, n)).llt().solve(je);
      const double perf2 = f.Perf(x2);
      if (perf2 < perf) {
        x = x2;
        perf = perf2;
        mu = std::max(mu * q.mu_dec, 1e-20);
        break;
      }
      mu *= q.mu_inc;
    }
  }
  return max_epochs;
}

// trainbr (MacKay 1992 in the Gauss-Newton form of Foresee & Hagan 1997): LM on
// F = beta E_D + alpha E_W (E_D = sum of squared errors, E_W = sum of squared weights), from
// gamma = N_w, beta = (m - gamma) / (2 E_D) (1 if not positive), alpha = gamma / (2 E_W); after
// each epoch whose mu stayed <= mu_max, gamma = N_w - alpha tr((beta J^T J + alpha I)^-1) and
// alpha, beta re-estimated at the new point. R2012b (jacobian_at_new_point = true) takes J^T J at
// the new point (it re-evaluates the Jacobian after the step, before gamma); NNT 4 (2002) and
// the 2008 trainbr use the J^T J of the epoch's start. (R2012b's mse-scaled beta and jj give the
// same F and step as these sums.) Reports E_D / m (mse) as the performance. Each epoch starts
// with the stop test mu >= mu_max, so an epoch left by mu > mu_max still counts (weights and
// hyperparameters unchanged) and the trajectory ends at the next epoch's test.
inline Trajectory TrainBr(const TinyProblem& f, Vec x, int epochs, bool jacobian_at_new_point,
                          const LmParams& q = {0.005}) {
  Trajectory tr;
  const auto n = x.size();
  const double m = f.num_errors();
  Vec r;
  Mat jac;
  f.Jacobian(x, &r, &jac);
  double sse = r.squaredNorm(), ssx = x.squaredNorm();
  double gamma = static_cast<double>(n);
  double beta = sse == 0 ? 1.0 : (m - gamma) / (2.0 * sse);
  if (beta <= 0) beta = 1.0;
  double alpha = gamma / (2.0 * ssx);
  double perf = beta * sse + alpha * ssx;
  tr.Add(x, sse / m);
  double mu = q.mu;
  const Mat eye = Mat::Identity(n, n);
  for (int e = 0; e < epochs; ++e) {
    if (mu >= q.mu_max) break;  // 'Maximum MU reached.' at the epoch's start
    f.Jacobian(x, &r, &jac);
    const Mat jj = jac.transpose() * jac;
    const Vec je = jac.transpose() * r;
    while (mu <= q.mu_max) {
      const Vec x2 = x - (beta * jj + (mu + alpha) * eye).llt().solve(beta * je + alpha * x);
      Vec r2;
      f.Jacobian(x2, &r2, nullptr);
      const double sse2 = r2.squaredNorm(), ssx2 = x2.squaredNorm();
      const double perf2 = beta * sse2 + alpha * ssx2;
      if (perf2 < perf) {
        x = x2;
        sse = sse2;
        ssx = ssx2;
        perf = perf2;
        mu = std::max(mu * q.mu_dec, 1e-20);
        break;
      }
      mu *= q.mu_inc;
    }
    if (mu <= q.mu_max) {
      Mat jj_gamma = jj;
      if (jacobian_at_new_point) {
        f.Jacobian(x, &r, &jac);
        jj_gamma = jac.transpose() * jac;
      }
      gamma = static_cast<double>(n) - alpha * (beta * jj_gamma + alpha * eye).inverse().trace();
      alpha = ssx == 0 ? 1.0 : gamma / (2.0 * ssx);
      beta = sse == 0 ? 1.0 : (m - gamma) / (2.0 * sse);
      perf = beta * sse + alpha * ssx;
    }
    tr.Add(x, sse / m);
  }
  return tr;
}

}  // namespace propsense::train::parity
