#pragma once
/// @file
/// A small dense strictly convex QP solver, the inner solver of the native
/// MPC (native_solver.h):
///
///   minimise ½ xᵀ G x + aᵀ x   subject to   n_iᵀ x ≥ b_i,  i = 1..m
///
/// by the dual active-set method of Goldfarb and Idnani (1983): start at the
/// unconstrained minimum, add the most violated constraint, keep the dual
/// variables non-negative, with the factorisation J = L⁻ᵀ Q, R updated by
/// Givens rotations. G must be symmetric positive definite. A constraint that
/// cannot be added (the QP restricted to it is infeasible) is skipped and the
/// solve restarts without it (at most twice; after that the current point,
/// which satisfies the active constraints, is returned); skipped constraints
/// are reported. All memory is
/// reserved in the constructor; solve() does not allocate.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace strata {

class DenseQp {
 public:
  enum class Status { kOptimal, kPartial, kNotConvex, kIterationLimit };

  /// `n` variables, at most `max_constraints` constraints.
  DenseQp(int n, int max_constraints);

  /// Problem data, filled by the caller before solve(): G (n×n, only read),
  /// a (n), normals (n × m, column i = n_i), b (m). m = num_constraints.
  Eigen::MatrixXd G;
  Eigen::VectorXd a;
  Eigen::MatrixXd normals;
  Eigen::VectorXd b;
  /// Optional fast path for bound and difference constraints: unit[i] = k + 1
  /// if n_i = +e_k, −(k + 1) if n_i = −e_k, 0 otherwise (a general column of
  /// `normals`); with pair[i] = l + 1 (l ≠ k) the normal is ±(e_k − e_l)
  /// instead (the sign of unit[i]). The column of a fast-path constraint is
  /// never read and need not be filled.
  std::vector<int> unit;
  std::vector<int> pair;
  int num_constraints = 0;

  Status solve();

  const Eigen::VectorXd& x() const { return x_; }
  /// Multiplier of constraint i (0 when inactive).
  double multiplier(int i) const { return lambda_[static_cast<std::size_t>(i)]; }
  /// Constraints skipped because they could not be satisfied together with the others.
  int num_skipped() const { return num_skipped_; }
  bool skipped(int i) const { return excluded_[static_cast<std::size_t>(i)] != 0; }
  int iterations() const { return iterations_; }

 private:
  bool factor();
  Status finish(Status st);
  void start();
  void add_constraint(int p);
  void drop_constraint(int l);
  // n_iᵀ v through the fast paths.
  double normal_dot(int i, const Eigen::VectorXd& v) const;

  int n_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd j_;   // J = L⁻ᵀ Q
  Eigen::MatrixXd r_;   // upper triangular, first q columns used
  Eigen::MatrixXd j0_;  // L⁻ᵀ, kept for restarts
  Eigen::VectorXd x_, d_, z_, r_dir_, u_, tmp_, s_, norm_inv_;
  std::vector<int> active_;
  std::vector<double> lambda_;
  std::vector<char> excluded_;
  int q_ = 0;
  int num_skipped_ = 0;
  int iterations_ = 0;
};

}  // namespace strata
