// Tests of vw/Math/LevenbergMarquardt.h: Rosenbrock, exact and noisy curve fits with known
// answers (analytic and finite-difference Jacobians), rank-deficient problems and the
// failure statuses.
#include <vw/Math/LevenbergMarquardt.h>
#include <vw/Math/LinearAlgebra.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace vw;

namespace {

Vector<double> vec(std::vector<double> const& v) { return Vector<double>(v.size(), v.data()); }

// Rosenbrock's function as least squares: residuals 10 (x1 - x0^2) and 1 - x0; minimum 0 at
// (1, 1) at the bottom of a curved valley.
struct Rosenbrock {
  Vector<double> operator()(Vector<double> const& x) const {
    return vec({10 * (x(1) - x(0) * x(0)), 1 - x(0)});
  }
  Matrix<double> jacobian(Vector<double> const& x) const {
    Matrix<double> j(2, 2);
    j(0, 0) = -20 * x(0);
    j(0, 1) = 10;
    j(1, 0) = -1;
    return j;
  }
};

// y = a exp(b t) + c at fixed times; parameters (a, b, c).
struct ExpDecay {
  std::vector<double> t;
  Vector<double> operator()(Vector<double> const& p) const {
    Vector<double> y(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) y(i) = p(0) * std::exp(p(1) * t[i]) + p(2);
    return y;
  }
};
struct ExpDecayWithJacobian : ExpDecay {
  Matrix<double> jacobian(Vector<double> const& p) const {
    Matrix<double> j(t.size(), 3);
    for (std::size_t i = 0; i < t.size(); ++i) {
      double const e = std::exp(p(1) * t[i]);
      j(i, 0) = e;
      j(i, 1) = p(0) * t[i] * e;
      j(i, 2) = 1;
    }
    return j;
  }
};

std::vector<double> times(int n, double step) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = i * step;
  return t;
}

} // namespace

TEST(LevenbergMarquardt, RosenbrockFromTheClassicStart) {
  for (bool analytic : {true, false}) {
    SCOPED_TRACE(analytic ? "analytic Jacobian" : "forward differences");
    auto const f = Rosenbrock{};
    LMResult res = analytic
                       ? levenberg_marquardt(f, vec({-1.2, 1}), vec({0, 0}))
                       : levenberg_marquardt([&](Vector<double> const& x) { return f(x); },
                                             vec({-1.2, 1}), vec({0, 0}));
    EXPECT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
    EXPECT_NEAR(res.x(0), 1, 1e-7);
    EXPECT_NEAR(res.x(1), 1, 1e-7);
    EXPECT_LT(res.cost, 1e-14);
    EXPECT_GT(res.iterations, 1);
  }
}

TEST(LevenbergMarquardt, ExactExponentialFitRecoversTheParameters) {
  ExpDecayWithJacobian model;
  model.t = times(30, 0.1);
  Vector<double> const truth = vec({2.5, -1.3, 0.5});
  Vector<double> const y = model(truth);
  for (bool analytic : {true, false}) {
    SCOPED_TRACE(analytic ? "analytic Jacobian" : "forward differences");
    LMResult res = analytic ? levenberg_marquardt(model, vec({1, -0.5, 0}), y)
                            : levenberg_marquardt(ExpDecay{model.t}, vec({1, -0.5, 0}), y);
    ASSERT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(res.x(i), truth(i), 1e-7) << "parameter " << i;
    EXPECT_LT(res.cost, 1e-16);
  }
}

// A model linear in its parameters, with noise: the answer is the linear least-squares
// solution, computed independently by LAPACK.
TEST(LevenbergMarquardt, NoisyQuadraticFitEqualsLinearLeastSquares) {
  std::vector<double> const t = times(25, 0.2);
  Matrix<double> a(t.size(), 3);
  Vector<double> y(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    a(i, 0) = 1;
    a(i, 1) = t[i];
    a(i, 2) = t[i] * t[i];
    double const noise = 0.05 * std::sin(7.3 * double(i));  // deterministic "noise"
    y(i) = 1.0 - 0.7 * t[i] + 0.3 * t[i] * t[i] + noise;
  }
  auto model = [&](Vector<double> const& p) { return Vector<double>(a * p); };
  LMResult res = levenberg_marquardt(model, vec({0, 0, 0}), y);
  ASSERT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
  Vector<double> const expected = least_squares(a, y);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(res.x(i), expected(i), 1e-8) << "parameter " << i;
  Vector<double> resid = y - a * expected;
  EXPECT_NEAR(res.cost, dot_prod(resid, resid), 1e-12);
  EXPECT_GT(res.cost, 1e-4);  // the noise is really there
}

TEST(LevenbergMarquardt, RankDeficientProblemsConvergeWithoutCrashing) {
  // Only x0 + x1 is observable: any point on the line x0 + x1 = 3 is a solution.
  auto sum_only = [](Vector<double> const& x) { return vec({x(0) + x(1), 2 * (x(0) + x(1))}); };
  LMResult res = levenberg_marquardt(sum_only, vec({0, 0}), vec({3, 6}));
  EXPECT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
  EXPECT_NEAR(res.x(0) + res.x(1), 3, 1e-8);
  EXPECT_LT(res.cost, 1e-15);

  // x1 is ignored by the model entirely (a zero Jacobian column): it stays where it was.
  auto ignores_x1 = [](Vector<double> const& x) { return vec({x(0) - 1, 2 * x(0) + 1}); };
  res = levenberg_marquardt(ignores_x1, vec({5, 7}), vec({0, 0}));
  EXPECT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
  EXPECT_NEAR(res.x(0), -0.2, 1e-8);  // minimizes (x-1)^2 + (2x+1)^2
  EXPECT_EQ(res.x(1), 7);
  EXPECT_NEAR(res.cost, 1.8, 1e-10);

  // More unknowns than observations.
  auto one_equation = [](Vector<double> const& x) { return vec({x(0) * x(1) + x(2)}); };
  res = levenberg_marquardt(one_equation, vec({1, 1, 1}), vec({10}));
  EXPECT_EQ(res.status, LMStatus::Converged) << to_string(res.status);
  EXPECT_NEAR(res.x(0) * res.x(1) + res.x(2), 10, 1e-7);
}

TEST(LevenbergMarquardt, StatusesForIterationLimitAndBadFunctions) {
  LMOptions few;
  few.max_iterations = 2;
  LMResult res = levenberg_marquardt(Rosenbrock{}, vec({-1.2, 1}), vec({0, 0}), few);
  EXPECT_EQ(res.status, LMStatus::MaxIterations);
  EXPECT_EQ(res.iterations, 2);
  EXPECT_LT(res.cost, 24.2);  // the cost at the start is 4.4^2 + 2.2^2 = 24.2
  EXPECT_EQ(to_string(res.status), "max-iterations");

  auto nan_model = [](Vector<double> const&) {
    return vec({std::numeric_limits<double>::quiet_NaN()});
  };
  res = levenberg_marquardt(nan_model, vec({1}), vec({0}));
  EXPECT_EQ(res.status, LMStatus::Failed);

  // A function that is finite only at the start: its Jacobian is not finite.
  auto cliff = [](Vector<double> const& x) {
    return vec({x(0) == 1 ? 1.0 : std::numeric_limits<double>::infinity()});
  };
  res = levenberg_marquardt(cliff, vec({1}), vec({0}));
  EXPECT_EQ(res.status, LMStatus::Failed);
  EXPECT_EQ(res.x(0), 1);
  EXPECT_EQ(res.cost, 1);

  auto wrong_size = [](Vector<double> const& x) { return vec({x(0), x(0)}); };
  EXPECT_THROW(levenberg_marquardt(wrong_size, vec({1}), vec({0})), ArgumentErr);

  struct WrongJacobian {
    Vector<double> operator()(Vector<double> const& x) const { return vec({x(0) - 1, x(1)}); }
    Matrix<double> jacobian(Vector<double> const&) const { return Matrix<double>(2, 3); }
  };
  EXPECT_THROW(levenberg_marquardt(WrongJacobian{}, vec({0, 0}), vec({0, 0})), ArgumentErr);
  EXPECT_THROW(levenberg_marquardt(wrong_size, Vector<double>(), vec({0})), ArgumentErr);
}
