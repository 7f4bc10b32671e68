// uvac Eigen harness, quaternion attitude ([control] attitude = "quaternion"): the tick of
// uvac_tick.hpp with 7-number poses [p; q] (q unit, scalar first, body -> NED), written by hand
// from docs/design.md, "Quaternion attitude", not from the generated C or the CasADi law.
//
// What differs from the Euler tick (the rest, steps 4-9, is Tick::finish()):
// - input checks: a measured (set-point) q with ||q|^2 - 1| > quaternion_tolerance is
//   FAULT_INPUT (FAULT_SETPOINT), otherwise q is normalised; no pitch fault;
// - the law: q_e = q_r* (x) q = [eta_e; eps_e], e = [p - p_r; 2 eps_e], T_e = eta_e I + S(eps_e),
//   J_q = blkdiag(R(q), T_e), e_dot = J_q (nu - nu_r), nu_r = [R^T p_r_dot; R_e^T w_r],
//   s_q = t11 nu_r - J_q^-1 T12 e, sigma_q = t11 nu - s_q, s_q_dot in closed form,
//   g(q) = -[(W - B) k; (r_g W - r_b B) x k], k = R(q)^T e_3; the regressor, the adaptive law
//   and V, L have the Euler tick's structure with these terms. T_e^-1 is applied in closed
//   form: (eta I + S(eps))^-1 y = (eta y - eps x y + eps (eps . y) / eta) / (eta^2 + |eps|^2);
// - the reference on the sphere: the position by the Euler tick's exact ZOH step; the attitude
//   w_r' = -Omega^2 a - 2 Z Omega w_r, q_r' = 1/2 q_r (x) [0; w_r], a = log(q_d* (x) q_r) taken
//   with the scalar part >= 0 (the short way round), one RK4 step per period, q_r normalised;
//   a restart takes the filter's accelerations at (x_r, 0).
// The law needs no sign choice for q_e: q_e and -q_e give the same tau, V and L.
//
// Recorder: the signals shared with the Euler tick keep their meaning (R = R(q), J = J_q, e,
// sigma, ...); the Euler-only ones (trig, T_inv, euler_rates, J_inv, J_inv_dot, w,
// x_d_wrapped) stay empty.
#ifndef UVAC_EIGEN_TICK_QUATERNION_HPP
#define UVAC_EIGEN_TICK_QUATERNION_HPP

#include "uvac_tick.hpp"

namespace uvac {
namespace eigen {

template <class S, int NB, int NT>
class QuaternionTick : public Tick<S, NB, NT> {
  using Base = Tick<S, NB, NT>;

 public:
  using typename Base::Law;
  using typename Base::M3;
  using typename Base::M6;
  using typename Base::Output;
  using typename Base::Params;
  using typename Base::Psi;
  using typename Base::V3;
  using typename Base::V6;
  using typename Base::VB;
  using V4 = Eigen::Matrix<S, 4, 1>;
  using V7 = Eigen::Matrix<S, 7, 1>;
  static constexpr int POSE = 7;
  using Pose = V7;

  explicit QuaternionTick(const Vehicle& v, const LoopConfig& config = LoopConfig())
      : Base(v, config) {
    if (v.attitude != "quaternion")
      throw std::invalid_argument("vehicle: attitude '" + v.attitude +
                                  "', the quaternion tick needs \"quaternion\"");
    if (!(v.quaternion_tolerance > 0 && v.quaternion_tolerance < 1))
      throw std::invalid_argument("vehicle: quaternion_tolerance must be in (0, 1)");
    tolerance_ = this->cst(v.quaternion_tolerance, "quaternion_tolerance");
    h6_ = this->cst(v.period / 6.0, "period/6");
    reset();
  }

  int configure(const LoopConfig& c) {
    const int rc = Base::configure(c);
    if (rc == 0) reset();
    return rc;
  }

  void reset() {
    Base::reset();
    x_r_.setZero();
  }

  const V7& x_r() const { return x_r_; }

  // One control tick (c_runtime/README.md, "The tick, in order"), 7-number poses. Returns out.flags.
  unsigned step(const V7& eta_in, const V6& nu, const V7& xd_in, Output& out) {
    ++this->ticks_;

    // 1. input checks, then q / |q|
    unsigned flags = check_inputs(eta_in, nu, xd_in);
    if (flags) return this->safe_output(out, flags);
    const V7 eta = normalised(eta_in), x_d = normalised(xd_in);
    this->rec_.record(SIG_eta, eta);
    this->rec_.record(SIG_nu, nu);
    this->rec_.record(SIG_x_d, x_d);

    // 2. reference on the sphere: (re)start at rest with the filter's accelerations, else a step
    V7 x_r;
    V6 xr_dot, xr_ddot;
    if (!this->started_ || this->faulted_) {
      x_r = (!this->started_ && this->config_.start_at_setpoint) ? x_d : eta;
      xr_dot.setZero();
      xr_ddot = reference_accel(x_r, xr_dot, x_d);
      flags |= FLAG_RECOVERED;
    } else {
      reference_step(x_r_, this->xr_dot_, x_d, x_r, xr_dot, xr_ddot);
    }
    this->rec_.record(SIG_x_r, x_r);
    this->rec_.record(SIG_xr_dot, xr_dot);
    this->rec_.record(SIG_xr_ddot, xr_ddot);

    // 3. the law with the estimates of this tick
    this->rec_.record(SIG_theta_hat, this->theta_hat_);
    const Params P = this->decode(this->theta_hat_);
    Law law;
    control_law(eta, nu, x_r, xr_dot, xr_ddot, P, law);

    // 4.-9. as in the Euler tick
    VB rate = VB::Zero();
    if (this->config_.adaptive) rate = this->rate_of(regressor(law, nu), law.sigma_q);
    if (!this->finish(law, P, rate, flags, out)) return out.flags;
    x_r_ = x_r;
    this->xr_dot_ = xr_dot;
    this->xr_ddot_ = xr_ddot;
    return out.flags;
  }

  // -- quaternion algebra (scalar first) ----------------------------------------------------

  // Hamilton product: R(a (x) b) = R(a) R(b)
  static V4 qmul(const V4& a, const V4& b) {
    const V3 av = a.template tail<3>(), bv = b.template tail<3>();
    V4 c;
    c[0] = a[0] * b[0] - av.dot(bv);
    c.template tail<3>() = a[0] * bv + b[0] * av + av.cross(bv);
    return c;
  }

  static V4 conj(const V4& q) {
    V4 c = -q;
    c[0] = q[0];
    return c;
  }

  // R(q) = I + 2 eta S(eps) + 2 S(eps)^2 (body -> NED)
  static M3 rotation(const V4& q) {
    const M3 Se = Base::skew(V3(q.template tail<3>()));
    return M3::Identity() + S(2) * q[0] * Se + S(2) * (Se * Se);
  }

  // Rotation vector of the shorter of q, -q: 2 atan2(|eps|, eta) eps / |eps|, |a| <= pi.
  V3 rotation_vector(V4 q) const {
    using std::sqrt;
    if (q[0] < this->zero_) q = -q;  // the short way round
    const V3 eps = q.template tail<3>();
    const S s = sqrt(S(eps.squaredNorm()));
    if (s == this->zero_) return (this->two_ / q[0]) * eps;
    return (this->two_ * Base::Traits::atan2(s, q[0]) / s) * eps;
  }

  // (eta I + S(eps))^-1 y in closed form (see the head of this file)
  V3 solve_T(const S& eta, const V3& eps, const V3& y) const {
    const V3 x = eta * y - eps.cross(y) + eps * (eps.dot(y) / eta);
    return x / (eta * eta + eps.squaredNorm());
  }

  // -- reference on the sphere --------------------------------------------------------------

  // accelerations of the filter at (x_r, xr_dot) for the set-point x_d
  V6 reference_accel(const V7& x_r, const V6& xr_dot, const V7& x_d) const {
    V6 a;
    for (int i = 0; i < 3; ++i)
      a[i] = this->w2_[i] * (x_d[i] - x_r[i]) - this->c2_[i] * xr_dot[i];
    a.template tail<3>() = attitude_accel(x_r.template tail<4>(), xr_dot.template tail<3>(),
                                          x_d.template tail<4>());
    return a;
  }

  V3 attitude_accel(const V4& q_r, const V3& w_r, const V4& q_d) const {
    const V3 a = rotation_vector(qmul(conj(q_d), q_r));
    V3 out;
    for (int i = 0; i < 3; ++i)
      out[i] = -(this->w2_[i + 3] * a[i]) - this->c2_[i + 3] * w_r[i];
    return out;
  }

  // One period: position by the exact ZOH step (increment form, as the Euler tick), attitude by
  // one RK4 step of (q_r, w_r), q_r normalised after it.
  void reference_step(const V7& x_r, const V6& xr_dot, const V7& x_d, V7& x_next, V6& v_next,
                      V6& a_next) const {
    for (int i = 0; i < 3; ++i) {
      const S y = x_r[i] - x_d[i];
      const S dy = this->d11_[i] * y + this->phi12_[i] * xr_dot[i];
      const S dv = this->phi21_[i] * y + this->d22_[i] * xr_dot[i];
      x_next[i] = x_r[i] + dy;
      v_next[i] = xr_dot[i] + dv;
      a_next[i] = -(this->w2_[i] * (y + dy)) - this->c2_[i] * v_next[i];
    }
    const V4 q_d = x_d.template tail<4>();
    const S h = this->period_, hh = this->half_ * this->period_;
    auto q_rate = [this](const V4& q, const V3& w) {
      V4 wq;
      wq << this->zero_, w;
      return V4(this->half_ * qmul(q, wq));
    };
    const V4 q0 = x_r.template tail<4>();
    const V3 w0 = xr_dot.template tail<3>();
    const V4 kq1 = q_rate(q0, w0);
    const V3 kw1 = attitude_accel(q0, w0, q_d);
    const V4 q1 = q0 + hh * kq1;
    const V3 w1 = w0 + hh * kw1;
    const V4 kq2 = q_rate(q1, w1);
    const V3 kw2 = attitude_accel(q1, w1, q_d);
    const V4 q2 = q0 + hh * kq2;
    const V3 w2 = w0 + hh * kw2;
    const V4 kq3 = q_rate(q2, w2);
    const V3 kw3 = attitude_accel(q2, w2, q_d);
    const V4 q3 = q0 + h * kq3;
    const V3 w3 = w0 + h * kw3;
    const V4 kq4 = q_rate(q3, w3);
    const V3 kw4 = attitude_accel(q3, w3, q_d);
    const V4 qn = q0 + h6_ * (kq1 + this->two_ * kq2 + this->two_ * kq3 + kq4);
    const V3 wn = w0 + h6_ * (kw1 + this->two_ * kw2 + this->two_ * kw3 + kw4);
    x_next.template tail<4>() = unit(qn);
    v_next.template tail<3>() = wn;
    a_next.template tail<3>() = attitude_accel(x_next.template tail<4>(), wn, q_d);
  }

  // -- the law ------------------------------------------------------------------------------

  void control_law(const V7& eta, const V6& nu, const V7& x_r, const V6& xr_dot,
                   const V6& xr_ddot, const Params& P, Law& law) {
    const V3 v = nu.template head<3>(), w = nu.template tail<3>();
    const V3 T12p = this->T12_.template head<3>(), T12a = this->T12_.template tail<3>();
    const S t11 = this->t11_;
    const M3 R = rotation(eta.template tail<4>());
    const V4 q_e = qmul(conj(x_r.template tail<4>()), eta.template tail<4>());
    const S eta_e = q_e[0];
    const V3 eps = q_e.template tail<3>();
    const M3 R_e = rotation(q_e);
    const M3 T_e = eta_e * M3::Identity() + Base::skew(eps);
    const V3 pr_dot = xr_dot.template head<3>(), w_r = xr_dot.template tail<3>();

    // errors: e = [p - p_r; 2 eps_e], e_dot = [R v - p_r_dot; T_e w_e], w_e = w - R_e^T w_r
    const V3 u_r = R_e.transpose() * w_r;
    const V3 w_e = w - u_r;
    const V3 e_p = eta.template head<3>() - x_r.template head<3>();
    const V3 e_a = this->two_ * eps;
    const V3 ep_dot = R * v - pr_dot;
    const V3 ea_dot = T_e * w_e;
    law.e << e_p, e_a;
    law.e_dot << ep_dot, ea_dot;
    law.sigma = t11 * law.e_dot + this->T12_.cwiseProduct(law.e);

    // s_q = t11 nu_r - J_q^-1 T12 e and its derivative: d/dt R^T = -S(w) R^T,
    // d/dt R_e^T = -S(w_e) R_e^T, d/dt T_e = -1/2 (eps . w_e) I + S(1/2 e_a_dot)
    const V3 s_p = R.transpose() * (t11 * pr_dot - T12p.cwiseProduct(e_p));
    const V3 sp_dot = R.transpose() * (t11 * xr_ddot.template head<3>() -
                                       T12p.cwiseProduct(ep_dot)) - w.cross(s_p);
    const V3 g_att = solve_T(eta_e, eps, T12a.cwiseProduct(e_a));
    const M3 Te_dot = -(this->half_ * eps.dot(w_e)) * M3::Identity() +
                      Base::skew(V3(this->half_ * ea_dot));
    const V3 g_att_dot = solve_T(eta_e, eps, T12a.cwiseProduct(ea_dot) - Te_dot * g_att);
    law.s_q << s_p, t11 * u_r - g_att;
    law.s_q_dot << sp_dot,
        t11 * (R_e.transpose() * xr_ddot.template tail<3>() - w_e.cross(u_r)) - g_att_dot;
    law.sigma_q = t11 * nu - law.s_q;

    law.kin.R = R;
    law.kin.J.setZero();
    law.kin.J.template topLeftCorner<3, 3>() = R;
    law.kin.J.template bottomRightCorner<3, 3>() = T_e;
    this->rec_.record(SIG_R, R);
    this->rec_.record(SIG_J, law.kin.J);
    this->rec_.record(SIG_e, law.e);
    this->rec_.record(SIG_e_dot, law.e_dot);
    this->rec_.record(SIG_sigma, law.sigma);
    this->rec_.record(SIG_sigma_q, law.sigma_q);
    this->rec_.record(SIG_s_q, law.s_q);
    this->rec_.record(SIG_s_q_dot, law.s_q_dot);
    this->rec_.record(SIG_M, P.M);

    law.h = h_of(P, R, nu, law.s_q, law.s_q_dot, &law);
    this->rec_.record(SIG_M_s_dot, law.M_s_dot);
    this->rec_.record(SIG_C, law.C);
    this->rec_.record(SIG_C_s, law.C_s);
    this->rec_.record(SIG_D, law.D);
    this->rec_.record(SIG_D_s, law.D_s);
    this->rec_.record(SIG_g, law.g);
    this->rec_.record(SIG_h, law.h);
    // u* = -(1/t11) J_q^T R^-1 sigma
    law.u_star = -(this->inv_t11_ *
                   (law.kin.J.transpose() * law.sigma.cwiseProduct(this->r_inv_)));
    this->rec_.record(SIG_u_star, law.u_star);
    law.tau = law.h + law.u_star;
    this->rec_.record(SIG_tau, law.tau);
  }

  // h(theta) = (1/t11)[M s_q_dot + C(nu) s_q + D(nu) s_q] + g(q) - blkdiag(R^T, I) b, linear in
  // theta; g(q) = -[(W - B) k; (r_g W - r_b B) x k] with k = R^T e_3 (NED down, body frame).
  // With `keep`, its terms are stored there for the recorder and for V, L (D).
  V6 h_of(const Params& P, const M3& R, const V6& nu, const V6& s_q, const V6& s_q_dot,
          Law* keep = nullptr) {
    const V6 Ms = P.M * s_q_dot;
    const M6 C = this->m2c(P.M, nu, keep != nullptr);
    const V6 Cs = C * s_q;
    const M6 D = Base::damping(P, nu);
    const V6 Ds = D * s_q;
    const V3 k = R.row(2).transpose();
    V6 g;
    g << -(P.W_minus_B * k), -P.rW.cross(k);
    V6 h = this->inv_t11_ * (Ms + Cs + Ds) + g;
    h.template head<3>() -= R.transpose() * P.bias.template head<3>();
    h.template tail<3>() -= P.bias.template tail<3>();
    if (keep) {
      keep->M_s_dot = Ms;
      keep->C = C;
      keep->C_s = Cs;
      keep->D = D;
      keep->D_s = Ds;
      keep->g = g;
    }
    return h;
  }

  // psi (6 x NB), h(theta) = psi theta: column k is h at the unit vector e_k
  Psi regressor(const Law& law, const V6& nu) {
    Psi psi;
    VB unit_k = VB::Zero();
    for (int k = 0; k < NB; ++k) {
      unit_k[k] = this->one_;
      psi.col(k) = h_of(this->decode(unit_k), law.kin.R, nu, law.s_q, law.s_q_dot);
      unit_k[k] = this->zero_;
    }
    this->rec_.record(SIG_psi, psi);
    return psi;
  }

 private:
  bool unit_enough(const V7& pose) const {
    using std::abs;
    return abs(S(pose.template tail<4>().squaredNorm()) - this->one_) <= tolerance_;
  }

  V4 unit(const V4& q) const {
    using std::sqrt;
    return q / sqrt(S(q.squaredNorm()));
  }

  V7 normalised(const V7& pose) const {
    V7 out = pose;
    out.template tail<4>() = unit(pose.template tail<4>());
    return out;
  }

  // non-finite or non-unit: FAULT_INPUT / FAULT_SETPOINT; range as the Euler tick; no pitch
  unsigned check_inputs(const V7& eta, const V6& nu, const V7& x_d) const {
    using std::abs;
    unsigned flags = 0;
    if (!Base::all_finite(eta) || !Base::all_finite(nu) || !unit_enough(eta))
      flags |= FAULT_INPUT;
    if (!Base::all_finite(x_d) || !unit_enough(x_d)) flags |= FAULT_SETPOINT;
    if (flags & FAULT_INPUT) return flags;
    for (int i = 0; i < 3; ++i) {
      if (abs(eta[i]) > this->max_position_ || abs(nu[i]) > this->max_linear_speed_ ||
          abs(nu[i + 3]) > this->max_angular_speed_)
        flags |= FAULT_RANGE;
    }
    return flags;
  }

  S tolerance_, h6_;
  V7 x_r_;  // the reference pose [p_r; q_r] (the base's x_r_ is the Euler one, unused here)
};

}  // namespace eigen
}  // namespace uvac

#endif  // UVAC_EIGEN_TICK_QUATERNION_HPP
