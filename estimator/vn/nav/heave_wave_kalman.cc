#include "vn/nav/heave_wave_kalman.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace vn::nav {
namespace {

using Matrix = WaveKalman::Matrix;
using Vector = WaveKalman::Vector;
constexpr int kSection = WaveKalman::kSectionStates;
constexpr int kBias = WaveKalman::kBias;
constexpr int kSecond = kBias + 1;  // the second section's first state
constexpr int kSmall = kSection + 1;  // the first section and the bias
constexpr double kMaxKeptRatio = 1.3;  // of a section's frequency change that keeps its deeper states

using Wave = Eigen::Matrix<double, kSection, kSection>;

// D(s) = (s^2 + 2 zeta w1 s + w1^2)(s^2 + 2 zeta w2 s + w2^2), times
// (s + w0)^(zeros - 1); returns the order, zeros + 3 (a[0..order-1], low
// order first, the leading 1 implied).
int denominator(const WaveModel& m, double a[kSection]) {
  const double w1 = m.omega / (1.0 + m.spread), w2 = m.omega * (1.0 + m.spread);
  const double p1 = 2.0 * m.damping * w1, q1 = w1 * w1, p2 = 2.0 * m.damping * w2, q2 = w2 * w2;
  double d[kSection + 1] = {q1 * q2, p1 * q2 + p2 * q1, q1 + q2 + p1 * p2, p1 + p2, 1.0};  // low order first
  int order = 4;
  for (int extra = 1; extra < m.zeros && order < kSection; ++extra) {  // times (s + w0)
    for (int k = order + 1; k > 0; --k) d[k] = d[k - 1] + m.omega * d[k];
    d[0] *= m.omega;
    ++order;
  }
  for (int k = 0; k < kSection; ++k) a[k] = k < order ? d[k] : 0.0;
  return order;
}

Wave companion(const double a[kSection], int n) {
  Wave f = Wave::Zero();
  for (int i = 0; i + 1 < n; ++i) f(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) f(n - 1, k) = -a[k];
  return f;
}

// exp(m) by scaling and squaring with a sixth-order Taylor series.
template <typename M>
M expm(const M& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.05 && squarings < 40) {
    scale *= 0.5;
    ++squarings;
  }
  const M a = m * scale;
  M term = M::Identity(), sum = M::Identity();
  for (int k = 1; k <= 6; ++k) {
    term = term * a / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

// One section in the scaled basis eta_k = w^(2 zeros - k) xi_k: its
// dynamics, unit-intensity input gain (on the last state), stationary
// covariance for the section's variance, and the rows of z, z', z''.
struct Section {
  Wave f = Wave::Zero();
  double input = 0.0;  // intensity of u times the input gain squared: Qc(n - 1, n - 1)
  Wave sigma = Wave::Zero();
  Eigen::Matrix<double, 3, kSection> out = Eigen::Matrix<double, 3, kSection>::Zero();
};

Section section(const WaveModel& m, double variance) {
  Section s;
  if (!(variance > 0.0)) return s;
  double a[kSection];
  const int n = denominator(m, a);
  double t[kSection] = {};
  for (int k = 0; k < n; ++k) t[k] = std::pow(m.omega, 2 * m.zeros - k);
  const Wave fx = companion(a, n);
  const Wave px = waveModelCovariance(m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      s.f(i, j) = t[i] * fx(i, j) / t[j];
      s.sigma(i, j) = t[i] * px(i, j) * t[j];
    }
  // Unit intensity gives z = eta_zeros the variance sigma(zeros, zeros).
  const double q = variance / s.sigma(m.zeros, m.zeros);
  s.sigma *= q;
  s.input = q * t[n - 1] * t[n - 1];
  s.out(0, m.zeros) = 1.0;
  s.out(1, m.zeros + 1) = m.omega;
  s.out(2, m.zeros + 2) = m.omega * m.omega;
  return s;
}

bool sameModel(const WaveModel& a, const WaveModel& b) {
  return a.omega == b.omega && a.spread == b.spread && a.zeros == b.zeros && a.damping == b.damping &&
         a.heave_variance == b.heave_variance && a.second_omega == b.second_omega &&
         a.second_damping == b.second_damping && a.second_variance == b.second_variance &&
         a.noise_density == b.noise_density && a.bias_walk == b.bias_walk;
}

}  // namespace

Eigen::Matrix<double, WaveKalman::kSectionStates, WaveKalman::kSectionStates> waveModelCovariance(
    const WaveModel& model) {
  double a[kSection];
  const int n = denominator(model, a);
  const Wave f = companion(a, n);
  // F P + P F^T = -e_n e_n^T on the upper triangle of the symmetric P
  // (21 unknowns for 6 states, not the 36 of vec(P): a fifth of the LU, which
  // was most of a model change's cost); unused states (i or j >= n) are
  // pinned to zero.
  constexpr int kN = kSection, kU = kN * (kN + 1) / 2;
  const auto index = [](int i, int j) {
    if (i > j) std::swap(i, j);
    return i * kN - i * (i - 1) / 2 + (j - i);
  };
  Eigen::Matrix<double, kU, kU> k = Eigen::Matrix<double, kU, kU>::Zero();
  Eigen::Matrix<double, kU, 1> rhs = Eigen::Matrix<double, kU, 1>::Zero();
  for (int i = 0; i < kN; ++i)
    for (int j = i; j < kN; ++j) {
      const int row = index(i, j);
      if (i >= n || j >= n) {
        k(row, row) = 1.0;
        continue;
      }
      // (F P)(i, j) = F(i, l) P(l, j); (P F^T)(i, j) = P(i, l) F(j, l).
      for (int l = 0; l < n; ++l) {
        k(row, index(l, j)) += f(i, l);
        k(row, index(i, l)) += f(j, l);
      }
    }
  rhs(index(n - 1, n - 1)) = -1.0;
  const Eigen::Matrix<double, kU, 1> p = k.partialPivLu().solve(rhs);
  Wave out;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) out(i, j) = p(index(i, j));
  return out;
}

namespace {

template <int N>
Eigen::Matrix<double, N, N> doubling(const Eigen::Matrix<double, N, N>& phi, const Eigen::Matrix<double, N, N>& q,
                                     const Eigen::Matrix<double, N, 1>& h, double r) {
  using M = Eigen::Matrix<double, N, N>;
  // The filter's equation is the control one X = A^T X (I + G X)^-1 A + H
  // with A = Phi^T, G = h h^T / r, H = Q.  Doubling (Chu, Fan, Lin, Wang):
  //   A' = A W^-1 A,  G' = G + A W^-1 G A^T,  H' = H + A^T H W^-1 A,
  // W = I + G H; H converges quadratically to X (2^k steps of the
  // recursion after k doublings, so ~20 even for slow closed-loop modes).
  // The products are lazy (coefficient-based) and W^-1 [A G] is one solve,
  // its triangular halves by substitution on rows: at 8 and 13 states
  // Eigen's general product and triangular solve (packing, blocking) cost
  // several times the arithmetic (callgrind: most of a solve).
  M a = phi.transpose(), g = h * h.transpose() / r, x = q;
  using Pair = Eigen::Matrix<double, N, 2 * N, Eigen::RowMajor>;
  for (int it = 0; it < 64; ++it) {
    const Eigen::PartialPivLU<M> w(M::Identity() + g.lazyProduct(x));
    const M& lu = w.matrixLU();
    Pair solved;
    solved << a, g;
    solved = w.permutationP() * solved;
    for (int i = 1; i < N; ++i)
      for (int k = 0; k < i; ++k) solved.row(i) -= lu(i, k) * solved.row(k);
    for (int i = N - 1; i >= 0; --i) {
      for (int k = i + 1; k < N; ++k) solved.row(i) -= lu(i, k) * solved.row(k);
      solved.row(i) /= lu(i, i);
    }
    const M wa = solved.template leftCols<N>(), wg = solved.template rightCols<N>();
    const M xwa = x.lazyProduct(wa);
    M next = x + a.transpose().lazyProduct(xwa);
    next = 0.5 * (next + next.transpose()).eval();
    const M wgat = wg.lazyProduct(a.transpose());
    g = g + a.lazyProduct(wgat);
    g = 0.5 * (g + g.transpose()).eval();
    a = a.lazyProduct(wa).eval();
    const double change = (next - x).cwiseAbs().maxCoeff();
    x = next;
    if (change <= 1e-14 * x.cwiseAbs().maxCoeff()) break;
  }
  return x;
}

}  // namespace

Matrix steadyStateCovariance(const Matrix& phi, const Matrix& q, const Vector& h, double r) {
  return doubling<WaveKalman::kStates>(phi, q, h, r);
}

void WaveKalman::reset(const WaveModel& model, double bias, double bias_sigma) {
  model_ = WaveModel{};
  model_.omega = -1.0;  // never equal: setModel builds the model
  zeros_ = std::clamp(model.zeros, 1, kSection - 3);
  x_.setZero();
  out_.setZero();
  setModel(model);
  x_.setZero();
  x_(kBias) = bias;
  clone_ = 0.0;
  time_varying_ = 0.0;
  p_.setZero();
  p_.topLeftCorner<kSection, kSection>() = section(model_, model_.heave_variance).sigma;
  p_(kBias, kBias) = bias_sigma * bias_sigma;
}

void WaveKalman::setModel(const WaveModel& model) {
  WaveModel m = model;
  m.omega = std::max(m.omega, 1e-3);
  m.spread = std::max(m.spread, 0.0);
  m.damping = std::max(m.damping, 1e-3);
  m.heave_variance = std::max(m.heave_variance, 1e-8);
  m.second_omega = std::max(m.second_omega, 1e-3);
  m.second_damping = std::max(m.second_damping, 1e-3);
  m.second_variance = std::max(m.second_variance, 0.0);
  m.zeros = zeros_;  // the state layout is fixed at reset()
  if (sameModel(m, model_)) return;
  // Each section keeps its heave and all its derivatives: its canonical
  // states scale together (by (w_old / w_new)^zeros), so state k of the
  // scaled basis by (w_new / w_old)^(zeros - k).  A section that appears
  // starts at rest; one that goes takes its part of the heave with it.
  // A section whose frequency jumps (by more than kMaxKeptRatio) keeps only
  // z and its derivatives: its deeper states (integrals of z, scaled by
  // ratio^(zeros - k)) would start a transient as large as the ratio's power.
  Vector scale = Vector::Ones();
  const bool had_second = model_.second_variance > 0.0 && model_.omega > 0.0;
  const double r1 = model_.omega > 0.0 ? m.omega / model_.omega : 0.0;
  const double r2 = had_second && m.second_variance > 0.0 ? m.second_omega / model_.second_omega : 0.0;
  const auto keep = [](double r, int k, int zeros) {
    if (r <= 0.0) return 0.0;
    if (k < zeros && (r > kMaxKeptRatio || r < 1.0 / kMaxKeptRatio)) return 0.0;
    return std::pow(r, zeros - k);
  };
  for (int k = 0; k < kSection; ++k) {
    scale(k) = keep(r1, k, zeros_);
    scale(kSecond + k) = keep(r2, k, zeros_);
  }
  x_ = x_.cwiseProduct(scale);
  const Eigen::Matrix<double, kSmall, 1> small = scale.head<kSmall>();
  p_ = small.asDiagonal() * p_ * small.asDiagonal();
  const bool was_steady = steadyState() && gain_dt_ > 0.0;
  model_ = m;
  WaveModel second = m;
  second.omega = m.second_omega;
  second.damping = m.second_damping;
  second.spread = 0.0;
  const Section s1 = section(m, m.heave_variance), s2 = section(second, m.second_variance);
  f_.setZero();
  qc_.setZero();
  out_.setZero();
  const int last = zeros_ + 2;  // the last state of a section (zeros + 3 states)
  f_.block<kSection, kSection>(0, 0) = s1.f;
  f_.block<kSection, kSection>(kSecond, kSecond) = s2.f;
  qc_(last, last) = s1.input;
  qc_(kSecond + last, kSecond + last) = s2.input;
  qc_(kBias, kBias) = m.bias_walk * m.bias_walk;
  out_.block<3, kSection>(0, 0) = s1.out;
  out_.block<3, kSection>(0, kSecond) = s2.out;
  // Back to one section from two: the time-varying filter starts from the
  // steady state it leaves.
  if (was_steady && !steadyState()) p_ = p_post_.topLeftCorner<kSmall, kSmall>();
  // The clone is z' at the last update as the new model's states give it
  // (a section that went took its part of z' with it).
  clone_ = heaveRate();
  phi_dt_ = gain_dt_ = -1.0;
}

void WaveKalman::discretise(double dt) {
  // F and Qc are block diagonal (the sections; the bias: F 0, Qc its walk),
  // so Phi and Qd are, section by section: two 6 x 6 exponentials (one
  // without a second section, whose block stays the identity) instead of a
  // 13 x 13 one, at every model change.
  phi_.setIdentity();
  qd_.setZero();
  const auto section_block = [this, dt](int at) {
    const Wave f = f_.block<kSection, kSection>(at, at);
    const Wave qc = qc_.block<kSection, kSection>(at, at);
    phi_.block<kSection, kSection>(at, at) = expm<Wave>(f * dt);
    // int_0^dt Phi(s) Qc Phi(s)^T ds to third order in dt.
    const Wave fq = f * qc;
    qd_.block<kSection, kSection>(at, at) =
        qc * dt + 0.5 * dt * dt * (fq + fq.transpose()) +
        (dt * dt * dt / 6.0) * (f * fq + (f * fq).transpose() + 2.0 * fq * f.transpose());
  };
  section_block(0);
  if (model_.second_variance > 0.0) section_block(kSecond);
  qd_(kBias, kBias) = qc_(kBias, kBias) * dt;
  r_ = model_.noise_density * model_.noise_density / dt;
  phi_dt_ = dt;
}

// The measurement: y, the mean of z'' + b over the dt since the previous
// update, is exactly (z'(t) - z'(t - dt)) / dt + b (up to the bias's walk
// within dt) whatever z'' does in between, so the previous z' is a state of
// the measurement: c = out1 x of the previous update, the clone.  The mean
// taken as the value of z'' at the end instead (the filter of sessions 5-7,
// one IMU sample per update) made the filter depend on its rate: the model's
// z'' has a white-driven part (relative degree 1 from u), which a 10 ms
// mean smooths, and on a sine between the two sections (1 m, 4 s) the heave
// error went from 1.17 cm at 800 Hz to 1.77 cm at 400 Hz and 4.99 cm at
// 100 Hz; with the clone it is 0.80 cm at every one of those rates
// (measured: a scratch run of WaveKalman alone).
void WaveKalman::solveGain(double dt) {
  // The filter on [x; c]: c_k = out1 x_(k-1), y = (out1 x - c) / dt + b + n.
  using Aug = Eigen::Matrix<double, kStates + 1, kStates + 1>;
  using AugVector = Eigen::Matrix<double, kStates + 1, 1>;
  const double r = model_.noise_density * model_.noise_density / dt;
  AugVector h = AugVector::Zero();
  h.head<kStates>() = out_.row(1).transpose() / dt;
  h(kBias) = 1.0;
  h(kStates) = -1.0 / dt;
  Aug p = Aug::Zero();
  if (model_.second_variance > 0.0) {
    Aug a = Aug::Zero(), q = Aug::Zero();
    a.topLeftCorner<kStates, kStates>() = phi_;
    a.block<1, kStates>(kStates, 0) = out_.row(1);
    q.topLeftCorner<kStates, kStates>() = qd_;
    p = doubling<kStates + 1>(a, q, h, r);
  } else {  // one section: the first section, the bias and the clone alone
    using SmallAug = Eigen::Matrix<double, kSmall + 1, kSmall + 1>;
    SmallAug a = SmallAug::Zero(), q = SmallAug::Zero();
    a.topLeftCorner<kSmall, kSmall>() = phi_.topLeftCorner<kSmall, kSmall>();
    a.block<1, kSmall>(kSmall, 0) = out_.block<1, kSmall>(1, 0);
    q.topLeftCorner<kSmall, kSmall>() = qd_.topLeftCorner<kSmall, kSmall>();
    Eigen::Matrix<double, kSmall + 1, 1> hs;
    hs.head<kSmall>() = h.head<kSmall>();
    hs(kSmall) = h(kStates);
    const SmallAug ps = doubling<kSmall + 1>(a, q, hs, r);
    p.topLeftCorner<kSmall, kSmall>() = ps.topLeftCorner<kSmall, kSmall>();
    p.block<kSmall, 1>(0, kStates) = ps.block<kSmall, 1>(0, kSmall);
    p.block<1, kSmall>(kStates, 0) = ps.block<1, kSmall>(kSmall, 0);
    p(kStates, kStates) = ps(kSmall, kSmall);
  }
  const AugVector ph = p * h;
  const AugVector k = ph / (h.dot(ph) + r);
  gain_ = k.head<kStates>();  // the clone's own update is never used: the next c is out1 x
  p_post_ = (p - k * ph.transpose()).topLeftCorner<kStates, kStates>();
  gain_dt_ = dt;
}

void WaveKalman::update(double dt, double y) {
  if (!(dt > 0.0) || !std::isfinite(y)) return;
  time_varying_ += dt;
  // IMU intervals arrive as floats: a relative change under 1e-6 keeps Phi.
  if (phi_dt_ <= 0.0 || std::abs(dt - phi_dt_) > 1e-6 * phi_dt_) discretise(dt);
  if (!steadyState()) {
    // One section: the time-varying filter on the first section, the bias
    // and the clone (see solveGain), its covariance built from the last
    // posterior's: c = out1 x there.
    // Phi is the section's block and 1 for the bias (qd_ likewise), and
    // z' = w0 x_(zeros + 1) is one state: the products are taken on those
    // blocks and that column (the full 7 x 7 products were most of a
    // time-varying step: a third of the filter's cost in a 60 s log).
    using SmallAug = Eigen::Matrix<double, kSmall + 1, kSmall + 1>;
    using SectionVector = Eigen::Matrix<double, kSection, 1>;
    const Wave phi = phi_.topLeftCorner<kSection, kSection>();
    const int rate = zeros_ + 1;  // the state z' is w0 times
    const double w0 = out_(1, rate);
    const Eigen::Matrix<double, kSmall, 1> po1 = p_.col(rate) * w0;
    SmallAug pa;
    // Phi P Phi^T on its upper triangle (it is symmetric), mirrored.
    const Wave phi_p = phi.lazyProduct(p_.topLeftCorner<kSection, kSection>());
    for (int j = 0; j < kSection; ++j)
      for (int i = 0; i <= j; ++i) pa(i, j) = pa(j, i) = phi_p.row(i).dot(phi.row(j)) + qd_(i, j);
    const SectionVector bias_column = phi * p_.block<kSection, 1>(0, kBias);
    pa.block<kSection, 1>(0, kBias) = bias_column;
    pa.block<1, kSection>(kBias, 0) = bias_column.transpose();
    pa(kBias, kBias) = p_(kBias, kBias) + qd_(kBias, kBias);
    pa.block<kSection, 1>(0, kSmall) = phi * po1.head<kSection>();
    pa(kBias, kSmall) = po1(kBias);
    pa.block<1, kSmall>(kSmall, 0) = pa.block<kSmall, 1>(0, kSmall).transpose();
    pa(kSmall, kSmall) = w0 * po1(rate);
    x_.head<kSection>() = phi * x_.head<kSection>();
    // h = (o1 / dt, 1, -1 / dt): three non-zero entries.
    const double inv_dt = 1.0 / dt;
    const Eigen::Matrix<double, kSmall + 1, 1> ph =
        pa.col(rate) * (w0 * inv_dt) + pa.col(kBias) - pa.col(kSmall) * inv_dt;
    const double hph = ph(rate) * (w0 * inv_dt) + ph(kBias) - ph(kSmall) * inv_dt;
    const Eigen::Matrix<double, kSmall + 1, 1> k = ph / (hph + r_);
    x_.head<kSmall>() += k.head<kSmall>() * (y - ((heaveRate() - clone_) / dt + x_(kBias)));
    p_ = (pa - k * ph.transpose()).topLeftCorner<kSmall, kSmall>();
    // Pair by pair: p_ = 0.5 (p_ + p_^T) would read elements it has already
    // overwritten (Eigen evaluates it in place: transpose aliasing).
    for (int i = 1; i < kSmall; ++i)
      for (int j = 0; j < i; ++j) p_(i, j) = p_(j, i) = 0.5 * (p_(i, j) + p_(j, i));
    clone_ = heaveRate();
    return;
  }
  // The gain is r-limited, so proportional to dt: within 10 % it is scaled,
  // not solved again.
  if (gain_dt_ <= 0.0 || std::abs(dt - gain_dt_) > 0.1 * gain_dt_) solveGain(dt);
  x_.head<kSection>() = phi_.block<kSection, kSection>(0, 0) * x_.head<kSection>();
  // Without a second section its states are zero (setModel's scale drops
  // them) and its block of Phi is the identity: nothing to propagate.
  if (model_.second_variance > 0.0)
    x_.segment<kSection>(kSecond) = phi_.block<kSection, kSection>(kSecond, kSecond) * x_.segment<kSection>(kSecond);
  // y = (z' - c) / dt + b.
  const double innovation = y - ((heaveRate() - clone_) / dt + x_(kBias));
  x_ += (dt == gain_dt_ ? innovation : innovation * dt / gain_dt_) * gain_;
  clone_ = heaveRate();
}

double WaveKalman::heaveSigma() const {
  if (!steadyState()) return std::sqrt(std::max(p_(zeros_, zeros_), 0.0));
  return std::sqrt(std::max((out_.row(0) * p_post_).dot(out_.row(0)), 0.0));
}

}  // namespace vn::nav
