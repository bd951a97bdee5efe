#include "numeric_diff.hpp"

#include <algorithm>

namespace lpvimo::test {

Eigen::MatrixXd numeric_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                 int n, double h) {
  const Eigen::VectorXd f0 = f(Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd J(f0.size(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d(i) = h;
    const Eigen::VectorXd fp = f(d);
    d(i) = -h;
    const Eigen::VectorXd fm = f(d);
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

double max_relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

}  // namespace lpvimo::test
