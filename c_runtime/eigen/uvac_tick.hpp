// uvac Eigen harness: an independent C++17 re-implementation of the embedded tick
// (c_runtime/README.md, "The tick, in order"), templated on the scalar type.
//
// Written from the equations (docs/design.md, docs/controller.md), not from the
// generated C: kinematics J, J^-1 = blkdiag(R^T, T^-1) in closed form and d/dt J^-1 by hand
// (d/dt R^T = -S(omega) R^T; d/dt T^-1 = dT^-1/dphi phi_dot + dT^-1/dtheta theta_dot with
// [phi_dot theta_dot psi_dot] = T omega), m2c, D, g from the base parameters interpreted by
// NAME at construction (M_ij, DL_i or DL_ij, DQ_i, W_minus_B, xgW/ygW/zgW_minus_..B), the law
// (19)-(21), the adaptive law (27) rate = -t11 gamma .* (psi^T sigma_q) with psi evaluated
// column by column as h(theta) at the unit vectors, Euler + optional clamp (and the stop of a
// component sitting on a bound), the reference model (9) as an exact zero-order-hold step
// (exp(AT) - I per DOF by scaled Taylor series in double at construction, applied in increment
// form: [y; v]+ = [y; v] + (exp(AT) - I) [y; v], y = x_r - x_d'), the allocation
// T = W^-1 B_S^T (B_S W^-1 B_S^T)^-1 (B_S^-1 when square) computed in double from the thruster
// geometry (B columns [d; r x d]) at construction, direction-preserving saturation by one
// scale, command inversion (quadratic closed form; polynomial by a fixed number of bisection
// halvings in S, down to the resolution of S, then two Newton steps kept in the bracket),
// V and L with theta_hat as the truth, faults, flags, safe output "zero"/"hold", bumpless
// restart. Where c_runtime/README.md leaves a choice it follows the C loop / the oracle:
// FLAG_RECOVERED also on the very first valid tick; range and pitch are checked only for finite
// eta, nu; a faulted tick outputs tau = 0, tau_achieved = B f, V = L = |sigma| = wrench error
// = 0, scale = 1.
//
//   using Tick = uvac::eigen::Tick<double, 37, 8>;   // S, NB base parameters, NT thrusters
//   Tick tick(vehicle, config);                      // uvac::eigen::Vehicle, LoopConfig
//   Tick::Output out;
//   unsigned flags = tick.step(eta, nu, x_d, out);   // Eigen::Matrix<S, 6, 1> inputs
//
// S: double, float, or the fixed-point uvac::Q64 / uvac::Q32 of fixed_point.hpp (included when
// present, UVAC_EIGEN_HAVE_FIXED). What S must provide: construction from double and int,
// explicit conversion to double, + - * / unary -, compound assignment, < <= > >= ==, and by
// ADL abs, sqrt, sin, cos, floor, isfinite; Eigen::NumTraits<S>. Eigen features used in S:
// fixed-size Matrix (3x3, 6x1, 6x6, 6xNB, NBx1, NTx1, NTx6, 6xNT), comma initialisers,
// Zero()/setZero(), fixed blocks (topLeftCorner<3,3> etc., head<3>, tail<3>, col), transpose,
// matrix-matrix (3x3) and matrix-vector products (incl. (6xNB)^T x 6), scalar * matrix, sums,
// cwiseProduct, dot, squaredNorm, coefficient access. No decomposition and no Eigen maths
// function runs in S (LDLT / FullPivLU / cwiseAbs only in double at construction).
//
// Range recorder: every signal the tick computes (Signal, signal_name()) has its min / max
// recorded as doubles, per instance, plus counts of non-finite values and of fixed-point
// overflows attributed to the signal being recorded when the overflow counter grew. Constants
// are converted once and listed by constants() (exact vs stored value, saturation), so a
// fixed-point format can be sized and its failures located.
//
// Header only; no global state (the fixed-point overflow counter is fixed_point.hpp's
// thread_local). Units SI, angles rad; eta NED pose, nu body velocity (docs/design.md, "Conventions").
#ifndef UVAC_EIGEN_TICK_HPP
#define UVAC_EIGEN_TICK_HPP

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__has_include)
#if __has_include("fixed_point.hpp")
#include "fixed_point.hpp"
#define UVAC_EIGEN_HAVE_FIXED 1
#endif
#endif
#ifndef UVAC_EIGEN_HAVE_FIXED
#define UVAC_EIGEN_HAVE_FIXED 0
#endif

namespace uvac {
namespace eigen {

// ------------------------------------------------------------------------------------------
// Flags and loop configuration (c_runtime/README.md, "Flags")
// ------------------------------------------------------------------------------------------

// the flag bits come from the generated vehicle header (the manifest's "loop" section), which
// defines them before it includes this file: one definition for C, manifest and witnesses
#ifndef UVAC_EIGEN_FAULT_INPUT
#error "include the generated uvac_eigen_vehicle.hpp, which defines the flag bits, not this file"
#endif
constexpr unsigned FAULT_INPUT = UVAC_EIGEN_FAULT_INPUT;          // eta or nu has NaN/Inf
constexpr unsigned FAULT_RANGE = UVAC_EIGEN_FAULT_RANGE;          // a position or speed beyond the limits
constexpr unsigned FAULT_PITCH = UVAC_EIGEN_FAULT_PITCH;          // pitch within pitch_margin of +-90 deg
constexpr unsigned FAULT_SETPOINT = UVAC_EIGEN_FAULT_SETPOINT;    // x_d has NaN/Inf
constexpr unsigned FAULT_INTERNAL = UVAC_EIGEN_FAULT_INTERNAL;    // a non-finite intermediate
constexpr unsigned FAULT_MASK = 0xFFu;
constexpr unsigned FLAG_SATURATED = UVAC_EIGEN_FLAG_SATURATED;    // thrusts scaled to the limits (s < 1)
constexpr unsigned FLAG_SAFE_OUTPUT = UVAC_EIGEN_FLAG_SAFE_OUTPUT; // the output is the safe output
constexpr unsigned FLAG_RECOVERED = UVAC_EIGEN_FLAG_RECOVERED;    // the reference was (re)started at this tick
constexpr unsigned FLAG_DIAGNOSTICS_SKIPPED = UVAC_EIGEN_FLAG_DIAGNOSTICS_SKIPPED;  // V, L, ... not computed

constexpr int SAFE_ZERO = 0;  // safe output: all thrusts and commands 0
constexpr int SAFE_HOLD = 1;  // safe output: the last valid thrusts and commands

// ------------------------------------------------------------------------------------------
// Vehicle description (plain doubles, filled by the shim from the manifest)
// ------------------------------------------------------------------------------------------

struct ThrustModel {
  enum Kind { QUADRATIC = 0, POLYNOMIAL = 1 };
  Kind kind = QUADRATIC;
  double K = 0.0;                    // quadratic: F = K |n| n
  std::vector<int> powers;           // polynomial: F = sum_k c_k n^p_k, strictly increasing
  std::vector<double> coefficients;  //   on [n_min, n_max]
  double n_min = -1.0, n_max = 1.0;  // command range
};

struct Thruster {
  std::array<double, 3> position{};   // r [m], body frame
  std::array<double, 3> direction{};  // unit d of positive thrust, body frame
  double thrust_min = 0.0, thrust_max = 0.0;  // [N], thrust_min <= 0 <= thrust_max
  ThrustModel model;
};

struct BaseParameter {
  std::string name;  // M_ij (i <= j), DL_i or DL_ij, DQ_i, W_minus_B, xgW_minus_xbB, ...
  double nominal = 0.0, gamma = 0.0, lower = 0.0, upper = 0.0;
};

struct Vehicle {
  std::string name;
  double period = 0.0;               // T [s]
  double t11 = 0.0, q1 = 0.0;        // T11 = t11 I, Q1 = q1 I
  std::array<double, 6> T12{}, r{}, q2{}, omega{}, zeta{};  // diagonals
  std::array<double, 36> K{};        // K (row-major) of V = 1/2 sigma_q' M sigma_q + 1/2 e' K e
  bool projection = false;           // clamp theta_hat to [lower, upper] (and stop on a bound)
  std::vector<BaseParameter> theta_b;
  std::vector<int> controlled_dofs;  // 0..5 (surge .. yaw)
  std::vector<double> weights;       // W = diag(weights) of the allocation
  std::vector<Thruster> thrusters;
  // attitude = "quaternion" (uvac_tick_quaternion.hpp): ||q|^2 - 1| beyond it is a fault
  std::string attitude = "euler";
  double quaternion_tolerance = 0.0;
};

struct LoopConfig {
  double pitch_margin = 0.17453292519943295;  // rad (10 deg)
  double max_position = 1000.0;               // m
  double max_linear_speed = 5.0;              // m/s
  double max_angular_speed = 5.0;             // rad/s
  int safe_output = SAFE_ZERO;
  int adaptive = 1;
  int start_at_setpoint = 0;
  int diagnostics_every = 1;       // V, L, |sigma|, wrench error every k-th tick; 0: never
  int anti_windup = 2;             // 0 off, 1 scale, 2 freeze (the C loop's UVAC_WINDUP_*)
  std::vector<double> theta_hat0;  // empty: the nominal theta_b
};

// "field: rule" of a configure() error code (the C loop's codes, config_error()).
inline const char* config_error(int code) {
  static const char* const text[] = {
      "ok",
      "pitch_margin: must be finite, > 0 and < pi/2 rad",
      "max_position: must be finite and > 0 m",
      "max_linear_speed: must be finite and > 0 m/s",
      "max_angular_speed: must be finite and > 0 rad/s",
      "safe_output: must be SAFE_ZERO or SAFE_HOLD",
      "adaptive: must be 0 or 1",
      "start_at_setpoint: must be 0 or 1",
      "theta_hat0: must be finite (and have one entry per base parameter)",
      "diagnostics_every: must be >= 0",
      "anti_windup: must be UVAC_WINDUP_OFF, UVAC_WINDUP_SCALE or UVAC_WINDUP_FREEZE",
  };
  int k = -code;
  return k >= 0 && k < static_cast<int>(sizeof text / sizeof text[0]) ? text[k]
                                                                       : "unknown error code";
}

// ------------------------------------------------------------------------------------------
// Scalar traits: conversions, overflow counter, precision (specialised for uvac::Fixed)
// ------------------------------------------------------------------------------------------

template <class S>
struct ScalarTraits {
  static constexpr bool is_fixed = false;
  static S from_double(double x) { return static_cast<S>(x); }
  static double to_double(const S& x) { return static_cast<double>(x); }
  static long long overflows() { return 0; }
  static void reset_overflows() {}
  static double epsilon() { return static_cast<double>(std::numeric_limits<S>::epsilon()); }
  static const char* name() { return "floating point"; }
  static S atan2(const S& y, const S& x) { return std::atan2(y, x); }
};

#if UVAC_EIGEN_HAVE_FIXED
template <class Raw, class Wide, int Frac>
struct ScalarTraits<uvac::Fixed<Raw, Wide, Frac>> {
  using S = uvac::Fixed<Raw, Wide, Frac>;
  static constexpr bool is_fixed = true;
  static S from_double(double x) { return S(x); }
  static double to_double(const S& x) { return static_cast<double>(x); }
  static long long overflows() { return static_cast<long long>(uvac::fixed_overflows()); }
  static void reset_overflows() { uvac::reset_fixed_overflows(); }
  static double epsilon() { return std::ldexp(1.0, -Frac); }
  static const char* name() { return "fixed point"; }
  // fixed_point.hpp has no atan2: for y >= 0, x >= 0 (the quaternion variant's rotation
  // vector, atan2(|eps|, eta)), halve the angle five times (atan2(y, x) = 2 atan2(y, x + |(x, y)|),
  // so t = y / x <= tan(pi / 64) = 0.049) and sum atan's series to t^11 (error < t^13 / 13,
  // 1e-18, far below an LSB); only + - * / and sqrt, as an FPU-less target would do it.
  static S atan2(const S& y, const S& x) {
    if (y == S(0)) return S(0);
    S xx = x;
    for (int k = 0; k < 5; ++k) xx = xx + sqrt(xx * xx + y * y);
    const S t = y / xx, t2 = t * t;
    S acc = S(0);
    for (int j = 5; j >= 0; --j) acc = S(j % 2 ? -1.0 : 1.0) / S(2 * j + 1) + t2 * acc;
    return S(32) * (t * acc);
  }
};
#endif

// ------------------------------------------------------------------------------------------
// Range recorder: min / max (as doubles) of every signal the tick computes, per instance
// ------------------------------------------------------------------------------------------

#define UVAC_EIGEN_SIGNALS(X)                                                                   \
  X(eta) X(nu) X(x_d) X(x_d_wrapped) X(x_r) X(xr_dot) X(xr_ddot) X(trig) X(R) X(T_inv)         \
  X(euler_rates) X(J) X(J_inv) X(J_inv_dot) X(e) X(e_dot) X(sigma) X(sigma_q) X(w) X(s_q)       \
  X(s_q_dot) X(theta_hat) X(M) X(M_s_dot) X(m2c_a) X(C) X(C_s) X(D) X(D_s) X(g) X(h) X(u_star)  \
  X(tau) X(psi) X(psi_T_sigma_q) X(rate) X(theta_hat_next) X(f) X(saturation_ratio) X(scale)   \
  X(f_sat) X(tau_achieved) X(wrench_error) X(thrust_eval) X(n) X(thrust_residual) X(sigma_M)   \
  X(V) X(L) X(sigma_norm)

enum Signal : int {
#define UVAC_EIGEN_ENUM(name) SIG_##name,
  UVAC_EIGEN_SIGNALS(UVAC_EIGEN_ENUM)
#undef UVAC_EIGEN_ENUM
      N_SIGNALS
};

inline const char* signal_name(int i) {
  static const char* const names[] = {
#define UVAC_EIGEN_NAME(name) #name,
      UVAC_EIGEN_SIGNALS(UVAC_EIGEN_NAME)
#undef UVAC_EIGEN_NAME
  };
  return i >= 0 && i < N_SIGNALS ? names[i] : nullptr;
}

template <class S>
class RangeRecorder {
 public:
  RangeRecorder() { reset(); }

  void reset() {
    min_.fill(std::numeric_limits<double>::infinity());
    max_.fill(-std::numeric_limits<double>::infinity());
    count_.fill(0);
    nonfinite_.fill(0);
    overflows_.fill(0);
    last_overflows_ = ScalarTraits<S>::overflows();
  }

  // Overflows of the fixed-point type since the previous record() go to this signal.
  // (A counter below the last value seen was reset in between: all of it is new.)
  void attribute_overflows(int sig) {
    long long now = ScalarTraits<S>::overflows();
    if (now < last_overflows_) last_overflows_ = 0;
    if (now > last_overflows_) overflows_[sig] += now - last_overflows_;
    last_overflows_ = now;
  }

#if defined(UVAC_TICK_NO_RECORDER)
  // Compiled out (make bench: the hand-written tick as a C++ engineer would ship it).
  void record(int, const S&) {}
  template <class Derived>
  void record(int, const Eigen::MatrixBase<Derived>&) {}
#else
  void record(int sig, const S& x) {
    attribute_overflows(sig);
    if (enabled) add(sig, ScalarTraits<S>::to_double(x));
  }

  template <class Derived>
  void record(int sig, const Eigen::MatrixBase<Derived>& m) {
    attribute_overflows(sig);
    if (!enabled) return;
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) add(sig, ScalarTraits<S>::to_double(m(i, j)));
  }
#endif

  // The counter was reset or moved outside the tick: start attributing from its value now.
  void resync() { last_overflows_ = ScalarTraits<S>::overflows(); }

  double min(int sig) const { return min_[sig]; }
  double max(int sig) const { return max_[sig]; }
  long long count(int sig) const { return count_[sig]; }          // finite values recorded
  long long nonfinite(int sig) const { return nonfinite_[sig]; }  // NaN/Inf values seen
  long long overflows(int sig) const { return overflows_[sig]; }  // fixed-point overflows

  bool enabled = true;

 private:
  void add(int sig, double v) {
    if (!std::isfinite(v)) {
      ++nonfinite_[sig];
      return;
    }
    if (v < min_[sig]) min_[sig] = v;
    if (v > max_[sig]) max_[sig] = v;
    ++count_[sig];
  }

  std::array<double, N_SIGNALS> min_, max_;
  std::array<long long, N_SIGNALS> count_, nonfinite_, overflows_;
  long long last_overflows_ = 0;
};

// ------------------------------------------------------------------------------------------
// Construction-time helpers in double
// ------------------------------------------------------------------------------------------

namespace detail {

// exp(A) - I of the 2x2 reference-model matrix A = [0 1; -w^2 -2 zeta w] T, without the
// cancellation of forming exp(A) first: with phi1(X) = sum_k X^k / (k+1)! (Taylor, 30 terms at
// ||X|| <= 1/2, below double rounding) and X = A / 2^s,
//   exp(A) - I = X phi1(X) =: E_0,   exp(2X) - I = E (E + 2 I)   (squaring, s times).
inline Eigen::Matrix2d expm2_minus_identity(const Eigen::Matrix2d& A) {
  double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  while (norm > 0.5) {
    norm *= 0.5;
    ++s;
  }
  const Eigen::Matrix2d X = A * std::ldexp(1.0, -s);
  Eigen::Matrix2d phi1 = Eigen::Matrix2d::Identity(), term = Eigen::Matrix2d::Identity();
  for (int k = 1; k <= 30; ++k) {
    term = (term * X / static_cast<double>(k + 1)).eval();
    phi1 += term;
  }
  Eigen::Matrix2d E = X * phi1;
  for (int k = 0; k < s; ++k) E = (E * (E + 2.0 * Eigen::Matrix2d::Identity())).eval();
  return E;
}

// Parsed base-parameter name: where theta_b[k] goes.
struct BaseSlot {
  enum Kind { MASS, DL, DQ, RESTORING, BIAS } kind;
  int i, j;  // 0-based row/col (MASS, DL), DOF (DQ), 0..3 (RESTORING: W-B, X, Y, Z), 0..5 (BIAS)
};

inline bool digit16(char c) { return c >= '1' && c <= '6'; }

inline BaseSlot parse_base_name(const std::string& n) {
  static const char* const restoring[] = {"W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB",
                                          "zgW_minus_zbB"};
  // the bias: a force along north, east, down and a moment about the body axes
  static const char* const bias[] = {"b_north", "b_east", "b_down", "b_K", "b_M", "b_N"};
  for (int a = 0; a < 4; ++a)
    if (n == restoring[a]) return {BaseSlot::RESTORING, a, 0};
  for (int a = 0; a < 6; ++a)
    if (n == bias[a]) return {BaseSlot::BIAS, a, 0};
  if (n.size() == 4 && n.compare(0, 2, "M_") == 0 && digit16(n[2]) && digit16(n[3])) {
    int i = n[2] - '1', j = n[3] - '1';
    if (i <= j) return {BaseSlot::MASS, i, j};
  }
  if (n.size() == 4 && n.compare(0, 3, "DL_") == 0 && digit16(n[3]))
    return {BaseSlot::DL, n[3] - '1', n[3] - '1'};
  if (n.size() == 5 && n.compare(0, 3, "DL_") == 0 && digit16(n[3]) && digit16(n[4]))
    return {BaseSlot::DL, n[3] - '1', n[4] - '1'};
  if (n.size() == 4 && n.compare(0, 3, "DQ_") == 0 && digit16(n[3]))
    return {BaseSlot::DQ, n[3] - '1', 0};
  throw std::invalid_argument("theta_b: unknown base parameter name '" + n +
                              "' (expected M_ij with i <= j, DL_i or DL_ij, DQ_i, W_minus_B, "
                              "xgW_minus_xbB, ygW_minus_ybB, zgW_minus_zbB, b_north, b_east, "
                              "b_down, b_K, b_M, b_N)");
}

}  // namespace detail

// ------------------------------------------------------------------------------------------
// The tick
// ------------------------------------------------------------------------------------------

// A constant of the tick as converted to the scalar (see Tick::constants()).
struct ConstantRecord {
  std::string name;
  double exact;   // the double it was computed as
  double stored;  // its value in S
  bool overflow;  // the conversion saturated (fixed point)
};

template <class S, int NB, int NT>
class Tick {
 public:
  using Traits = ScalarTraits<S>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  using V6 = Eigen::Matrix<S, 6, 1>;
  using M6 = Eigen::Matrix<S, 6, 6>;
  using VB = Eigen::Matrix<S, NB, 1>;
  using VT = Eigen::Matrix<S, NT, 1>;
  using Psi = Eigen::Matrix<S, 6, NB>;
  using Alloc = Eigen::Matrix<S, NT, 6>;  // f = T tau (zero columns for uncontrolled DOFs)
  using BMat = Eigen::Matrix<S, 6, NT>;   // tau = B f
  static constexpr int POSE = 6;          // numbers in eta, x_d, x_r: [p; phi theta psi]
  using Pose = V6;

  // Decoded base parameters: M = M_RB + M_A (symmetric), D_L, d_Q, restoring terms.
  struct Params {
    M6 M;
    M6 DL;
    V6 dQ;
    S W_minus_B;
    V3 rW;  // x_g W - x_b B, y_g W - y_b B, z_g W - z_b B
    V6 bias;  // b: force along north, east, down; moment about the body axes (zero when absent)
  };

  struct Kinematics {
    M3 R, T_inv;
    V3 euler_rates;  // [phi_dot theta_dot psi_dot] = T(phi, theta) omega
    M6 J, J_inv, J_inv_dot;
  };

  // Everything the law computes (intermediates kept for the recorder and for tests).
  struct Law {
    Kinematics kin;
    V6 e, e_dot, sigma, sigma_q, w, s_q, s_q_dot, M_s_dot, C_s, D_s, g, h, u_star, tau;
    M6 C, D;
  };

  struct Output {
    V6 tau, tau_achieved;
    VT f, n;
    S V, L, sigma_norm, wrench_error, scale;
    unsigned flags = 0;
  };

  explicit Tick(const Vehicle& v, const LoopConfig& config = LoopConfig()) : vehicle_(v) {
    build_constants();
    int rc = configure(config);
    if (rc != 0) throw std::invalid_argument(config_error(rc));
  }

  // Validate and apply a loop config, reset the state (the C loop's init()). Returns 0 or the
  // C loop's negative error code (config_error()); the state is then untouched.
  int configure(const LoopConfig& c) {
    const double half_pi = 1.5707963267948966;
    if (!(std::isfinite(c.pitch_margin) && c.pitch_margin > 0 && c.pitch_margin < half_pi))
      return -1;
    if (!(std::isfinite(c.max_position) && c.max_position > 0)) return -2;
    if (!(std::isfinite(c.max_linear_speed) && c.max_linear_speed > 0)) return -3;
    if (!(std::isfinite(c.max_angular_speed) && c.max_angular_speed > 0)) return -4;
    if (c.safe_output != SAFE_ZERO && c.safe_output != SAFE_HOLD) return -5;
    if (c.adaptive != 0 && c.adaptive != 1) return -6;
    if (c.start_at_setpoint != 0 && c.start_at_setpoint != 1) return -7;
    if (!c.theta_hat0.empty()) {
      if (c.theta_hat0.size() != static_cast<size_t>(NB)) return -8;
      for (int k = 0; k < NB; ++k)
        if (!std::isfinite(c.theta_hat0[k])) return -8;
    }
    if (c.diagnostics_every < 0) return -9;
    if (c.anti_windup < 0 || c.anti_windup > 2) return -10;
    config_ = c;
    using std::sin;
    config_constants_.clear();
    pitch_margin_ = cst(c.pitch_margin, "config.pitch_margin", &config_constants_);
    sin_pitch_margin_ = sin(pitch_margin_);
    max_position_ = cst(c.max_position, "config.max_position", &config_constants_);
    max_linear_speed_ = cst(c.max_linear_speed, "config.max_linear_speed", &config_constants_);
    max_angular_speed_ =
        cst(c.max_angular_speed, "config.max_angular_speed", &config_constants_);
    for (int k = 0; k < NB; ++k)
      theta_hat0_[k] = cst(c.theta_hat0.empty() ? vehicle_.theta_b[k].nominal : c.theta_hat0[k],
                           "config.theta_hat0[" + vehicle_.theta_b[k].name + "]",
                           &config_constants_);
    reset();
    rec_.resync();  // conversion overflows of constants are reported by constants(), not here
    return 0;
  }

  // Back to the initial state of the current config (not started, theta_hat0).
  void reset() {
    x_r_.setZero();
    xr_dot_.setZero();
    xr_ddot_.setZero();
    theta_hat_ = theta_hat0_;
    f_last_.setZero();
    n_last_.setZero();
    started_ = false;
    faulted_ = false;
    ticks_ = 0;
  }

  // One control tick (c_runtime/README.md, "The tick, in order"). Returns out.flags.
  unsigned step(const V6& eta, const V6& nu, const V6& x_d, Output& out) {
    using std::isfinite;
    using std::sqrt;
    ++ticks_;

    // 1. input checks
    unsigned flags = check_inputs(eta, nu, x_d);
    if (flags) return safe_output(out, flags);
    rec_.record(SIG_eta, eta);
    rec_.record(SIG_nu, nu);
    rec_.record(SIG_x_d, x_d);

    // 2. reference model (9): (re)start bumplessly, else one exact ZOH step
    V6 x_r, xr_dot, xr_ddot;
    if (!started_ || faulted_) {
      x_r = (!started_ && config_.start_at_setpoint) ? x_d : eta;
      xr_dot.setZero();
      V6 xdw = wrap_setpoint(x_r, x_d);
      for (int i = 0; i < 6; ++i) xr_ddot[i] = w2_[i] * (xdw[i] - x_r[i]);
      flags |= FLAG_RECOVERED;
    } else {
      reference_step(x_r_, xr_dot_, x_d, x_r, xr_dot, xr_ddot);
    }
    rec_.record(SIG_x_r, x_r);
    rec_.record(SIG_xr_dot, xr_dot);
    rec_.record(SIG_xr_ddot, xr_ddot);

    // 3. control law (19)-(21) with the estimates of this tick
    rec_.record(SIG_theta_hat, theta_hat_);
    Params P = decode(theta_hat_);
    Law law;
    control_law(eta, nu, x_r, xr_dot, xr_ddot, P, law);

    // 4.-9. adaptation, allocation, saturation, commands, guard, diagnostics (finish())
    VB rate = VB::Zero();
    if (config_.adaptive) rate = adaptation_rate(eta, nu, law);
    if (!finish(law, P, rate, flags, out)) return out.flags;
    x_r_ = x_r;
    xr_dot_ = xr_dot;
    xr_ddot_ = xr_ddot;
    return out.flags;
  }

  // Steps 4-9 of the tick and the commit of everything but the reference (the caller's, on
  // true): shared by the Euler tick and the quaternion one (uvac_tick_quaternion.hpp).
  // `rate` is the adaptive law's (read only when adaptive). False: a faulted tick, out is the
  // safe output.
  bool finish(const Law& law, const Params& P, const VB& rate, unsigned flags, Output& out) {
    using std::sqrt;
    // 5. allocation (22) over the controlled DOFs
    VT f = T_alloc_ * law.tau;
    rec_.record(SIG_f, f);

    // 6. direction-preserving saturation
    S scale = saturation_scale(f);
    bool saturated = scale < one_;
    VT f_sat = scale * f;
    rec_.record(SIG_f_sat, f_sat);
    V6 achieved = B_ * f_sat;
    rec_.record(SIG_tau_achieved, achieved);

    // 6. adaptation (27) after the allocation: on a tick the thrusters did not deliver tau the
    // rate is scaled by k (anti_windup: 0 freeze, the delivered fraction <tau_a, tau>_S / |tau_S|^2
    // in [0, 1] scale, 1 off), then explicit Euler over the period and the projection clamp
    VB theta_next = theta_hat_;
    if (config_.adaptive) {
      S k = one_;
      if (saturated && config_.anti_windup != 0) {
        S num = zero_, den = zero_;
        for (int d : vehicle_.controlled_dofs) {
          num += achieved[d] * law.tau[d];
          den += law.tau[d] * law.tau[d];
        }
        k = config_.anti_windup == 2 ? zero_ : den > zero_ ? S(num / den) : one_;
        if (k < zero_) k = zero_;
        if (k > one_) k = one_;
      }
      for (int j = 0; j < NB; ++j) {
        theta_next[j] += period_ * (k * rate[j]);
        if (vehicle_.projection) {
          if (theta_next[j] < lower_[j]) theta_next[j] = lower_[j];
          if (theta_next[j] > upper_[j]) theta_next[j] = upper_[j];
        }
      }
      rec_.record(SIG_theta_hat_next, theta_next);
    }

    // 7. command inversion, clamp to the command range
    VT n;
    for (int i = 0; i < NT; ++i) {
      n[i] = command(i, f_sat[i]);
      if (n[i] < n_min_[i]) n[i] = n_min_[i];
      if (n[i] > n_max_[i]) n[i] = n_max_[i];
    }
    rec_.record(SIG_n, n);

    // 9. guard before anything leaves the tick
    if (!all_finite(law.tau) || !all_finite(theta_next) || !all_finite(f) ||
        !all_finite(f_sat) || !all_finite(n)) {
      safe_output(out, FAULT_INTERNAL);
      return false;
    }

    // 8. diagnostics (the estimate stands in for the truth) at every diagnostics_every-th tick
    S V = zero_, L = zero_, sigma_norm = zero_, wrench_error = zero_;
    const int every = config_.diagnostics_every;
    if (every > 0 && ticks_ % static_cast<unsigned long>(every) == 0) {
      lyapunov(law, P, V, L);
      sigma_norm = sqrt(S(law.sigma.squaredNorm()));
      rec_.record(SIG_sigma_norm, sigma_norm);
      S e2 = zero_;
      for (int k : vehicle_.controlled_dofs) {
        S d = law.tau[k] - achieved[k];
        e2 += d * d;
      }
      wrench_error = sqrt(e2);
      rec_.record(SIG_wrench_error, wrench_error);
    } else {
      flags |= FLAG_DIAGNOSTICS_SKIPPED;
    }

    // commit (the reference: the caller)
    theta_hat_ = theta_next;
    f_last_ = f_sat;
    n_last_ = n;
    started_ = true;
    faulted_ = false;

    out.tau = law.tau;
    out.tau_achieved = achieved;
    out.f = f_sat;
    out.n = n;
    out.V = V;
    out.L = L;
    out.sigma_norm = sigma_norm;
    out.wrench_error = wrench_error;
    out.scale = scale;
    out.flags = flags | (saturated ? FLAG_SATURATED : 0u);
    return true;
  }

  // -- building blocks (public for tests) ---------------------------------------------------

  // Smallest signed angle in (-pi, pi]: a + 2 pi floor((pi - a) / (2 pi)).
  S ssa(const S& a) const {
    using std::floor;
    return a + two_pi_ * floor((pi_ - a) / two_pi_);
  }

  // x_d with its yaw moved to x_r[5] + ssa(x_d[5] - x_r[5]) (the reference turns the short way)
  V6 wrap_setpoint(const V6& x_r, const V6& x_d) {
    V6 out = x_d;
    out[5] = x_r[5] + ssa(x_d[5] - x_r[5]);
    rec_.record(SIG_x_d_wrapped, out);
    return out;
  }

  // One exact ZOH step of (9) per DOF for y = x_r - x_d': [y; v]+ = Phi [y; v], evaluated in
  // increment form with D = Phi - I stored: [y; v]+ = [y; v] + D [y; v]. D keeps full relative
  // precision where Phi ~ I (1 - Phi11 ~ w^2 T^2 / 2 = 4.5e-6 for the shipped specs), which
  // matters in float and fixed point; x_r+ = x_r + dy (x_d' enters only through y).
  void reference_step(const V6& x_r, const V6& xr_dot, const V6& x_d, V6& x_next, V6& v_next,
                      V6& a_next) {
    V6 xdw = wrap_setpoint(x_r, x_d);
    for (int i = 0; i < 6; ++i) {
      const S y = x_r[i] - xdw[i];
      const S dy = d11_[i] * y + phi12_[i] * xr_dot[i];
      const S dv = phi21_[i] * y + d22_[i] * xr_dot[i];
      x_next[i] = x_r[i] + dy;
      v_next[i] = xr_dot[i] + dv;
      a_next[i] = -(w2_[i] * (y + dy)) - c2_[i] * v_next[i];
    }
  }

  // J(eta), J^-1(eta) = blkdiag(R^T, T^-1) in closed form, and d/dt J^-1 along eta_dot = J nu:
  // d/dt R^T = -S(omega) R^T, d/dt T^-1 = dT^-1/dphi phi_dot + dT^-1/dtheta theta_dot.
  void kinematics(const V6& eta, const V6& nu, Kinematics& k) {
    using std::cos;
    using std::sin;
    const S cphi = cos(eta[3]), sphi = sin(eta[3]);
    const S cth = cos(eta[4]), sth = sin(eta[4]);
    const S cpsi = cos(eta[5]), spsi = sin(eta[5]);
    Eigen::Matrix<S, 6, 1> trig;
    trig << cphi, sphi, cth, sth, cpsi, spsi;
    rec_.record(SIG_trig, trig);
    const S tth = sth / cth;
    M3& R = k.R;
    R(0, 0) = cpsi * cth;
    R(0, 1) = -spsi * cphi + cpsi * sth * sphi;
    R(0, 2) = spsi * sphi + cpsi * cphi * sth;
    R(1, 0) = spsi * cth;
    R(1, 1) = cpsi * cphi + sphi * sth * spsi;
    R(1, 2) = -cpsi * sphi + sth * spsi * cphi;
    R(2, 0) = -sth;
    R(2, 1) = cth * sphi;
    R(2, 2) = cth * cphi;
    M3 T;
    T << one_, sphi * tth, cphi * tth, zero_, cphi, -sphi, zero_, sphi / cth, cphi / cth;
    M3& Ti = k.T_inv;
    Ti << one_, zero_, -sth, zero_, cphi, cth * sphi, zero_, -sphi, cth * cphi;
    rec_.record(SIG_R, R);
    rec_.record(SIG_T_inv, Ti);

    k.J.setZero();
    k.J.template topLeftCorner<3, 3>() = R;
    k.J.template bottomRightCorner<3, 3>() = T;
    k.J_inv.setZero();
    k.J_inv.template topLeftCorner<3, 3>() = R.transpose();
    k.J_inv.template bottomRightCorner<3, 3>() = Ti;

    const S p = nu[3], q = nu[4], r = nu[5];
    const S phi_dot = p + sphi * tth * q + cphi * tth * r;
    const S theta_dot = cphi * q - sphi * r;
    const S psi_dot = sphi / cth * q + cphi / cth * r;
    k.euler_rates << phi_dot, theta_dot, psi_dot;
    rec_.record(SIG_euler_rates, k.euler_rates);
    M3 dTi_dphi, dTi_dtheta;
    dTi_dphi << zero_, zero_, zero_, zero_, -sphi, cth * cphi, zero_, -cphi, -cth * sphi;
    dTi_dtheta << zero_, zero_, -cth, zero_, zero_, -sth * sphi, zero_, zero_, -sth * cphi;
    k.J_inv_dot.setZero();
    k.J_inv_dot.template topLeftCorner<3, 3>() = -(skew(V3(p, q, r)) * R.transpose());
    k.J_inv_dot.template bottomRightCorner<3, 3>() = dTi_dphi * phi_dot + dTi_dtheta * theta_dot;
    rec_.record(SIG_J, k.J);
    rec_.record(SIG_J_inv, k.J_inv);
    rec_.record(SIG_J_inv_dot, k.J_inv_dot);
  }

  static M3 skew(const V3& a) {
    M3 S_;
    const S z = S(0);
    S_ << z, -a[2], a[1], a[2], z, -a[0], -a[1], a[0], z;
    return S_;
  }

  // C(nu) = m2c(M, nu) (Fossen 2011, Theorem 3.2) for a symmetric M:
  // a = M11 nu1 + M12 nu2, b = M21 nu1 + M22 nu2, C = [0, -S(a); -S(a), -S(b)].
  M6 m2c(const M6& M, const V6& nu, bool record = false) {
    const V3 nu1 = nu.template head<3>(), nu2 = nu.template tail<3>();
    V3 a = M.template topLeftCorner<3, 3>() * nu1 + M.template topRightCorner<3, 3>() * nu2;
    V3 b = M.template bottomLeftCorner<3, 3>() * nu1 + M.template bottomRightCorner<3, 3>() * nu2;
    if (record) {
      Eigen::Matrix<S, 6, 1> ab;
      ab << a, b;
      rec_.record(SIG_m2c_a, ab);
    }
    M6 C = M6::Zero();
    const M3 Sa = skew(a);
    C.template topRightCorner<3, 3>() = -Sa;
    C.template bottomLeftCorner<3, 3>() = -Sa;
    C.template bottomRightCorner<3, 3>() = -skew(b);
    return C;
  }

  // D(nu) = D_L + diag(d_Q .* |nu|)
  static M6 damping(const Params& P, const V6& nu) {
    using std::abs;
    M6 D = P.DL;
    for (int i = 0; i < 6; ++i) D(i, i) += P.dQ[i] * abs(nu[i]);
    return D;
  }

  // g(eta): Fossen's gvect with W - B and r_g W - r_b B = (X, Y, Z)
  static V6 restoring(const Params& P, const S& cphi, const S& sphi, const S& cth,
                      const S& sth) {
    const S X = P.rW[0], Y = P.rW[1], Z = P.rW[2], WB = P.W_minus_B;
    V6 g;
    g << WB * sth, -(WB * cth * sphi), -(WB * cth * cphi), -Y * cth * cphi + Z * cth * sphi,
        Z * sth + X * cth * cphi, -X * cth * sphi - Y * sth;
    return g;
  }

  // theta_b -> (M, D_L, d_Q, restoring) through the name layout parsed at construction
  Params decode(const VB& th) const {
    Params P;
    P.M.setZero();
    P.DL.setZero();
    P.dQ.setZero();
    P.W_minus_B = zero_;
    P.rW.setZero();
    P.bias.setZero();
    for (int k = 0; k < NB; ++k) {
      const detail::BaseSlot& s = slots_[k];
      switch (s.kind) {
        case detail::BaseSlot::MASS:
          P.M(s.i, s.j) = th[k];
          P.M(s.j, s.i) = th[k];
          break;
        case detail::BaseSlot::DL:
          P.DL(s.i, s.j) = th[k];
          break;
        case detail::BaseSlot::DQ:
          P.dQ[s.i] = th[k];
          break;
        case detail::BaseSlot::RESTORING:
          if (s.i == 0)
            P.W_minus_B = th[k];
          else
            P.rW[s.i - 1] = th[k];
          break;
        case detail::BaseSlot::BIAS:
          P.bias[s.i] = th[k];
          break;
      }
    }
    return P;
  }

  // h(theta) = (1/t11)[M s_q_dot + C(nu) s_q + D(nu) s_q] + g(eta) - blkdiag(R^T, I) b, linear
  // in theta (the plant feels the bias b as + blkdiag(R^T, I) b, the law cancels it)
  V6 h_of(const Params& P, const M3& R, const V6& eta, const V6& nu, const V6& s_q,
          const V6& s_q_dot,
          V6* M_s_dot = nullptr, M6* C_out = nullptr, V6* C_s = nullptr, M6* D_out = nullptr,
          V6* D_s = nullptr, V6* g_out = nullptr) {
    using std::cos;
    using std::sin;
    const bool rec = M_s_dot != nullptr;
    V6 Ms = P.M * s_q_dot;
    M6 C = m2c(P.M, nu, rec);
    V6 Cs = C * s_q;
    M6 D = damping(P, nu);
    V6 Ds = D * s_q;
    V6 g = restoring(P, cos(eta[3]), sin(eta[3]), cos(eta[4]), sin(eta[4]));
    V6 h = inv_t11_ * (Ms + Cs + Ds) + g;
    h.template head<3>() -= R.transpose() * P.bias.template head<3>();
    h.template tail<3>() -= P.bias.template tail<3>();
    if (rec) {
      *M_s_dot = Ms;
      *C_out = C;
      *C_s = Cs;
      *D_out = D;
      *D_s = Ds;
      *g_out = g;
    }
    return h;
  }

  // Control law (19)-(21) in the body frame: e, e_dot, sigma, s_q (21), s_q_dot (exact through
  // eta_dot = J nu), tau = h(theta_hat) + u*, u* = -(1/t11) J^T R^-1 sigma (20).
  void control_law(const V6& eta, const V6& nu, const V6& x_r, const V6& xr_dot,
                   const V6& xr_ddot, const Params& P, Law& law) {
    kinematics(eta, nu, law.kin);
    const M6& J = law.kin.J;
    const M6& Ji = law.kin.J_inv;
    law.e = eta - x_r;
    law.e[5] = ssa(law.e[5]);
    law.e_dot = J * nu - xr_dot;
    law.sigma = t11_ * law.e_dot + T12_.cwiseProduct(law.e);
    law.sigma_q = Ji * law.sigma;
    law.w = t11_ * xr_dot - T12_.cwiseProduct(law.e);
    law.s_q = Ji * law.w;
    law.s_q_dot = law.kin.J_inv_dot * law.w +
                  Ji * (t11_ * xr_ddot - T12_.cwiseProduct(law.e_dot));
    rec_.record(SIG_e, law.e);
    rec_.record(SIG_e_dot, law.e_dot);
    rec_.record(SIG_sigma, law.sigma);
    rec_.record(SIG_sigma_q, law.sigma_q);
    rec_.record(SIG_w, law.w);
    rec_.record(SIG_s_q, law.s_q);
    rec_.record(SIG_s_q_dot, law.s_q_dot);
    rec_.record(SIG_M, P.M);
    law.h = h_of(P, law.kin.R, eta, nu, law.s_q, law.s_q_dot, &law.M_s_dot, &law.C, &law.C_s, &law.D,
                 &law.D_s, &law.g);
    rec_.record(SIG_M_s_dot, law.M_s_dot);
    rec_.record(SIG_C, law.C);
    rec_.record(SIG_C_s, law.C_s);
    rec_.record(SIG_D, law.D);
    rec_.record(SIG_D_s, law.D_s);
    rec_.record(SIG_g, law.g);
    rec_.record(SIG_h, law.h);
    law.u_star = -(inv_t11_ * (J.transpose() * law.sigma.cwiseProduct(r_inv_)));
    rec_.record(SIG_u_star, law.u_star);
    law.tau = law.h + law.u_star;
    rec_.record(SIG_tau, law.tau);
  }

  // Regressor psi (6 x NB), h(theta) = psi theta: column k is h at the unit vector e_k.
  Psi regressor(const M3& R, const V6& eta, const V6& nu, const V6& s_q, const V6& s_q_dot) {
    Psi psi;
    VB unit = VB::Zero();
    for (int k = 0; k < NB; ++k) {
      unit[k] = one_;
      psi.col(k) = h_of(decode(unit), R, eta, nu, s_q, s_q_dot);
      unit[k] = zero_;
    }
    rec_.record(SIG_psi, psi);
    return psi;
  }

  // Adaptive law (27): theta_hat_dot = -t11 Gamma psi^T sigma_q; with projection a component
  // on a bound that would leave it is stopped.
  VB adaptation_rate(const V6& eta, const V6& nu, const Law& law) {
    return rate_of(regressor(law.kin.R, eta, nu, law.s_q, law.s_q_dot), law.sigma_q);
  }

  // -t11 Gamma psi^T sigma_q, with the stop on a bound (either attitude's regressor)
  VB rate_of(const Psi& psi, const V6& sigma_q) {
    VB pts = psi.transpose() * sigma_q;
    rec_.record(SIG_psi_T_sigma_q, pts);
    VB rate;
    for (int k = 0; k < NB; ++k) {
      rate[k] = -(t11_ * (gamma_[k] * pts[k]));
      if (vehicle_.projection && ((theta_hat_[k] >= upper_[k] && rate[k] > zero_) ||
                                  (theta_hat_[k] <= lower_[k] && rate[k] < zero_)))
        rate[k] = zero_;
    }
    rec_.record(SIG_rate, rate);
    return rate;
  }

  // V = 1/2 sigma_q' M sigma_q + 1/2 e' K e (12);
  // L = 1/2 (q1 e_dot' e_dot + e' Q2 e) + 1/2 sigma' R^-1 sigma + sigma_q' D sigma_q (11)
  void lyapunov(const Law& law, const Params& P, S& V, S& L) {
    const V6 Msq = P.M * law.sigma_q;
    rec_.record(SIG_sigma_M, Msq);
    V = half_ * law.sigma_q.dot(Msq) + half_ * law.e.dot(K_ * law.e);
    L = half_ * (q1_ * law.e_dot.squaredNorm() + law.e.dot(q2_.cwiseProduct(law.e))) +
        half_ * law.sigma.dot(law.sigma.cwiseProduct(r_inv_)) +
        law.sigma_q.dot(law.D * law.sigma_q);
    rec_.record(SIG_V, V);
    rec_.record(SIG_L, L);
  }

  // s = min(1, f_max,i / f_i for f_i > f_max,i, f_min,i / f_i for f_i < f_min,i)
  S saturation_scale(const VT& f) {
    S s = one_;
    for (int i = 0; i < NT; ++i) {
      S ratio = one_;
      if (f[i] > f_max_[i])
        ratio = f_max_[i] / f[i];
      else if (f[i] < f_min_[i])
        ratio = f_min_[i] / f[i];
      if (ratio < s) s = ratio;
      rec_.record(SIG_saturation_ratio, ratio);
    }
    rec_.record(SIG_scale, s);
    return s;
  }

  // Thrust F(n) of thruster i (Horner over the dense coefficients of the polynomial)
  S thrust(int i, const S& n) const {
    using std::abs;
    if (quadratic_[i]) return K_quad_[i] * abs(n) * n;
    const std::vector<S>& c = poly_[i];
    S acc = c.back();
    for (int d = static_cast<int>(c.size()) - 2; d >= 0; --d) acc = acc * n + c[d];
    return acc;
  }

  S thrust_slope(int i, const S& n) const {
    using std::abs;
    if (quadratic_[i]) return two_ * K_quad_[i] * abs(n);
    const std::vector<S>& c = dpoly_[i];
    S acc = c.back();
    for (int d = static_cast<int>(c.size()) - 2; d >= 0; --d) acc = acc * n + c[d];
    return acc;
  }

  // Command n with F(n) = f. Quadratic: n = sign(f) sqrt(|f| / K). Polynomial: ends for f
  // outside [F(n_min), F(n_max)], else bisection_iterations() halvings of [n_min, n_max]
  // (down to the resolution of S) then two Newton steps kept inside the final bracket, so
  // |n - F^-1(f)| is at the rounding of F itself (double, T200: |n - n_exact| <= 3e-15,
  // |F(n) - f| <= 5e-14 N over the thrust range; tests/test_eigen.py). Records F(n) ("thrust_eval") and F(n) - f ("thrust_residual").
  S command(int i, const S& f) {
    using std::abs;
    using std::isfinite;
    using std::sqrt;
    if (!isfinite(f)) return f;
    if (quadratic_[i]) {
      S n = sqrt(abs(f) / K_quad_[i]);
      if (f < zero_) n = -n;
      const S F = thrust(i, n);
      rec_.record(SIG_thrust_eval, F);
      rec_.record(SIG_thrust_residual, S(F - f));
      return n;
    }
    S lo = n_min_[i], hi = n_max_[i];
    if (!(f > F_min_[i])) return lo;
    if (!(f < F_max_[i])) return hi;
    for (int it = 0; it < bisection_iterations_; ++it) {
      S mid = half_ * (lo + hi);
      S Fm = thrust(i, mid);
      rec_.record(SIG_thrust_eval, Fm);
      if (Fm < f)
        lo = mid;
      else
        hi = mid;
    }
    S n = half_ * (lo + hi);
    for (int it = 0; it < 2; ++it) {
      S slope = thrust_slope(i, n);
      if (!(slope > zero_)) break;
      S next = n - (thrust(i, n) - f) / slope;
      if (next < lo || next > hi) break;
      n = next;
    }
    rec_.record(SIG_thrust_residual, S(thrust(i, n) - f));
    return n;
  }

  // -- state --------------------------------------------------------------------------------
  const V6& x_r() const { return x_r_; }
  const V6& xr_dot() const { return xr_dot_; }
  const V6& xr_ddot() const { return xr_ddot_; }
  const VB& theta_hat() const { return theta_hat_; }
  const VT& f_last() const { return f_last_; }
  const VT& n_last() const { return n_last_; }
  bool started() const { return started_; }
  bool faulted() const { return faulted_; }
  unsigned long ticks() const { return ticks_; }
  const LoopConfig& config() const { return config_; }
  const Vehicle& vehicle() const { return vehicle_; }
  const Alloc& allocation() const { return T_alloc_; }
  const BMat& B() const { return B_; }
  int bisection_iterations() const { return bisection_iterations_; }
  // Every constant of the tick in S (construction and config): name, exact double, stored
  // value, conversion overflow. For fixed point: which constants saturate or lose precision.
  std::vector<ConstantRecord> constants() const {
    std::vector<ConstantRecord> all = constants_;
    all.insert(all.end(), config_constants_.begin(), config_constants_.end());
    return all;
  }
  RangeRecorder<S>& ranges() { return rec_; }
  const RangeRecorder<S>& ranges() const { return rec_; }

 protected:  // the quaternion tick (uvac_tick_quaternion.hpp) builds on these
  // A constant converted to S once, recorded with its name (exact value, stored value, and
  // whether the conversion saturated) for constants().
  S cst(double x, const std::string& name, std::vector<ConstantRecord>* into = nullptr) {
    const long long before = Traits::overflows();
    const S v = Traits::from_double(x);
    const bool overflow = Traits::overflows() != before;
    (into ? *into : constants_).push_back({name, x, Traits::to_double(v), overflow});
    return v;
  }
  static std::string idx(const char* name, int i) {
    return std::string(name) + "[" + std::to_string(i) + "]";
  }
  static std::string idx(const char* name, int i, int j) {
    return std::string(name) + "[" + std::to_string(i) + "," + std::to_string(j) + "]";
  }

  template <class Derived>
  static bool all_finite(const Eigen::MatrixBase<Derived>& m) {
    using std::isfinite;
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        if (!isfinite(m(i, j))) return false;
    return true;
  }

  unsigned check_inputs(const V6& eta, const V6& nu, const V6& x_d) const {
    using std::abs;
    using std::cos;
    unsigned flags = 0;
    if (!all_finite(eta) || !all_finite(nu)) flags |= FAULT_INPUT;
    if (!all_finite(x_d)) flags |= FAULT_SETPOINT;
    if (flags & FAULT_INPUT) return flags;
    for (int i = 0; i < 3; ++i) {
      if (abs(eta[i]) > max_position_ || abs(nu[i]) > max_linear_speed_ ||
          abs(nu[i + 3]) > max_angular_speed_)
        flags |= FAULT_RANGE;
    }
    if (abs(cos(eta[4])) < sin_pitch_margin_) flags |= FAULT_PITCH;
    return flags;
  }

  unsigned safe_output(Output& out, unsigned flags) {
    const bool hold = config_.safe_output == SAFE_HOLD;
    out.f = hold ? f_last_ : VT(VT::Zero());
    out.n = hold ? n_last_ : VT(VT::Zero());
    out.tau.setZero();
    out.tau_achieved = B_ * out.f;
    out.V = out.L = out.sigma_norm = out.wrench_error = zero_;
    out.scale = one_;
    faulted_ = true;
    out.flags = flags | FLAG_SAFE_OUTPUT;
    return out.flags;
  }

  void build_constants() {
    const Vehicle& v = vehicle_;
    zero_ = cst(0.0, "0");
    one_ = cst(1.0, "1");
    two_ = cst(2.0, "2");
    half_ = cst(0.5, "0.5");
    pi_ = cst(3.14159265358979323846, "pi");
    two_pi_ = cst(2.0 * 3.14159265358979323846, "2 pi");
    if (!(v.period > 0) || !(v.t11 > 0))
      throw std::invalid_argument("vehicle: period and t11 must be > 0");
    period_ = cst(v.period, "period");
    t11_ = cst(v.t11, "t11");
    inv_t11_ = cst(1.0 / v.t11, "1/t11");
    q1_ = cst(v.q1, "q1");
    for (int i = 0; i < 6; ++i) {
      if (!(v.r[i] > 0)) throw std::invalid_argument("vehicle: r must be > 0");
      T12_[i] = cst(v.T12[i], idx("T12", i));
      r_inv_[i] = cst(1.0 / v.r[i], idx("1/r", i));
      q2_[i] = cst(v.q2[i], idx("q2", i));
      for (int j = 0; j < 6; ++j) K_(i, j) = cst(v.K[6 * i + j], idx("K", i, j));
    }

    // reference model (9): exact ZOH transition of [y; v], y = x_r - x_d, per DOF
    for (int i = 0; i < 6; ++i) {
      const double w = v.omega[i], z = v.zeta[i];
      if (!(w > 0) || !(z >= 0)) throw std::invalid_argument("vehicle: omega > 0, zeta >= 0");
      Eigen::Matrix2d A;
      A << 0.0, 1.0, -w * w, -2.0 * z * w;
      const Eigen::Matrix2d D = detail::expm2_minus_identity(A * v.period);  // Phi - I
      d11_[i] = cst(D(0, 0), idx("Phi11-1", i));
      phi12_[i] = cst(D(0, 1), idx("Phi12", i));
      phi21_[i] = cst(D(1, 0), idx("Phi21", i));
      d22_[i] = cst(D(1, 1), idx("Phi22-1", i));
      w2_[i] = cst(w * w, idx("omega^2", i));
      c2_[i] = cst(2.0 * z * w, idx("2 zeta omega", i));
    }

    // base parameters, interpreted by name
    if (v.theta_b.size() != static_cast<size_t>(NB))
      throw std::invalid_argument("vehicle: " + std::to_string(v.theta_b.size()) +
                                  " base parameters, compiled for " + std::to_string(NB));
    int n_mass = 0, n_dq = 0, n_rest = 0, n_dl_diag = 0, n_dl_full = 0, n_bias = 0;
    std::array<bool, 36> mass_seen{}, dl_seen{};
    std::array<bool, 6> dq_seen{}, bias_seen{};
    std::array<bool, 4> rest_seen{};
    for (int k = 0; k < NB; ++k) {
      const BaseParameter& b = v.theta_b[k];
      detail::BaseSlot s = detail::parse_base_name(b.name);
      bool dup = false;
      switch (s.kind) {
        case detail::BaseSlot::MASS:
          dup = mass_seen[6 * s.i + s.j];
          mass_seen[6 * s.i + s.j] = true;
          ++n_mass;
          break;
        case detail::BaseSlot::DL:
          dup = dl_seen[6 * s.i + s.j];
          dl_seen[6 * s.i + s.j] = true;
          (b.name.size() == 4 ? n_dl_diag : n_dl_full)++;
          break;
        case detail::BaseSlot::DQ:
          dup = dq_seen[s.i];
          dq_seen[s.i] = true;
          ++n_dq;
          break;
        case detail::BaseSlot::RESTORING:
          dup = rest_seen[s.i];
          rest_seen[s.i] = true;
          ++n_rest;
          break;
        case detail::BaseSlot::BIAS:
          dup = bias_seen[s.i];
          bias_seen[s.i] = true;
          ++n_bias;
          break;
      }
      if (dup) throw std::invalid_argument("theta_b: duplicate base parameter '" + b.name + "'");
      slots_[k] = s;
      if (!(b.gamma >= 0)) throw std::invalid_argument("theta_b: gamma of " + b.name + " < 0");
      gamma_[k] = cst(b.gamma, "gamma[" + b.name + "]");
      lower_[k] = cst(b.lower, "lower[" + b.name + "]");
      upper_[k] = cst(b.upper, "upper[" + b.name + "]");
    }
    if (n_dl_diag && n_dl_full)
      throw std::invalid_argument("theta_b: mixes diagonal DL_i and full DL_ij names");
    if (n_mass != 21 || n_dq != 6 || n_rest != 4 || (n_dl_diag != 6 && n_dl_full != 36) ||
        (n_bias != 0 && n_bias != 6))
      throw std::invalid_argument(
          "theta_b: expected the 21 M_ij, 6 DL_i (or 36 DL_ij), 6 DQ_i and 4 restoring names "
          "(and the 6 bias names or none)");

    // allocation (22) in double: B columns [d; r x d], T = W^-1 B_S^T (B_S W^-1 B_S^T)^-1
    if (v.thrusters.size() != static_cast<size_t>(NT))
      throw std::invalid_argument("vehicle: " + std::to_string(v.thrusters.size()) +
                                  " thrusters, compiled for " + std::to_string(NT));
    const int nc = static_cast<int>(v.controlled_dofs.size());
    if (nc < 1 || nc > 6 || nc > NT)
      throw std::invalid_argument("allocation: 1..min(6, m) controlled DOFs needed");
    Eigen::Matrix<double, 6, NT> Bd;
    for (int i = 0; i < NT; ++i) {
      const Eigen::Vector3d r(v.thrusters[i].position.data());
      const Eigen::Vector3d d(v.thrusters[i].direction.data());
      Bd.col(i) << d, r.cross(d);
    }
    Eigen::MatrixXd BS(nc, NT);
    for (int a = 0; a < nc; ++a) {
      const int k = v.controlled_dofs[a];
      if (k < 0 || k > 5) throw std::invalid_argument("allocation: DOF index outside 0..5");
      BS.row(a) = Bd.row(k);
    }
    Eigen::VectorXd winv(NT);
    for (int i = 0; i < NT; ++i) {
      const double wi = v.weights.empty() ? 1.0 : v.weights.at(i);
      if (!(wi > 0)) throw std::invalid_argument("allocation: weights must be > 0");
      winv[i] = 1.0 / wi;
    }
    Eigen::MatrixXd TS;  // NT x nc
    if (nc == NT) {
      Eigen::FullPivLU<Eigen::MatrixXd> lu(BS);
      if (!lu.isInvertible()) throw std::invalid_argument("allocation: B_S is singular");
      TS = lu.inverse();
    } else {
      const Eigen::MatrixXd WBt = winv.asDiagonal() * BS.transpose();  // W^-1 B_S^T
      const Eigen::MatrixXd G = BS * WBt;                              // B_S W^-1 B_S^T
      Eigen::LDLT<Eigen::MatrixXd> ldlt(G);
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
        throw std::invalid_argument("allocation: B_S W^-1 B_S^T is not positive definite");
      Eigen::MatrixXd X = ldlt.solve(WBt.transpose());  // G^-1 B_S W^-1 (nc x NT)
      X += ldlt.solve(WBt.transpose() - G * X);         // one step of iterative refinement
      TS = X.transpose();
    }
    for (int i = 0; i < NT; ++i) {
      for (int k = 0; k < 6; ++k) {
        B_(k, i) = cst(Bd(k, i), idx("B", k, i));
        T_alloc_(i, k) = zero_;
      }
      for (int a = 0; a < nc; ++a) T_alloc_(i, v.controlled_dofs[a]) = cst(TS(i, a), idx("T_alloc", i, v.controlled_dofs[a]));
    }

    // thrust limits and models
    bisection_iterations_ = 0;
    K_quad_.setZero();
    F_min_.setZero();
    F_max_.setZero();
    for (int i = 0; i < NT; ++i) {
      const Thruster& t = v.thrusters[i];
      if (!(t.thrust_min <= 0 && t.thrust_max >= 0))
        throw std::invalid_argument("thrusters: need thrust_min <= 0 <= thrust_max");
      f_min_[i] = cst(t.thrust_min, idx("thrust_min", i));
      f_max_[i] = cst(t.thrust_max, idx("thrust_max", i));
      n_min_[i] = cst(t.model.n_min, idx("n_min", i));
      n_max_[i] = cst(t.model.n_max, idx("n_max", i));
      quadratic_[i] = t.model.kind == ThrustModel::QUADRATIC;
      if (quadratic_[i]) {
        if (!(t.model.K > 0)) throw std::invalid_argument("thrusters: quadratic K must be > 0");
        K_quad_[i] = cst(t.model.K, idx("K_thrust", i));
        continue;
      }
      if (t.model.powers.size() != t.model.coefficients.size() || t.model.powers.empty())
        throw std::invalid_argument("thrusters: polynomial powers/coefficients mismatch");
      int deg = 0;
      for (int p : t.model.powers) {
        if (p < 0 || p > 31) throw std::invalid_argument("thrusters: power outside 0..31");
        deg = std::max(deg, p);
      }
      std::vector<double> c(deg + 1, 0.0);
      for (size_t k = 0; k < t.model.powers.size(); ++k)
        c[t.model.powers[k]] += t.model.coefficients[k];
      poly_[i].clear();
      dpoly_[i].clear();
      for (int d = 0; d <= deg; ++d) poly_[i].push_back(cst(c[d], idx("thrust_coef", i, d)));
      for (int d = 1; d <= deg; ++d) dpoly_[i].push_back(cst(d * c[d], idx("thrust_slope_coef", i, d - 1)));
      if (dpoly_[i].empty()) dpoly_[i].push_back(zero_);
      F_min_[i] = thrust(i, n_min_[i]);
      F_max_[i] = thrust(i, n_max_[i]);
      // halvings of the command range down to the resolution of S
      const double width = t.model.n_max - t.model.n_min;
      const int it = static_cast<int>(std::ceil(std::log2(width / Traits::epsilon())));
      bisection_iterations_ = std::max(bisection_iterations_, std::min(std::max(it, 1), 64));
    }
  }

  Vehicle vehicle_;
  LoopConfig config_;

  // constants in S
  S zero_, one_, two_, half_, pi_, two_pi_, period_, t11_, inv_t11_, q1_;
  V6 T12_, r_inv_, q2_;
  M6 K_;
  V6 d11_, phi12_, phi21_, d22_, w2_, c2_;  // Phi - I of the ZOH step, w^2, 2 zeta w
  std::array<detail::BaseSlot, NB> slots_{};
  VB gamma_, lower_, upper_;
  Alloc T_alloc_;
  BMat B_;
  VT f_min_, f_max_, n_min_, n_max_, K_quad_, F_min_, F_max_;
  std::array<bool, NT> quadratic_{};
  std::array<std::vector<S>, NT> poly_, dpoly_;
  int bisection_iterations_ = 0;
  std::vector<ConstantRecord> constants_, config_constants_;

  // config in S
  S pitch_margin_, sin_pitch_margin_, max_position_, max_linear_speed_, max_angular_speed_;
  VB theta_hat0_;

  // state (committed only by fault-free ticks)
  V6 x_r_, xr_dot_, xr_ddot_;
  VB theta_hat_;
  VT f_last_, n_last_;
  bool started_ = false, faulted_ = false;
  unsigned long ticks_ = 0;

  RangeRecorder<S> rec_;
};

}  // namespace eigen
}  // namespace uvac

#endif  // UVAC_EIGEN_TICK_HPP
