#include "strata/control/dense_qp.h"

#include <cmath>
#include <limits>

namespace strata {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRestarts = 2;
}  // namespace

DenseQp::DenseQp(int n, int max_constraints)
    : G(n, n),
      a(n),
      normals(n, max_constraints),
      b(max_constraints),
      unit(static_cast<std::size_t>(max_constraints), 0),
      pair(static_cast<std::size_t>(max_constraints), 0),
      n_(n),
      llt_(n),
      j_(n, n),
      r_(n, n),
      j0_(n, n),
      x_(n),
      d_(n),
      z_(n),
      r_dir_(n),
      u_(n + 1),
      tmp_(n),
      s_(max_constraints),
      norm_inv_(max_constraints),
      active_(static_cast<std::size_t>(n), -1),
      lambda_(static_cast<std::size_t>(max_constraints), 0.0),
      excluded_(static_cast<std::size_t>(max_constraints), 0) {}

double DenseQp::normal_dot(int i, const Eigen::VectorXd& v) const {
  const int u = unit[static_cast<std::size_t>(i)];
  if (u == 0) return normals.col(i).dot(v);
  const int l = pair[static_cast<std::size_t>(i)];
  const double t = l == 0 ? v[std::abs(u) - 1] : v[std::abs(u) - 1] - v[l - 1];
  return u > 0 ? t : -t;
}

bool DenseQp::factor() {
  // G = L Lᵀ = Uᵀ U, then J0 = L⁻ᵀ = U⁻¹ (upper triangular).
  llt_.compute(G);
  if (llt_.info() != Eigen::Success) return false;
  j0_.setIdentity();
  llt_.matrixU().solveInPlace(j0_);
  return j0_.allFinite();
}

void DenseQp::start() {
  j_ = j0_;
  tmp_.noalias() = j_.transpose() * a;
  x_.noalias() = -(j_ * tmp_);
  q_ = 0;
  for (int i = 0; i < num_constraints; ++i) lambda_[static_cast<std::size_t>(i)] = 0.0;
}

void DenseQp::add_constraint(int p) {
  // d = Jᵀ n_p is current in d_. Zero d[q+1..n−1] by rotations from the bottom.
  for (int j = n_ - 1; j > q_; --j) {
    const double h = std::sqrt(d_[j - 1] * d_[j - 1] + d_[j] * d_[j]);
    if (h == 0.0) continue;
    const double c = d_[j - 1] / h, s = d_[j] / h;
    d_[j - 1] = h;
    d_[j] = 0.0;
    tmp_ = j_.col(j - 1);
    j_.col(j - 1) = c * tmp_ + s * j_.col(j);
    j_.col(j) = -s * tmp_ + c * j_.col(j);
  }
  for (int i = 0; i <= q_; ++i) r_(i, q_) = d_[i];
  active_[static_cast<std::size_t>(q_)] = p;
  ++q_;
}

void DenseQp::drop_constraint(int l) {
  for (int k = l; k < q_ - 1; ++k) {
    active_[static_cast<std::size_t>(k)] = active_[static_cast<std::size_t>(k + 1)];
    u_[k] = u_[k + 1];
    for (int i = 0; i <= k + 1; ++i) r_(i, k) = r_(i, k + 1);
  }
  --q_;
  // R is now upper Hessenberg in columns l..q−1: rotate rows (k, k+1).
  for (int k = l; k < q_; ++k) {
    const double h = std::sqrt(r_(k, k) * r_(k, k) + r_(k + 1, k) * r_(k + 1, k));
    if (h == 0.0) continue;
    const double c = r_(k, k) / h, s = r_(k + 1, k) / h;
    for (int col = k; col < q_; ++col) {
      const double a0 = r_(k, col), a1 = r_(k + 1, col);
      r_(k, col) = c * a0 + s * a1;
      r_(k + 1, col) = -s * a0 + c * a1;
    }
    r_(k + 1, k) = 0.0;
    tmp_ = j_.col(k);
    j_.col(k) = c * tmp_ + s * j_.col(k + 1);
    j_.col(k + 1) = -s * tmp_ + c * j_.col(k + 1);
  }
}

DenseQp::Status DenseQp::finish(Status st) {
  for (int i = 0; i < num_constraints; ++i) lambda_[static_cast<std::size_t>(i)] = 0.0;
  for (int k = 0; k < q_; ++k) {
    lambda_[static_cast<std::size_t>(active_[static_cast<std::size_t>(k)])] = u_[k];
  }
  return st;
}

DenseQp::Status DenseQp::solve() {
  iterations_ = 0;
  num_skipped_ = 0;
  for (int i = 0; i < num_constraints; ++i) excluded_[static_cast<std::size_t>(i)] = 0;
  if (!factor()) return Status::kNotConvex;
  const int max_iter = 10 * (n_ + num_constraints) + 20;
  for (int i = 0; i < num_constraints; ++i) {
    const std::size_t is = static_cast<std::size_t>(i);
    const double nn =
        unit[is] == 0 ? normals.col(i).norm() : (pair[is] == 0 ? 1.0 : std::sqrt(2.0));
    norm_inv_[i] = nn > 0.0 ? 1.0 / nn : 1.0;
  }
  bool restart = true;
  while (restart) {
    restart = false;
    start();
    for (;;) {
      if (++iterations_ > max_iter) return Status::kIterationLimit;
      // Step 1: most violated constraint (slack scaled by the normal's length).
      int p = -1;
      double worst = 0.0;
      double s_p = 0.0;
      for (int i = 0; i < num_constraints; ++i) {
        if (excluded_[static_cast<std::size_t>(i)]) continue;
        const double s = normal_dot(i, x_) - b[i];
        const double scaled = s * norm_inv_[i];
        if (scaled < worst - 1e-12) {
          bool active = false;
          for (int k = 0; k < q_ && !active; ++k)
            active = active_[static_cast<std::size_t>(k)] == i;
          if (!active) {
            worst = scaled;
            p = i;
            s_p = s;
          }
        }
      }
      if (p < 0) return finish(num_skipped_ > 0 ? Status::kPartial : Status::kOptimal);
      double u_p = 0.0;
      // Step 2: move until p is active or an active constraint must go.
      for (;;) {
        if (++iterations_ > max_iter) return Status::kIterationLimit;
        const int up = unit[static_cast<std::size_t>(p)];
        const int lp = pair[static_cast<std::size_t>(p)];
        if (up == 0) {
          d_.noalias() = j_.transpose() * normals.col(p);
        } else if (lp == 0) {
          d_ = (up > 0 ? 1.0 : -1.0) * j_.row(std::abs(up) - 1).transpose();
        } else {
          d_ = (up > 0 ? 1.0 : -1.0) * (j_.row(std::abs(up) - 1) - j_.row(lp - 1)).transpose();
        }
        z_.noalias() = j_.rightCols(n_ - q_) * d_.tail(n_ - q_);
        for (int i = q_ - 1; i >= 0; --i) {
          double v = d_[i];
          for (int k = i + 1; k < q_; ++k) v -= r_(i, k) * r_dir_[k];
          r_dir_[i] = v / r_(i, i);
        }
        double t1 = kInf;
        int l = -1;
        for (int k = 0; k < q_; ++k) {
          if (r_dir_[k] > 1e-14) {
            const double t = u_[k] / r_dir_[k];
            if (t < t1) {
              t1 = t;
              l = k;
            }
          }
        }
        const double zn = normal_dot(p, z_);
        const double t2 = std::abs(zn) > 1e-14 * (1.0 + d_.squaredNorm()) ? -s_p / zn : kInf;
        const double t = std::min(t1, t2);
        if (t == kInf) {
          excluded_[static_cast<std::size_t>(p)] = 1;
          ++num_skipped_;
          // Restart without p; after kMaxRestarts skips keep the current
          // point (it satisfies the active set) to bound the work.
          if (num_skipped_ > kMaxRestarts) return finish(Status::kPartial);
          restart = true;
          break;
        }
        for (int k = 0; k < q_; ++k) u_[k] -= t * r_dir_[k];
        u_p += t;
        if (t2 == kInf) {
          drop_constraint(l);
          continue;
        }
        x_.noalias() += t * z_;
        s_p = normal_dot(p, x_) - b[p];
        if (t == t2) {
          u_[q_] = u_p;
          add_constraint(p);
          break;
        }
        drop_constraint(l);
      }
      if (restart) break;
    }
  }
  return Status::kIterationLimit;
}

}  // namespace strata
