// The Levenberg-Marquardt iteration behind levenberg_marquardt() (see the header for the
// algorithm and its stopping rules).
#include <vw/Math/LevenbergMarquardt.h>

#include <vw/Core/Exception.h>
#include <vw/Math/LinearAlgebra.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vw::math {

std::string to_string(LMStatus status) {
  switch (status) {
  case LMStatus::Converged: return "converged";
  case LMStatus::MaxIterations: return "max-iterations";
  case LMStatus::Failed: return "failed";
  }
  return "unknown";
}

namespace detail {
namespace {

bool all_finite(Vector<double> const& v) {
  return std::all_of(v.begin(), v.end(), [](double e) { return std::isfinite(e); });
}

double sum_of_squares(Vector<double> const& r) {
  double s = 0;
  for (double e : r) s += e * e;
  return s;
}

// obs - f(x), or an empty vector when f(x) is not finite. ArgumentErr for a wrong size.
Vector<double> residual(LMValueFn const& value, Vector<double> const& x,
                        Vector<double> const& obs) {
  Vector<double> fx = value(x);
  if (fx.size() != obs.size())
    vw_throw(ArgumentErr() << "levenberg_marquardt: the function returned " << fx.size()
                           << " values for " << obs.size() << " observations");
  if (!all_finite(fx)) return Vector<double>();
  for (std::size_t i = 0; i < fx.size(); ++i) fx(i) = obs(i) - fx(i);
  return fx;
}

// Forward differences: column j is (f(x + h_j e_j) - f(x)) / h_j, with h_j rounded to a
// representable increment of x_j so the quotient uses the step actually taken.
Matrix<double> forward_difference_jacobian(LMValueFn const& value, Vector<double> const& x,
                                           Vector<double> const& fx, double factor) {
  Matrix<double> jac(fx.size(), x.size());
  Vector<double> xh = x;
  for (std::size_t j = 0; j < x.size(); ++j) {
    double const h0 = factor * std::max(std::abs(x(j)), 1.0);
    xh(j) = x(j) + h0;
    double const h = xh(j) - x(j);
    Vector<double> fh = value(xh);
    if (fh.size() != fx.size())
      vw_throw(ArgumentErr() << "levenberg_marquardt: the function's output size changed");
    for (std::size_t i = 0; i < fx.size(); ++i) jac(i, j) = (fh(i) - fx(i)) / h;
    xh(j) = x(j);
  }
  return jac;
}

} // namespace

LMResult levenberg_marquardt_impl(LMValueFn const& value, LMJacobianFn const& jacobian,
                                  Vector<double> const& x0, Vector<double> const& obs,
                                  LMOptions const& opt) {
  std::size_t const n = x0.size(), m = obs.size();
  if (n == 0 || m == 0)
    vw_throw(ArgumentErr() << "levenberg_marquardt: no unknowns or no observations");
  double const diff_factor =
      opt.diff_step > 0 ? opt.diff_step : std::sqrt(std::numeric_limits<double>::epsilon());

  LMResult result;
  result.x = x0;
  Vector<double> r = residual(value, x0, obs);
  if (r.size() == 0) {  // f is not finite at the start: nothing to descend from
    result.cost = std::numeric_limits<double>::infinity();
    return result;
  }
  result.cost = sum_of_squares(r);
  if (result.cost == 0) {
    result.status = LMStatus::Converged;
    return result;
  }

  Vector<double> x = x0;
  double lambda = -1, nu = 2;
  result.status = LMStatus::MaxIterations;
  while (result.iterations < opt.max_iterations) {
    ++result.iterations;
    Vector<double> fx(m);
    for (std::size_t i = 0; i < m; ++i) fx(i) = obs(i) - r(i);
    Matrix<double> jac = jacobian ? jacobian(x) : forward_difference_jacobian(value, x, fx, diff_factor);
    if (jac.rows() != m || jac.cols() != n)
      vw_throw(ArgumentErr() << "levenberg_marquardt: the Jacobian is " << jac.rows() << "x"
                             << jac.cols() << ", expected " << m << "x" << n);

    // Normal equations: A = J^T J, g = J^T r (the descent direction of the cost).
    Matrix<double> a(n, n);
    Vector<double> g(n);
    bool finite = true;
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        double const jij = jac(i, j);
        finite = finite && std::isfinite(jij);
        g(j) += jij * r(i);
        for (std::size_t k = 0; k <= j; ++k) a(j, k) += jij * jac(i, k);
      }
    if (!finite) {
      result.status = LMStatus::Failed;
      return result;
    }
    double max_diag = 0, max_grad = 0;
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t k = 0; k < j; ++k) a(k, j) = a(j, k);
      max_diag = std::max(max_diag, a(j, j));
      max_grad = std::max(max_grad, std::abs(g(j)));
    }
    if (max_grad <= opt.gradient_tol) {
      result.status = LMStatus::Converged;
      return result;
    }
    // Marquardt's scaling D = diag(A), floored: a zero column (a parameter f ignores) would
    // otherwise leave the damped matrix singular.
    Vector<double> d(n);
    double const floor = std::max(max_diag, 1.0) * 1e-12;
    for (std::size_t j = 0; j < n; ++j) d(j) = std::max(a(j, j), floor);
    if (lambda < 0) lambda = opt.initial_lambda;

    // Inner loop: raise the damping until a step lowers the cost.
    bool accepted = false;
    while (!accepted) {
      Matrix<double> damped = a;
      for (std::size_t j = 0; j < n; ++j) damped(j, j) += lambda * d(j);
      Vector<double> dx;
      try {
        dx = solve(damped, g);
      } catch (MathErr const&) {
        dx = Vector<double>();
      }
      if (dx.size() == n && all_finite(dx)) {
        if (norm_2(dx) <= opt.step_tol * (norm_2(x) + opt.step_tol)) {
          result.status = LMStatus::Converged;
          return result;
        }
        Vector<double> x_new = x + dx;
        Vector<double> r_new = residual(value, x_new, obs);
        if (r_new.size() == m) {
          double const cost_new = sum_of_squares(r_new);
          double predicted = 0;  // ||r||^2 - ||r - J dx||^2 = dx . (g + lambda D dx)
          for (std::size_t j = 0; j < n; ++j) predicted += dx(j) * (g(j) + lambda * d(j) * dx(j));
          double const actual = result.cost - cost_new;
          if (actual > 0 && predicted > 0) {
            double const rho = actual / predicted;
            lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
            nu = 2;
            bool const stalled = actual <= opt.cost_tol * result.cost;
            x = x_new;
            r = r_new;
            result.x = x;
            result.cost = cost_new;
            accepted = true;
            if (stalled || cost_new == 0) {
              result.status = LMStatus::Converged;
              return result;
            }
            continue;
          }
        }
      }
      lambda *= nu;
      nu *= 2;
      if (!(lambda < 1e32)) {  // no damping reduces the cost, yet the gradient is not small
        result.status = LMStatus::Failed;
        return result;
      }
    }
  }
  return result;
}

} // namespace detail
} // namespace vw::math
