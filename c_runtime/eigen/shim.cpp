// extern "C" shim of the Eigen harness (uvac_tick.hpp) for one vehicle, for ctypes.
//
// Compiled per vehicle by codegen/eigen.py:
//   g++ -std=c++17 -O2 -Wall -Wextra -Werror -ffp-contract=off -isystem /usr/include/eigen3
//       -I c_runtime/eigen -I <gen_dir>/build/eigen -shared -fPIC shim.cpp -o libuvac_eigen.so
// (codegen/bindings/eigen_build.py compiles -DUVAC_EIGEN_PART=1, 3 and 2 in parallel and links
// the objects.)
// where <gen_dir>/build/eigen/uvac_eigen_vehicle.hpp (written by codegen/eigen.py from the
// manifest) defines UVAC_EIGEN_NB, UVAC_EIGEN_NT, UVAC_EIGEN_VEHICLE_NAME,
// UVAC_EIGEN_SPEC_HASH and `uvac::eigen::Vehicle uvac_eigen_vehicle()`.
//
// With UVAC_EIGEN_QUATERNION (attitude = "quaternion") the tick is uvac_tick_quaternion.hpp's
// and a pose (eta, x_d, x_r) has P = 7 numbers [p; q], else P = 6 (uvac_eigen_pose_size()).
//
// Every quantity crosses the interface as double; it is converted to the scalar S on the way
// in (float: rounding, as the float C loop receives float) and back on the way out.
//
// Per scalar s in {double, float, q64, q32} (q64/q32 only when fixed_point.hpp is present,
// see uvac_eigen_has_scalar()):
//   void*    uvac_eigen_create_<s>(void)            NULL on error (uvac_eigen_last_error())
//   void     uvac_eigen_destroy_<s>(void* h)
//   int      uvac_eigen_configure_<s>(h, pitch_margin, max_position, max_linear_speed,
//                max_angular_speed, safe_output, adaptive, start_at_setpoint, diagnostics_every,
//                anti_windup, const double* theta_hat0 /* NULL: nominal */)  0 or the C loop's init() code
//   unsigned uvac_eigen_step_<s>(h, eta[P], nu[6], x_d[P], tau[6], f[m], n[m], V*, L*)
//                -> flags (output pointers may be NULL)
//   void     uvac_eigen_last_output_<s>(h, tau_achieved[6], sigma_norm*, wrench_error*, scale*)
//   void     uvac_eigen_state_<s>(h, x_r[P], xr_dot[6], xr_ddot[6], theta_hat[nb], started*,
//                faulted*)                          (pointers may be NULL)
//   long     uvac_eigen_run_<s>(h, n_ticks, meas (n_ticks x (P + 6): eta | nu),
//                setpoints (n_ticks x P), log (n_ticks x n_log))  -> ticks run
//                log row: tau[6] tau_achieved[6] f[m] n[m] V L sigma_norm wrench_error scale
//                flags x_r[P] xr_dot[6] xr_ddot[6] theta_hat[nb] started overflows
//                (state after the tick; overflows: the counter's value after the tick)
//   int      uvac_eigen_range_<s>(h, i, min*, max*, count*, nonfinite*, overflows*)  0 / -1
//   void     uvac_eigen_reset_ranges_<s>(h);  void uvac_eigen_record_ranges_<s>(h, int on)
//   long long uvac_eigen_overflows_<s>(void);  void uvac_eigen_reset_overflows_<s>(void)
//                (thread_local counter of fixed_point.hpp; 0 for double/float)
//   int      uvac_eigen_bisection_iterations_<s>(h)
//   double   uvac_eigen_command_<s>(h, i, f)   command of thruster i (0-based) for thrust f
//   double   uvac_eigen_thrust_<s>(h, i, n)    thrust F_i(n)   (i must be < n_thrusters)
//   int      uvac_eigen_n_constants_<s>(h)
//   const char* uvac_eigen_constant_<s>(h, i, exact*, stored*, int* overflow)  -> name / NULL
//                (every constant of the tick in S: for fixed point, which saturate or round
//                badly; i = 0 takes a fresh snapshot, names stay valid until the next one)
// Common:
//   int uvac_eigen_n_signals(void);  const char* uvac_eigen_signal_name(int i)
//   void uvac_eigen_sizes(int* n_b, int* n_thrusters, int* n_controlled, int* n_log)
//   int uvac_eigen_pose_size(void)                 P: 6 (Euler angles) or 7 (quaternion)
//   const char* uvac_eigen_vehicle_name(void);  const char* uvac_eigen_spec_hash(void)
//   int uvac_eigen_has_scalar(const char* s);  const char* uvac_eigen_last_error(void)
//   const char* uvac_eigen_config_error(int code)
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "uvac_eigen_vehicle.hpp"  // generated: the flag bits, then uvac_tick.hpp, then the vehicle

#ifndef UVAC_EIGEN_QUATERNION
#define UVAC_EIGEN_QUATERNION 0
#endif
#if UVAC_EIGEN_QUATERNION
#include "uvac_tick_quaternion.hpp"
#endif

namespace {

constexpr int NB = UVAC_EIGEN_NB;
constexpr int NT = UVAC_EIGEN_NT;
#if UVAC_EIGEN_QUATERNION
template <class S>
using TickOf = uvac::eigen::QuaternionTick<S, NB, NT>;
#else
template <class S>
using TickOf = uvac::eigen::Tick<S, NB, NT>;
#endif
constexpr int POSE = TickOf<double>::POSE;
constexpr int N_LOG = 6 + 6 + 2 * NT + 6 + POSE + 12 + NB + 2;

thread_local std::string last_error;

template <class S>
struct Handle {
  using TickT = TickOf<S>;
  explicit Handle(const uvac::eigen::Vehicle& v) : tick(v) {}
  TickT tick;
  typename TickT::Output out;
  std::vector<uvac::eigen::ConstantRecord> constants;  // snapshot for uvac_eigen_constant_*
};

template <class S>
using Tr = uvac::eigen::ScalarTraits<S>;

template <class S, int N>
Eigen::Matrix<S, N, 1> in(const double* x) {
  Eigen::Matrix<S, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = Tr<S>::from_double(x[i]);
  return v;
}

template <class S, class Derived>
void out(const Eigen::MatrixBase<Derived>& v, double* dst) {
  if (!dst) return;
  for (Eigen::Index i = 0; i < v.size(); ++i) dst[i] = Tr<S>::to_double(v[i]);
}

template <class S>
void* create() {
  try {
    return new Handle<S>(uvac_eigen_vehicle());
  } catch (const std::exception& e) {
    last_error = e.what();
  } catch (...) {
    last_error = "unknown error";
  }
  return nullptr;
}

template <class S>
int configure(void* h, double pitch_margin, double max_position, double max_linear_speed,
              double max_angular_speed, int safe_output, int adaptive, int start_at_setpoint,
              int diagnostics_every, int anti_windup, const double* theta_hat0) {
  uvac::eigen::LoopConfig c;
  c.pitch_margin = pitch_margin;
  c.max_position = max_position;
  c.max_linear_speed = max_linear_speed;
  c.max_angular_speed = max_angular_speed;
  c.safe_output = safe_output;
  c.adaptive = adaptive;
  c.start_at_setpoint = start_at_setpoint;
  c.diagnostics_every = diagnostics_every;
  c.anti_windup = anti_windup;
  if (theta_hat0) c.theta_hat0.assign(theta_hat0, theta_hat0 + NB);
  return static_cast<Handle<S>*>(h)->tick.configure(c);
}

template <class S>
unsigned step(void* hv, const double* eta, const double* nu, const double* x_d, double* tau,
              double* f, double* n, double* V, double* L) {
  Handle<S>* h = static_cast<Handle<S>*>(hv);
  unsigned flags = h->tick.step(in<S, POSE>(eta), in<S, 6>(nu), in<S, POSE>(x_d), h->out);
  out<S>(h->out.tau, tau);
  out<S>(h->out.f, f);
  out<S>(h->out.n, n);
  if (V) *V = Tr<S>::to_double(h->out.V);
  if (L) *L = Tr<S>::to_double(h->out.L);
  return flags;
}

template <class S>
void last_output(void* hv, double* tau_achieved, double* sigma_norm, double* wrench_error,
                 double* scale) {
  Handle<S>* h = static_cast<Handle<S>*>(hv);
  out<S>(h->out.tau_achieved, tau_achieved);
  if (sigma_norm) *sigma_norm = Tr<S>::to_double(h->out.sigma_norm);
  if (wrench_error) *wrench_error = Tr<S>::to_double(h->out.wrench_error);
  if (scale) *scale = Tr<S>::to_double(h->out.scale);
}

template <class S>
void state(void* hv, double* x_r, double* xr_dot, double* xr_ddot, double* theta_hat,
           int* started, int* faulted) {
  const auto& t = static_cast<Handle<S>*>(hv)->tick;
  out<S>(t.x_r(), x_r);
  out<S>(t.xr_dot(), xr_dot);
  out<S>(t.xr_ddot(), xr_ddot);
  out<S>(t.theta_hat(), theta_hat);
  if (started) *started = t.started();
  if (faulted) *faulted = t.faulted();
}

template <class S>
long run(void* hv, long n_ticks, const double* meas, const double* sp, double* log) {
  Handle<S>* h = static_cast<Handle<S>*>(hv);
  for (long k = 0; k < n_ticks; ++k) {
    const double* m = meas + (POSE + 6) * k;
    double* row = log + static_cast<long>(N_LOG) * k;
    unsigned flags =
        h->tick.step(in<S, POSE>(m), in<S, 6>(m + POSE), in<S, POSE>(sp + POSE * k), h->out);
    const auto& o = h->out;
    const auto& t = h->tick;
    double* p = row;
    out<S>(o.tau, p), p += 6;
    out<S>(o.tau_achieved, p), p += 6;
    out<S>(o.f, p), p += NT;
    out<S>(o.n, p), p += NT;
    *p++ = Tr<S>::to_double(o.V);
    *p++ = Tr<S>::to_double(o.L);
    *p++ = Tr<S>::to_double(o.sigma_norm);
    *p++ = Tr<S>::to_double(o.wrench_error);
    *p++ = Tr<S>::to_double(o.scale);
    *p++ = static_cast<double>(flags);
    out<S>(t.x_r(), p), p += POSE;
    out<S>(t.xr_dot(), p), p += 6;
    out<S>(t.xr_ddot(), p), p += 6;
    out<S>(t.theta_hat(), p), p += NB;
    *p++ = t.started() ? 1.0 : 0.0;
    *p++ = static_cast<double>(Tr<S>::overflows());
  }
  return n_ticks;
}

template <class S>
const char* constant(void* hv, int i, double* exact, double* stored, int* overflow) {
  Handle<S>* h = static_cast<Handle<S>*>(hv);
  if (i == 0 || h->constants.empty()) h->constants = h->tick.constants();
  if (i < 0 || i >= static_cast<int>(h->constants.size())) return nullptr;
  const uvac::eigen::ConstantRecord& c = h->constants[i];
  if (exact) *exact = c.exact;
  if (stored) *stored = c.stored;
  if (overflow) *overflow = c.overflow;
  return c.name.c_str();
}

template <class S>
int range(void* hv, int i, double* mn, double* mx, long long* count, long long* nonfinite,
          long long* overflows) {
  if (i < 0 || i >= uvac::eigen::N_SIGNALS) return -1;
  const auto& r = static_cast<Handle<S>*>(hv)->tick.ranges();
  if (mn) *mn = r.min(i);
  if (mx) *mx = r.max(i);
  if (count) *count = r.count(i);
  if (nonfinite) *nonfinite = r.nonfinite(i);
  if (overflows) *overflows = r.overflows(i);
  return 0;
}

}  // namespace

#define UVAC_EIGEN_API(s, S)                                                                   \
  extern "C" {                                                                                 \
  void* uvac_eigen_create_##s(void) { return create<S>(); }                                    \
  void uvac_eigen_destroy_##s(void* h) { delete static_cast<Handle<S>*>(h); }                  \
  int uvac_eigen_configure_##s(void* h, double pitch_margin, double max_position,              \
                               double max_linear_speed, double max_angular_speed,              \
                               int safe_output, int adaptive, int start_at_setpoint,           \
                               int diagnostics_every, int anti_windup,                         \
                               const double* theta_hat0) {                                     \
    return configure<S>(h, pitch_margin, max_position, max_linear_speed, max_angular_speed,    \
                        safe_output, adaptive, start_at_setpoint, diagnostics_every,           \
                        anti_windup, theta_hat0);                                              \
  }                                                                                            \
  unsigned uvac_eigen_step_##s(void* h, const double* eta, const double* nu,                   \
                               const double* x_d, double* tau, double* f, double* n,           \
                               double* V, double* L) {                                         \
    return step<S>(h, eta, nu, x_d, tau, f, n, V, L);                                          \
  }                                                                                            \
  void uvac_eigen_last_output_##s(void* h, double* tau_achieved, double* sigma_norm,           \
                                  double* wrench_error, double* scale) {                       \
    last_output<S>(h, tau_achieved, sigma_norm, wrench_error, scale);                          \
  }                                                                                            \
  void uvac_eigen_state_##s(void* h, double* x_r, double* xr_dot, double* xr_ddot,             \
                            double* theta_hat, int* started, int* faulted) {                   \
    state<S>(h, x_r, xr_dot, xr_ddot, theta_hat, started, faulted);                            \
  }                                                                                            \
  long uvac_eigen_run_##s(void* h, long n_ticks, const double* meas, const double* sp,         \
                          double* log) {                                                       \
    return run<S>(h, n_ticks, meas, sp, log);                                                  \
  }                                                                                            \
  int uvac_eigen_range_##s(void* h, int i, double* mn, double* mx, long long* count,           \
                           long long* nonfinite, long long* overflows) {                       \
    return range<S>(h, i, mn, mx, count, nonfinite, overflows);                                \
  }                                                                                            \
  void uvac_eigen_reset_ranges_##s(void* h) { static_cast<Handle<S>*>(h)->tick.ranges().reset(); } \
  void uvac_eigen_record_ranges_##s(void* h, int on) {                                         \
    static_cast<Handle<S>*>(h)->tick.ranges().enabled = on != 0;                               \
  }                                                                                            \
  long long uvac_eigen_overflows_##s(void) { return Tr<S>::overflows(); }                      \
  void uvac_eigen_reset_overflows_##s(void) { Tr<S>::reset_overflows(); }                      \
  double uvac_eigen_command_##s(void* h, int i, double f) {                                   \
    return Tr<S>::to_double(static_cast<Handle<S>*>(h)->tick.command(i, Tr<S>::from_double(f))); \
  }                                                                                            \
  double uvac_eigen_thrust_##s(void* h, int i, double n) {                                     \
    return Tr<S>::to_double(static_cast<Handle<S>*>(h)->tick.thrust(i, Tr<S>::from_double(n))); \
  }                                                                                            \
  int uvac_eigen_n_constants_##s(void* h) {                                                    \
    return static_cast<int>(static_cast<Handle<S>*>(h)->tick.constants().size());              \
  }                                                                                            \
  const char* uvac_eigen_constant_##s(void* h, int i, double* exact, double* stored,           \
                                      int* overflow) {                                         \
    return constant<S>(h, i, exact, stored, overflow);                                         \
  }                                                                                            \
  int uvac_eigen_bisection_iterations_##s(void* h) {                                           \
    return static_cast<Handle<S>*>(h)->tick.bisection_iterations();                            \
  }                                                                                            \
  }

// UVAC_EIGEN_PART splits the build into translation units compiled in parallel and linked
// together: 0 (default) everything, 1 double + the common functions, 3 float, 2 q64 + q32.
// UVAC_EIGEN_HELD: the scalars linked into the library (bits: 1 double, 2 float, 4 q64 + q32),
// for uvac_eigen_has_scalar(); a build may leave out float and fixed point.
#ifndef UVAC_EIGEN_PART
#define UVAC_EIGEN_PART 0
#endif
#ifndef UVAC_EIGEN_HELD
#define UVAC_EIGEN_HELD 7
#endif

#if UVAC_EIGEN_PART == 0 || UVAC_EIGEN_PART == 1
UVAC_EIGEN_API(double, double)
#endif
#if UVAC_EIGEN_PART == 0 || UVAC_EIGEN_PART == 3
UVAC_EIGEN_API(float, float)
#endif
#if UVAC_EIGEN_HAVE_FIXED && (UVAC_EIGEN_PART == 0 || UVAC_EIGEN_PART == 2)
UVAC_EIGEN_API(q64, uvac::Q64)
UVAC_EIGEN_API(q32, uvac::Q32)
#endif

#if UVAC_EIGEN_PART == 0 || UVAC_EIGEN_PART == 1
extern "C" {
int uvac_eigen_n_signals(void) { return uvac::eigen::N_SIGNALS; }
const char* uvac_eigen_signal_name(int i) { return uvac::eigen::signal_name(i); }
void uvac_eigen_sizes(int* n_b, int* n_thrusters, int* n_controlled, int* n_log) {
  if (n_b) *n_b = NB;
  if (n_thrusters) *n_thrusters = NT;
  if (n_controlled) *n_controlled = UVAC_EIGEN_NC;
  if (n_log) *n_log = N_LOG;
}
int uvac_eigen_pose_size(void) { return POSE; }
const char* uvac_eigen_vehicle_name(void) { return UVAC_EIGEN_VEHICLE_NAME; }
const char* uvac_eigen_spec_hash(void) { return UVAC_EIGEN_SPEC_HASH; }
int uvac_eigen_has_scalar(const char* s) {
  const std::string n(s ? s : "");
  if (n == "double") return 1;
  if (n == "float") return (UVAC_EIGEN_HELD & 2) != 0;
  if (n == "q64" || n == "q32") return UVAC_EIGEN_HAVE_FIXED && (UVAC_EIGEN_HELD & 4) != 0;
  return 0;
}
const char* uvac_eigen_last_error(void) { return last_error.c_str(); }
const char* uvac_eigen_config_error(int code) { return uvac::eigen::config_error(code); }
}
#endif
