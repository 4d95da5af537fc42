// The error-state Kalman filter's covariance algebra, fixed-size and
// allocation-free: prediction P = Phi P Phi^T + Q, the measurement update in
// Joseph form (P stays symmetric positive definite under rounding and under
// suboptimal gains), innovation gating by the Mahalanobis distance, and the
// conditioning that keeps P usable whatever the input.
#pragma once
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace vn::nav {

template <int N>
class KalmanFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  Matrix& covariance() { return P_; }
  const Matrix& covariance() const { return P_; }

  void predict(const Matrix& Phi, const Matrix& Q) {
    tmp_.noalias() = Phi * P_;
    P_.noalias() = tmp_ * Phi.transpose();
    P_ += Q;
    condition();
  }

  // The same when the last N - A states are constants (their rows of Phi are
  // the identity, e.g. scale factors): Phi = [Phi_aa Phi_as; 0 I].  Skips the
  // products with the identity block, about half of the work.
  //
  // Q may be given as its top-left QS x QS block when the rest is zero (the
  // constants have no process noise): only that block is added.
  template <int A, int QS>
  void predictConstantTail(const Eigen::Matrix<double, A, A>& Phi_aa, const Eigen::Matrix<double, A, N - A>& Phi_as,
                           const Eigen::Matrix<double, QS, QS>& Q) {
    static_assert(QS <= N, "Q's block must fit in P");
    constexpr int B = N - A;
    // Rows of the new upper blocks: [Phi_aa Phi_as] P.  Coefficient-wise
    // (lazy) products: at these sizes Eigen's blocked GEMM spends more on
    // packing than on the arithmetic.
    Eigen::Matrix<double, A, A> Ma;
    Ma.noalias() = Phi_aa.lazyProduct(P_.template topLeftCorner<A, A>());
    Ma.noalias() += Phi_as.lazyProduct(P_.template bottomLeftCorner<B, A>());
    Eigen::Matrix<double, A, B> Ms;
    Ms.noalias() = Phi_aa.lazyProduct(P_.template topRightCorner<A, B>());
    Ms.noalias() += Phi_as.lazyProduct(P_.template bottomRightCorner<B, B>());
    Eigen::Matrix<double, A, A> new_aa;
    new_aa.noalias() = Ma.lazyProduct(Phi_aa.transpose());
    new_aa.noalias() += Ms.lazyProduct(Phi_as.transpose());
    P_.template topLeftCorner<A, A>() = new_aa;
    P_.template topRightCorner<A, B>() = Ms;
    P_.template bottomLeftCorner<B, A>() = Ms.transpose();
    P_.template topLeftCorner<QS, QS>() += Q;
    condition();
  }

  // The innovation's covariance S = H P H^T + R and the squared Mahalanobis
  // distance dz^T S^-1 dz.  Returns a negative distance when S is not
  // positive definite (the update must then be skipped).
  template <int M>
  double mahalanobis2(const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, 1>& dz,
                      const Eigen::Matrix<double, M, M>& R) const {
    const Innovation<M> in(P_, H, R);
    if (!in.positiveDefinite()) return -1.0;
    return in.distance2(dz);
  }

  // dz = h(x_hat) - z ~ H dx + v, v ~ N(0, R).  Writes the error estimate dx
  // (the caller feeds it back into the nominal state and the error returns to
  // zero) and updates P in Joseph form.  False (nothing changed) when S is
  // not positive definite.
  template <int M>
  bool update(const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, 1>& dz,
              const Eigen::Matrix<double, M, M>& R, Vector& dx) {
    const Innovation<M> in(P_, H, R);
    if (!in.positiveDefinite()) return false;
    apply(in, dz, dx);
    return true;
  }

  // The chi-square gate and the update in one: P H^T, S and its Cholesky
  // factor are formed once, for the distance and then for the gain (the gate
  // followed by update() formed them twice; same arithmetic, same bits).
  // False, with P and dx untouched, when S is not positive definite or the
  // squared Mahalanobis distance is not in [0, gate): a rounded distance
  // below zero, or a NaN one (a non-finite dz), is refused too.  (The gate
  // followed by update() let a NaN distance through: P took an update whose
  // correction was then thrown away.)
  template <int M>
  bool gatedUpdate(const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, 1>& dz,
                   const Eigen::Matrix<double, M, M>& R, double gate, Vector& dx) {
    const Innovation<M> in(P_, H, R);
    if (!in.positiveDefinite()) return false;
    const double d2 = in.distance2(dz);
    if (!(d2 >= 0.0 && d2 < gate)) return false;
    apply(in, dz, dx);
    return true;
  }

  // Symmetrise and keep the variances inside [floor, ceiling]: rounding can
  // otherwise make P indefinite over hours of updates.
  void condition() {
    // 0.5 (P + P^T), one pair at a time (the sum commutes: the same bits as
    // the whole-matrix expression, without its temporary).
    for (int j = 1; j < N; ++j) {
      for (int i = 0; i < j; ++i) {
        const double m = 0.5 * (P_(i, j) + P_(j, i));
        P_(i, j) = m;
        P_(j, i) = m;
      }
    }
    for (int i = 0; i < N; ++i) {
      double& d = P_(i, i);
      if (!(d >= floor_(i))) d = floor_(i);  // also catches NaN
      if (d > ceiling_(i)) {
        // Scale the row and column so the correlations are kept.
        const double s = std::sqrt(ceiling_(i) / d);
        P_.row(i) *= s;
        P_.col(i) *= s;
      }
    }
  }

  void setBounds(const Vector& variance_floor, const Vector& variance_ceiling) {
    floor_ = variance_floor;
    ceiling_ = variance_ceiling;
  }

 private:
  // What the gate and the update share: P H^T, S = H P H^T + R and S's
  // Cholesky factor.
  template <int M>
  struct Innovation {
    Innovation(const Matrix& P, const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, M>& R)
        // Coefficient-wise products: with N = 25 the plain product would go
        // through the blocked GEMM and its packing.
        : PHt(P.lazyProduct(H.transpose())), S(R) {
      S.noalias() += H.lazyProduct(PHt);
      llt.compute(S);
    }
    bool positiveDefinite() const { return llt.info() == Eigen::Success; }
    double distance2(const Eigen::Matrix<double, M, 1>& dz) const { return dz.dot(llt.solve(dz)); }

    Eigen::Matrix<double, N, M> PHt;
    Eigen::Matrix<double, M, M> S;
    Eigen::LLT<Eigen::Matrix<double, M, M>> llt;
  };

  // The gain, the error estimate and the Joseph-form P of an innovation whose
  // S is positive definite.
  template <int M>
  void apply(const Innovation<M>& in, const Eigen::Matrix<double, M, 1>& dz, Vector& dx) {
    const Eigen::Matrix<double, N, M>& PHt = in.PHt;
    const Eigen::Matrix<double, N, M> K = in.llt.solve(PHt.transpose()).transpose();
    dx.noalias() = K.lazyProduct(dz);
    // The Joseph form (I - K H) P (I - K H)^T + K R K^T, expanded (P is
    // symmetric, S = H P H^T + R):
    //   P - K (P H^T)^T - (P H^T) K^T + K S K^T = P + K W - (P H^T) K^T,
    //   W = S K^T - (P H^T)^T.
    // The same algebra for any K (not the short form P - K H P, which holds
    // only for the optimal gain), in one N x 2M x N product [K, P H^T] *
    // [W; -K^T] instead of three N x M x N ones and two copies of P.
    Eigen::Matrix<double, N, 2 * M> L;
    L.template leftCols<M>() = K;
    L.template rightCols<M>() = PHt;
    Eigen::Matrix<double, 2 * M, N> Rt;
    Rt.template topRows<M>().noalias() = in.S.lazyProduct(K.transpose());
    Rt.template topRows<M>() -= PHt.transpose();
    Rt.template bottomRows<M>() = -K.transpose();
    P_.noalias() += L.lazyProduct(Rt);
    condition();
  }

  Matrix P_ = Matrix::Identity();
  Matrix tmp_;  // predict()'s Phi P
  Vector floor_ = Vector::Constant(0.0);
  Vector ceiling_ = Vector::Constant(1e300);
};

}  // namespace vn::nav
