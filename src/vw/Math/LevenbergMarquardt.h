// Nonlinear least squares by Levenberg-Marquardt: the x minimizing ||f(x) - observation||^2
// for a model function f: R^n -> R^m (m >= 1; m < n is allowed, the solver then finds one
// of the minimizers).
//
//   struct Exponential {  // y = a * exp(b * t) sampled at the times t
//     std::vector<double> t;
//     Vector<double> operator()(Vector<double> const& p) const;       // the m model values
//     Matrix<double> jacobian(Vector<double> const& p) const;         // optional, m x n
//   };
//   auto fit = levenberg_marquardt(Exponential{t}, Vector<double>{...start...}, y);
//   if (fit.status == LMStatus::Converged) use(fit.x, fit.cost);
//
// The functor's jacobian(x) is used when it has one (d f_i / d x_j at row i, column j);
// otherwise the Jacobian is taken by forward differences with the step
// sqrt(machine epsilon) * max(|x_j|, 1) (diff_step in the options overrides the factor).
//
// Each iteration solves the damped normal equations (J^T J + lambda D) dx = J^T r, with
// r = observation - f(x) and D the diagonal of J^T J (Marquardt's scaling, floored so that
// rank-deficient problems stay solvable), and adapts lambda by the ratio of the actual to the
// predicted decrease of the cost (Nielsen's rule). It stops when
//   - the gradient is small:   max_j |(J^T r)_j| <= gradient_tol,
//   - the step is small:       ||dx|| <= step_tol * (||x|| + step_tol),
//   - the cost stalls:         an accepted step lowers the cost by <= cost_tol * cost,
//   - or the cost is zero      (all Converged);
//   - after max_iterations     (MaxIterations, with the best x found);
// and reports Failed when f is not finite at the start or no step can reduce the cost
// although the gradient is not small. The result always holds the best x seen and its cost.
#ifndef VW_MATH_LEVENBERG_MARQUARDT_H
#define VW_MATH_LEVENBERG_MARQUARDT_H

#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <concepts>
#include <functional>
#include <string>

namespace vw::math {

enum class LMStatus { Converged, MaxIterations, Failed };

/// "converged", "max-iterations" or "failed".
std::string to_string(LMStatus status);

struct LMOptions {
  int max_iterations = 100;
  double gradient_tol = 1e-12;
  double step_tol = 1e-12;
  double cost_tol = 1e-15;
  /// Initial damping, relative to the largest diagonal element of J^T J.
  double initial_lambda = 1e-3;
  /// Forward-difference step factor (times max(|x_j|, 1)); <= 0 means sqrt(epsilon).
  double diff_step = 0;
};

struct LMResult {
  Vector<double> x;      ///< the best solution found
  LMStatus status = LMStatus::Failed;
  double cost = 0;       ///< ||f(x) - observation||^2 at x
  int iterations = 0;    ///< Jacobian evaluations made
};

namespace detail {

using LMValueFn = std::function<Vector<double>(Vector<double> const&)>;
using LMJacobianFn = std::function<Matrix<double>(Vector<double> const&)>;

/// The solver proper (LevenbergMarquardt.cc); `jacobian` empty means forward differences.
LMResult levenberg_marquardt_impl(LMValueFn const& value, LMJacobianFn const& jacobian,
                                  Vector<double> const& x0, Vector<double> const& observation,
                                  LMOptions const& options);

template <class F>
concept HasJacobian = requires(F const& f, Vector<double> const& x) {
  { f.jacobian(x) } -> std::convertible_to<Matrix<double>>;
};

} // namespace detail

/// Minimizes ||f(x) - observation||^2 from x0. ArgumentErr when f's output size differs
/// from the observation's or the Jacobian has the wrong shape.
template <class F, VectorLike X, VectorLike Y>
LMResult levenberg_marquardt(F const& f, X const& x0, Y const& observation,
                             LMOptions const& options = {}) {
  detail::LMValueFn value = [&f](Vector<double> const& x) { return Vector<double>(f(x)); };
  detail::LMJacobianFn jacobian;
  if constexpr (detail::HasJacobian<F>)
    jacobian = [&f](Vector<double> const& x) { return Matrix<double>(f.jacobian(x)); };
  return detail::levenberg_marquardt_impl(value, jacobian, Vector<double>(x0),
                                          Vector<double>(observation), options);
}

} // namespace vw::math

namespace vw {
using math::levenberg_marquardt;
using math::LMOptions;
using math::LMResult;
using math::LMStatus;
} // namespace vw

#endif // VW_MATH_LEVENBERG_MARQUARDT_H
