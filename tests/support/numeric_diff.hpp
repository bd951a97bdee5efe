// Central-difference Jacobians for checking analytic ones. A test that compares against these
// fails when a formula is wrong, which is the point: every analytic Jacobian in lpvimo has one.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace lpvimo::test {

/// J = d f(x ⊞ δ) ⊟ f(x) / dδ at δ = 0 by central differences with step h.
/// `f` maps a tangent perturbation δ (size n) to a residual-like vector (size m) already
/// expressed in the local coordinates the analytic Jacobian uses.
Eigen::MatrixXd numeric_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                 int n, double h = 1e-6);

/// max |a − b| / max(1, |b|_max): a relative error that is meaningful for large and small entries.
double max_relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace lpvimo::test
