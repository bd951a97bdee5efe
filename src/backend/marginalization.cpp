#include "lpvimo/backend/marginalization.hpp"

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Tangent-space Jacobian of one factor: residual r and, per block, dr/dδ.
struct Linearization {
  Eigen::VectorXd r;
  std::vector<Eigen::MatrixXd> J;
};

Linearization linearize(const Factor& f, const std::map<double*, ParameterBlock>& info) {
  const auto& sizes = f.cost->parameter_block_sizes();
  const int m = f.cost->num_residuals();
  Linearization lin;
  lin.r.resize(m);
  std::vector<RowMajorMatrix> J_ambient(sizes.size());
  std::vector<double*> jac_ptrs(sizes.size());
  for (size_t i = 0; i < sizes.size(); ++i) {
    J_ambient[i].resize(m, sizes[i]);
    jac_ptrs[i] = J_ambient[i].data();
  }
  std::vector<const double*> params(f.blocks.begin(), f.blocks.end());
  if (!f.cost->Evaluate(params.data(), lin.r.data(), jac_ptrs.data()) || !lin.r.allFinite()) {
    throw Error("marginalize: a factor failed to evaluate at the linearization point");
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    const ParameterBlock& b = info.at(f.blocks[i]);
    if (b.manifold) {
      RowMajorMatrix plus(b.ambient_size, b.tangent_size());
      b.manifold->PlusJacobian(b.data, plus.data());
      lin.J.push_back(J_ambient[i] * plus);
    } else {
      lin.J.push_back(J_ambient[i]);
    }
  }
  if (f.loss) {
    // IRLS weighting: scale by √ρ'(s). (Ceres' Corrector adds a second-order term for ρ'' < 0
    // regions; for a Gaussian prior the first-order weight is the usual choice.)
    double rho[3];
    f.loss->Evaluate(lin.r.squaredNorm(), rho);
    const double w = std::sqrt(std::max(rho[1], 0.0));
    lin.r *= w;
    for (auto& J : lin.J) J *= w;
  }
  return lin;
}

// d((x ⊞ ε) ⊟ x̄)/dε at ε = 0 for the manifolds lpvimo uses.
Eigen::MatrixXd minus_derivative(const ParameterBlock& b, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& x_bar) {
  if (!b.manifold) return Eigen::MatrixXd::Identity(b.ambient_size, b.ambient_size);
  // Pose: position part is the identity; rotation part J_r⁻¹(Log(q̄⁻¹·q)).
  Eigen::MatrixXd D = Eigen::MatrixXd::Identity(6, 6);
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  const Eigen::Quaterniond q_bar(x_bar[6], x_bar[3], x_bar[4], x_bar[5]);
  D.bottomRightCorner<3, 3>() = so3_right_jacobian_inv(quat_log(q_bar.conjugate() * q));
  return D;
}

// r(x) = r₀ + Σ_i J_i·(x_i ⊟ x̄_i).
class PriorCost final : public ceres::CostFunction {
 public:
  explicit PriorCost(MarginalizationPrior prior) : p_(std::move(prior)) {
    set_num_residuals(static_cast<int>(p_.r0.size()));
    for (const auto& b : p_.blocks) mutable_parameter_block_sizes()->push_back(b.ambient_size);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int m = num_residuals();
    Eigen::Map<Eigen::VectorXd> r(residuals, m);
    r = p_.r0;
    int col = 0;
    for (size_t i = 0; i < p_.blocks.size(); ++i) {
      const ParameterBlock& b = p_.blocks[i];
      const int n = b.tangent_size();
      const Eigen::Map<const Eigen::VectorXd> x(parameters[i], b.ambient_size);
      Eigen::VectorXd delta(n);
      if (b.manifold) {
        b.manifold->Minus(parameters[i], p_.linearization[i].data(), delta.data());
      } else {
        delta = x - p_.linearization[i];
      }
      const auto Ji = p_.J.middleCols(col, n);
      r += Ji * delta;
      if (jacobians && jacobians[i]) {
        Eigen::Map<RowMajorMatrix> out(jacobians[i], m, b.ambient_size);
        const Eigen::MatrixXd D = minus_derivative(b, x, p_.linearization[i]);
        if (b.manifold) {
          // Ceres multiplies the ambient Jacobian by PlusJacobian(x); the manifold's
          // MinusJacobian(x) is its left inverse, so this product yields Ji·D in the tangent.
          RowMajorMatrix minus_jac(n, b.ambient_size);
          b.manifold->MinusJacobian(parameters[i], minus_jac.data());
          out = Ji * D * minus_jac;
        } else {
          out = Ji * D;
        }
      }
      col += n;
    }
    return true;
  }

 private:
  MarginalizationPrior p_;
};

}  // namespace

std::shared_ptr<ceres::CostFunction> MarginalizationPrior::make_cost() const {
  return std::make_shared<PriorCost>(*this);
}

Factor MarginalizationPrior::make_factor() const {
  Factor f;
  f.cost = make_cost();
  for (const auto& b : blocks) f.blocks.push_back(b.data);
  return f;
}

LinearSystem build_linear_system(const std::vector<const Factor*>& factors,
                                 const std::vector<ParameterBlock>& order) {
  std::map<double*, ParameterBlock> info;
  std::map<double*, int> offset;
  LinearSystem sys;
  int n = 0;
  for (const auto& b : order) {
    if (b.manifold && !dynamic_cast<const PoseManifold*>(b.manifold)) {
      throw Error("marginalize: only Euclidean blocks and PoseManifold are supported");
    }
    info[b.data] = b;
    offset[b.data] = n;
    sys.offsets.push_back(n);
    n += b.tangent_size();
  }
  sys.H = Eigen::MatrixXd::Zero(n, n);
  sys.g = Eigen::VectorXd::Zero(n);
  for (const Factor* f : factors) {
    for (double* p : f->blocks) {
      if (!info.count(p)) throw Error("marginalize: a factor reads an undescribed block");
    }
    const Linearization lin = linearize(*f, info);
    for (size_t a = 0; a < f->blocks.size(); ++a) {
      const int oa = offset[f->blocks[a]];
      sys.g.segment(oa, lin.J[a].cols()) += lin.J[a].transpose() * lin.r;
      for (size_t b = 0; b < f->blocks.size(); ++b) {
        const int ob = offset[f->blocks[b]];
        sys.H.block(oa, ob, lin.J[a].cols(), lin.J[b].cols()) += lin.J[a].transpose() * lin.J[b];
      }
    }
  }
  return sys;
}

void schur_complement(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n_drop,
                      double rank_threshold, Eigen::MatrixXd* H_star, Eigen::VectorXd* g_star) {
  // H_mm is inverted through its eigen-decomposition so that a rank-deficient block (e.g. an
  // unobservable yaw) is pseudo-inverted instead of producing infinities.
  const int n_keep = static_cast<int>(H.rows()) - n_drop;
  if (n_drop == 0) {  // nothing to eliminate (and Eigen's solvers refuse a 0×0 matrix)
    *H_star = 0.5 * (H + H.transpose());
    *g_star = g;
    return;
  }
  const Eigen::MatrixXd Hmm =
      0.5 * (H.topLeftCorner(n_drop, n_drop) + H.topLeftCorner(n_drop, n_drop).transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es_m(Hmm);
  const double max_m = n_drop > 0 ? std::max(es_m.eigenvalues().maxCoeff(), 0.0) : 0.0;
  Eigen::VectorXd inv_s = es_m.eigenvalues();
  for (int i = 0; i < inv_s.size(); ++i) {
    inv_s[i] = inv_s[i] > rank_threshold * max_m && inv_s[i] > 0 ? 1.0 / inv_s[i] : 0.0;
  }
  const Eigen::MatrixXd Hmm_inv =
      es_m.eigenvectors() * inv_s.asDiagonal() * es_m.eigenvectors().transpose();
  const Eigen::MatrixXd Hkm = H.bottomLeftCorner(n_keep, n_drop);
  *H_star = H.bottomRightCorner(n_keep, n_keep) - Hkm * Hmm_inv * Hkm.transpose();
  *H_star = 0.5 * (*H_star + H_star->transpose());
  *g_star = g.tail(n_keep) - Hkm * Hmm_inv * g.head(n_drop);
}

MarginalizationPrior marginalize(const std::vector<Factor>& factors,
                                 const std::vector<ParameterBlock>& blocks,
                                 const std::vector<double*>& drop, double rank_threshold) {
  return marginalize(factors, {}, blocks, drop, rank_threshold);
}

MarginalizationPrior marginalize(const std::vector<Factor>& factors,
                                 const std::vector<Factor>& carried,
                                 const std::vector<ParameterBlock>& blocks,
                                 const std::vector<double*>& drop, double rank_threshold) {
  std::map<double*, ParameterBlock> info;
  for (const auto& b : blocks) info[b.data] = b;
  const auto is_dropped = [&](double* p) {
    return std::find(drop.begin(), drop.end(), p) != drop.end();
  };

  // Factors touching a dropped block, then the carried ones, and the column layout
  // [dropped..., kept...].
  std::vector<const Factor*> involved;
  std::vector<double*> order(drop.begin(), drop.end());
  const auto involve = [&](const Factor& f) {
    involved.push_back(&f);
    for (double* p : f.blocks) {
      if (!info.count(p)) throw Error("marginalize: a factor reads an undescribed block");
      if (std::find(order.begin(), order.end(), p) == order.end()) order.push_back(p);
    }
  };
  for (const auto& f : factors) {
    if (std::any_of(f.blocks.begin(), f.blocks.end(), is_dropped)) involve(f);
  }
  for (const auto& f : carried) involve(f);
  std::vector<ParameterBlock> ordered;
  int n_drop = 0;
  for (double* p : order) {
    if (!info.count(p)) throw Error("marginalize: a block to drop is undescribed");
    ordered.push_back(info.at(p));
    if (ordered.size() <= drop.size()) n_drop += ordered.back().tangent_size();
  }
  const LinearSystem sys = build_linear_system(involved, ordered);

  MarginalizationPrior prior;
  schur_complement(sys.H, sys.g, n_drop, rank_threshold, &prior.H, &prior.g);
  const int n_keep = static_cast<int>(prior.H.rows());
  // Nothing kept is connected to the dropped blocks: the prior is empty (and Eigen's solver
  // refuses the 0×0 H*).
  if (n_keep == 0) return prior;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(prior.H);
  const double max_k = std::max(es.eigenvalues().maxCoeff(), 0.0);
  std::vector<int> kept_modes;
  for (int i = 0; i < n_keep; ++i) {
    if (es.eigenvalues()[i] > rank_threshold * max_k && es.eigenvalues()[i] > 0) {
      kept_modes.push_back(i);
    }
  }
  const int rank = static_cast<int>(kept_modes.size());
  prior.J.resize(rank, n_keep);
  prior.r0.resize(rank);
  for (int k = 0; k < rank; ++k) {
    const double s = es.eigenvalues()[kept_modes[k]];
    const Eigen::VectorXd v = es.eigenvectors().col(kept_modes[k]);
    prior.J.row(k) = std::sqrt(s) * v.transpose();
    prior.r0[k] = v.dot(prior.g) / std::sqrt(s);
  }
  for (size_t i = drop.size(); i < ordered.size(); ++i) {
    const ParameterBlock& b = ordered[i];
    prior.blocks.push_back(b);
    prior.linearization.push_back(Eigen::Map<const Eigen::VectorXd>(b.data, b.ambient_size));
  }
  return prior;
}

}  // namespace lpvimo
