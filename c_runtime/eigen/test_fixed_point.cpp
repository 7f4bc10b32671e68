// test_fixed_point.cpp - self-checking test of uvac::Fixed (fixed_point.hpp).
//
// Build: g++ -std=c++17 -O2 -Wall -Wextra -Werror -I/usr/include/eigen3 test_fixed_point.cpp
// Prints one line per measured figure,
//     figure <format> <name> <value> <limit> ok|FAIL
// (value must be <= limit), "check ... FAIL" lines for violated exact properties, and a summary.
// Exit status: 0 when everything passed, 1 otherwise. tests/test_fixed_point.py runs it.
//
// References: long double (x86-64: 64-bit mantissa, so every Q64 value is exact in it) for the
// maths figures; exact integer residuals in Wide for the "correctly rounded" claims, which do
// not depend on any floating-point reference at all.
#include "fixed_point.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using uvac::Fixed;
using uvac::Q32;
using uvac::Q64;
using Q8_24 = Fixed<std::int32_t, std::int64_t, 24>;  // deliberately narrow: range +-128
using Q7_8 = Fixed<std::int16_t, std::int32_t, 8>;    // 16-bit storage, 32-bit Wide

namespace {

int g_checks = 0, g_failures = 0;

void check(bool ok, const std::string& fmt, const char* what) {
  ++g_checks;
  if (!ok) {
    ++g_failures;
    std::printf("check %s %s FAIL\n", fmt.c_str(), what);
  }
}
#define CHECK(fmt, cond) check((cond), (fmt), #cond)

void figure(const std::string& fmt, const char* name, double value, double limit) {
  ++g_checks;
  const bool ok = value <= limit;
  if (!ok) ++g_failures;
  std::printf("figure %s %s %.6g %.6g %s\n", fmt.c_str(), name, value, limit, ok ? "ok" : "FAIL");
}

std::mt19937_64 rng(20240607);

template <class T>
long double ld(T x) { return static_cast<long double>(x); }

template <class T>
double err_lsb(T got, long double ref) {
  return double(std::fabs(ld(got) - ref) * std::ldexp(1.0L, T::frac_bits));
}

template <class W>
W wabs(W w) { return w < 0 ? -w : w; }

// Half the draws uniform in [-m, m], half log-uniform in magnitude between 1 LSB and m, so that
// small operands (where relative errors are large) are exercised too.
template <class T>
T rand_val(long double m, bool nonneg = false) {
  std::uniform_real_distribution<long double> u(-1.0L, 1.0L);
  long double v;
  if (rng() & 1) {
    v = u(rng) * m;
  } else {
    const long double lo = std::log2(uvac::lsb<T>()), hi = std::log2(m);
    v = std::exp2(lo + (hi - lo) * (0.5L + 0.5L * u(rng))) * ((rng() & 2) ? 1 : -1);
  }
  if (nonneg) v = std::fabs(v);
  return T::from_raw(static_cast<typename T::raw_type>(std::llround(std::ldexp(v, T::frac_bits))));
}

// ---------------------------------------------------------------- scalar tests, any format --
template <class T>
void test_scalar(const std::string& f, int n) {
  using R = typename T::raw_type;
  using W = typename T::wide_type;
  constexpr int F = T::frac_bits;
  const double l = uvac::lsb<T>(), mx = uvac::max_value<T>();
  const T one(1);

  // representation, helpers
  CHECK(f, T::from_raw(1).to_double() == std::ldexp(1.0, -F));
  CHECK(f, uvac::fixed_frac_bits<T> == F);
  CHECK(f, uvac::max_value<T>() == T::max().to_double());
  CHECK(f, uvac::to_double(T::from_raw(3)) == 3 * l && uvac::to_double(0.25f) == 0.25);
  CHECK(f, T(3).raw() == R(3) * R(W(1) << F) && T(-7).raw() == R(-7) * R(W(1) << F));
  CHECK(f, T().raw() == 0 && T(0.0).raw() == 0 && T(1.0) == one);
  std::printf("info %s frac_bits=%d lsb=%.6g max=%.10g\n", f.c_str(), F, l, mx);

  // from_double rounds to nearest, ties away from zero
  CHECK(f, T(0.5 * l).raw() == 1 && T(-0.5 * l).raw() == -1);
  CHECK(f, T(0.49 * l).raw() == 0 && T(0.51 * l).raw() == 1 && T(1.5 * l).raw() == 2);
  CHECK(f, T(-2.5 * l).raw() == -3 && T(-2.49 * l).raw() == -2);
  uvac::reset_fixed_overflows();
  double worst = 0;
  int trip_bad = 0;
  const long double exact_lim = std::min<long double>(mx, std::ldexp(1.0L, 52 - F));
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const double d = ud(rng) * double(exact_lim);
    worst = std::max(worst, err_lsb(T(d), d));
    const T x = rand_val<T>(exact_lim);  // |x| < 2^(52-F) is exact in double: must round-trip
    if (T(x.to_double()) != x) ++trip_bad;
  }
  figure(f, "from_double_err_lsb", worst, 0.5);
  figure(f, "round_trip_mismatches", trip_bad, 0);
  CHECK(f, uvac::fixed_overflows() == 0);

  // saturation of conversions, counted
  uvac::reset_fixed_overflows();
  CHECK(f, T(2 * mx) == T::max() && uvac::fixed_overflows() == 1);
  CHECK(f, T(-2 * mx) == T::lowest() && uvac::fixed_overflows() == 2);
  CHECK(f, T(std::nan("")).raw() == 0 && uvac::fixed_overflows() == 3);
  CHECK(f, T(HUGE_VAL) == T::max() && T(-HUGE_VAL) == T::lowest() && uvac::fixed_overflows() == 5);
  CHECK(f, T(static_cast<long long>(2 * mx)) == T::max() && uvac::fixed_overflows() == 6);
  CHECK(f, T(-static_cast<long long>(2 * mx)) == T::lowest() && uvac::fixed_overflows() == 7);
  CHECK(f, T(static_cast<unsigned long long>(2 * mx)) == T::max() && uvac::fixed_overflows() == 8);
  CHECK(f, T(mx) == T::max() && uvac::fixed_overflows() - 8 <= 1);  // double(max) may round up

  // + - * / on random in-range operands
  uvac::reset_fixed_overflows();
  double e_add = 0, e_sub = 0, e_mul = 0, e_div = 0, r_mul = 0, r_div = 0;
  int exact_bad = 0;
  const long double sq = std::sqrt((long double)mx) * 0.9L;
  for (int i = 0; i < n; ++i) {
    T a = rand_val<T>(mx / 2), b = rand_val<T>(mx / 2);
    e_add = std::max(e_add, err_lsb(a + b, ld(a) + ld(b)));
    e_sub = std::max(e_sub, err_lsb(a - b, ld(a) - ld(b)));
    if ((a + b).raw() != a.raw() + b.raw() || (a - b).raw() != a.raw() - b.raw()) ++exact_bad;
    T c = a;
    c += b;
    if (c != a + b) ++exact_bad;
    c = a;
    c -= b;
    if (c != a - b) ++exact_bad;
    if ((a < b) != (ld(a) < ld(b)) || (a >= b) != (ld(a) >= ld(b)) || (a == b) != (ld(a) == ld(b)))
      ++exact_bad;

    // products: both operands ~sqrt(max), or one large and one below 1
    if (i & 1) a = rand_val<T>(sq), b = rand_val<T>(sq);
    else a = rand_val<T>(mx * 0.9), b = rand_val<T>(0.9L);
    const T p = a * b;
    e_mul = std::max(e_mul, err_lsb(p, ld(a) * ld(b)));
    const W res = W(p.raw()) * T::one_raw - W(a.raw()) * W(b.raw());  // exact, in LSB*2^F
    r_mul = std::max(r_mul, double(wabs(res)) / double(T::one_raw));
    c = a;
    c *= b;
    if (c != p) ++exact_bad;

    // quotients in range
    a = rand_val<T>(mx * 0.9);
    b = rand_val<T>(mx);
    if (b.raw() == 0 || std::fabs(ld(a) / ld(b)) > 0.9L * mx) continue;
    const T q = a / b;
    e_div = std::max(e_div, err_lsb(q, ld(a) / ld(b)));
    const W rq = W(q.raw()) * W(b.raw()) - W(a.raw()) * T::one_raw;  // |rq| <= |b|/2 if rounded
    r_div = std::max(r_div, double(wabs(rq)) / double(wabs(W(b.raw()))));
    c = a;
    c /= b;
    if (c != q) ++exact_bad;
  }
  figure(f, "add_err_lsb", e_add, 0);
  figure(f, "sub_err_lsb", e_sub, 0);
  figure(f, "mul_err_lsb", e_mul, 1);
  figure(f, "div_err_lsb", e_div, 1);
  figure(f, "mul_exact_residual_lsb", r_mul, 0.5);
  figure(f, "div_exact_residual_lsb", r_div, 0.5);
  figure(f, "add_sub_cmp_compound_mismatches", exact_bad, 0);
  CHECK(f, uvac::fixed_overflows() == 0);

  // rounding of * and / at ties
  const T u = T::from_raw(1), half(0.5);
  CHECK(f, (u * half).raw() == 1 && (-u * half).raw() == -1 && (T::from_raw(3) * half).raw() == 2);
  CHECK(f, (u * T(0.25)).raw() == 0 && (T::from_raw(-3) * T(0.25)).raw() == -1);
  CHECK(f, (u / T(2)).raw() == 1 && (-u / T(2)).raw() == -1 && (u / T(3)).raw() == 0);
  CHECK(f, (T::from_raw(2) / T(3)).raw() == 1 && (T::from_raw(-2) / T(3)).raw() == -1);

  // overflow: saturated (never wrapped) and counted, one count per saturating operation
  uvac::reset_fixed_overflows();
  const T big(double(sq) * 1.5);
  CHECK(f, big * big == T::max() && uvac::fixed_overflows() == 1);
  CHECK(f, -big * big == T::lowest() && uvac::fixed_overflows() == 2);
  CHECK(f, T::max() + u == T::max() && uvac::fixed_overflows() == 3);
  CHECK(f, T::lowest() - u == T::lowest() && uvac::fixed_overflows() == 4);
  CHECK(f, -T::lowest() == T::max() && uvac::fixed_overflows() == 5);
  CHECK(f, abs(T::lowest()) == T::max() && uvac::fixed_overflows() == 6);
  CHECK(f, one / T(0) == T::max() && uvac::fixed_overflows() == 7);
  CHECK(f, -one / T(0) == T::lowest() && uvac::fixed_overflows() == 8);
  CHECK(f, T(0) / T(0) == T::max() && uvac::fixed_overflows() == 9);
  CHECK(f, T::max() / T(0.5) == T::max() && uvac::fixed_overflows() == 10);
  CHECK(f, T::lowest() / T(0.25) == T::lowest() && uvac::fixed_overflows() == 11);
  CHECK(f, T::max() * T(-2) == T::lowest() && uvac::fixed_overflows() == 12);
  T acc = big;
  acc *= big;
  CHECK(f, acc == T::max() && uvac::fixed_overflows() == 13);
  acc += T::max();
  CHECK(f, acc == T::max() && uvac::fixed_overflows() == 14);

  // sqrt: exact check (2s-1)^2 <= 4n <= (2s+1)^2 with n = raw * 2^F, plus long-double figure
  uvac::reset_fixed_overflows();
  double e_sqrt = 0;
  int sqrt_bad = 0;
  for (int i = 0; i < n; ++i) {
    const T x = rand_val<T>(mx, true);
    const T s = sqrt(x);
    e_sqrt = std::max(e_sqrt, err_lsb(s, std::sqrt(ld(x))));
    const W n4 = 4 * W(x.raw()) * T::one_raw, s2 = 2 * W(s.raw());
    if ((s2 - 1) * (s2 - 1) > n4 || n4 > (s2 + 1) * (s2 + 1)) ++sqrt_bad;
  }
  CHECK(f, sqrt(T(0)) == T(0) && sqrt(one) == one && sqrt(T(4)) == T(2) && sqrt(T(0.25)) == half);
  CHECK(f, uvac::fixed_overflows() == 0);
  CHECK(f, sqrt(-u) == T(0) && uvac::fixed_overflows() == 1);  // domain error: 0, counted
  figure(f, "sqrt_err_lsb", e_sqrt, 0.5 + 1e-4);  // 1e-4: the long-double reference itself
  figure(f, "sqrt_not_correctly_rounded", sqrt_bad, 0);

  // reciprocal on |x| >= 1.2/max, exact residual check like the division
  uvac::reset_fixed_overflows();
  double e_rec = 0, r_rec = 0;
  for (int i = 0; i < n; ++i) {
    const T x = rand_val<T>(mx);
    if (std::fabs(ld(x)) < 1.2L / mx) continue;
    const T y = reciprocal(x);
    e_rec = std::max(e_rec, err_lsb(y, 1.0L / ld(x)));
    const W rq = W(y.raw()) * W(x.raw()) - T::one_raw * T::one_raw;
    r_rec = std::max(r_rec, double(wabs(rq)) / double(wabs(W(x.raw()))));
  }
  figure(f, "reciprocal_err_lsb", e_rec, 0.5 + 1e-4);
  figure(f, "reciprocal_exact_residual_lsb", r_rec, 0.5);
  CHECK(f, uvac::fixed_overflows() == 0);

  // sin / cos: |x| <= 100 (or the whole range if smaller), the whole range, and points next to
  // the reduction boundaries k*pi/4 where the quadrant logic switches
  for (int range = 0; range < 2; ++range) {
    const long double m = range == 0 ? std::min<long double>(100, mx) : mx;
    double es = 0, ec = 0, epy = 0;
    for (int i = 0; i < n; ++i) {
      T x = rand_val<T>(m);
      if (i % 8 == 0) {  // next to a multiple of pi/4
        const long double k = std::round(ld(x) / (M_PIl / 4));
        const long double v = k * (M_PIl / 4) + (long double)(int(rng() % 7) - 3) * l;
        if (std::fabs(v) >= m) continue;
        x = T::from_raw(static_cast<R>(std::llround(std::ldexp(v, F))));
      }
      const T s = sin(x), c = cos(x);
      es = std::max(es, err_lsb(s, std::sin(ld(x))));
      ec = std::max(ec, err_lsb(c, std::cos(ld(x))));
      epy = std::max(epy, err_lsb(s * s + c * c, 1.0L));
    }
    figure(f, range == 0 ? "sin_err_lsb_abs_le_100" : "sin_err_lsb_full_range", es, 1);
    figure(f, range == 0 ? "cos_err_lsb_abs_le_100" : "cos_err_lsb_full_range", ec, 1);
    figure(f, range == 0 ? "sin2_plus_cos2_err_lsb" : "sin2_plus_cos2_err_lsb_full", epy, 4);
  }
  CHECK(f, sin(T(0)) == T(0) && cos(T(0)) == one && uvac::fixed_overflows() == 0);

  // floor / ceil / abs exact over the whole range
  int fc_bad = 0;
  for (int i = 0; i < n; ++i) {
    const T x = rand_val<T>(mx);
    if (ld(floor(x)) != std::floor(ld(x))) ++fc_bad;
    if (std::ceil(ld(x)) <= mx && ld(ceil(x)) != std::ceil(ld(x))) ++fc_bad;
    if (ld(abs(x)) != std::fabs(ld(x)) || fabs(x) != abs(x)) ++fc_bad;
  }
  figure(f, "floor_ceil_abs_mismatches", fc_bad, 0);
  CHECK(f, floor(-u) == -one && ceil(-u) == T(0) && ceil(u) == one && floor(u) == T(0));
  CHECK(f, floor(T(-3)) == T(-3) && ceil(T(-3)) == T(-3) && floor(T::lowest()) == T::lowest());
  CHECK(f, uvac::fixed_overflows() == 0);
  CHECK(f, ceil(T::max()) == T::max() && uvac::fixed_overflows() == 1);
  CHECK(f, isfinite(T::max()) && !isnan(T::lowest()) && !isinf(T(0)));
}

// -------------------------------------------------- the way the tick's templated code calls it --
template <class S>
S generic_kernel(S x) {
  using std::abs;
  using std::ceil;
  using std::cos;
  using std::fabs;
  using std::floor;
  using std::isfinite;
  using std::sin;
  using std::sqrt;
  S y = sqrt(abs(x)) + sin(x) * cos(x) - floor(x) + ceil(x) * S(0.5) + fabs(S(-2));
  if (!isfinite(y)) y = S(0);
  return y / S(3) + (x > S(0) ? S(1) : -S(1));
}

void test_generic() {
  const double xs[] = {-7.25, -1.0, -0.1, 0.0, 0.3, 2.5, 40.0};
  double e64 = 0, e32 = 0;
  for (double x : xs) {
    const double ref = generic_kernel(x);
    CHECK("generic", std::fabs(generic_kernel(float(x)) - ref) < 1e-5);
    e64 = std::max(e64, std::fabs(uvac::to_double(generic_kernel(Q64(x))) - ref) / uvac::lsb<Q64>());
    e32 = std::max(e32, std::fabs(uvac::to_double(generic_kernel(Q32(x))) - ref) / uvac::lsb<Q32>());
  }
  figure("Q64", "generic_kernel_err_lsb", e64, 4);
  figure("Q32", "generic_kernel_err_lsb", e32, 4);
}

// ---------------------------------------------------------------------------- Eigen tests --
// cond_2 of a symmetric positive definite matrix by power iteration on M and on M^-1 (cheaper
// to compile than SelfAdjointEigenSolver; 200 iterations are plenty for a tolerance factor).
double spd_cond(const Eigen::Matrix<double, 6, 6>& m) {
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> f(m);
  Eigen::Matrix<double, 6, 1> a = Eigen::Matrix<double, 6, 1>::Ones(), b = a;
  double hi = 0, lo = 0;
  for (int i = 0; i < 200; ++i) {
    a = m * a;
    hi = a.norm();
    a /= hi;
    b = f.solve(b);
    lo = b.norm();
    b /= lo;
  }
  return hi * lo;
}

template <class T>
void test_eigen(const std::string& f, int trials) {
  using M6 = Eigen::Matrix<T, 6, 6>;
  using V6 = Eigen::Matrix<T, 6, 1>;
  using M6d = Eigen::Matrix<double, 6, 6>;
  using V6d = Eigen::Matrix<double, 6, 1>;
  using MX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using MXd = Eigen::MatrixXd;
  const double l = uvac::lsb<T>();
  auto rnd = [](int r, int c) {  // uniform [-1, 1], drawn in double
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = u(rng);
    return m;
  };
  auto lsb_err = [l](const MXd& a, const MXd& b) { return (a - b).cwiseAbs().maxCoeff() / l; };

  uvac::reset_fixed_overflows();
  double e_mv = 0, e_mm = 0, e_tv = 0, e_dot = 0, e_sq = 0, e_norm = 0, e_gemm = 0, e_sc = 0;
  int exact_bad = 0;
  for (int t = 0; t < trials; ++t) {
    const M6 A = M6d(rnd(6, 6)).template cast<T>(), B = M6d(rnd(6, 6)).template cast<T>();
    const V6 v = V6d(rnd(6, 1)).template cast<T>(), w = V6d(rnd(6, 1)).template cast<T>();
    const M6d Ad = A.template cast<double>(), Bd = B.template cast<double>();  // exact values
    const V6d vd = v.template cast<double>(), wd = w.template cast<double>();
    // each entry is a sum of 6 products, each rounded by <= 0.5 LSB; sums are exact
    e_mv = std::max(e_mv, lsb_err((A * v).template cast<double>(), Ad * vd));
    e_mm = std::max(e_mm, lsb_err((A * B).template cast<double>(), Ad * Bd));
    e_tv = std::max(e_tv, lsb_err((A.transpose() * v).template cast<double>(), Ad.transpose() * vd));
    e_dot = std::max(e_dot, std::fabs(uvac::to_double(v.dot(w)) - vd.dot(wd)) / l);
    e_sq = std::max(e_sq, std::fabs(uvac::to_double(v.squaredNorm()) - vd.squaredNorm()) / l);
    // sqrt adds 0.5 LSB to the squared norm's 3 LSB scaled by 1/(2 norm): report err * norm-ish
    const double nrm_err = std::fabs(uvac::to_double(v.norm()) - vd.norm()) / l;
    e_norm = std::max(e_norm, nrm_err / (0.5 + 1.5 / vd.norm()));
    e_sc = std::max(e_sc, lsb_err((A * T(0.5) + B / T(4)).template cast<double>(), Ad * 0.5 + Bd / 4));
    if ((A.cwiseAbs().template cast<double>() - Ad.cwiseAbs()).cwiseAbs().maxCoeff() != 0) ++exact_bad;
    if (uvac::to_double(A.sum()) != Ad.sum()) ++exact_bad;
    if (!(M6::Identity() * A == A) || !(A + M6::Zero() == A) || !(A.transpose().transpose() == A))
      ++exact_bad;
    // dynamic size: Eigen's general matrix-matrix kernel (gebp) rather than the lazy product
    const MX X = rnd(24, 24).template cast<T>(), Y = rnd(24, 24).template cast<T>();
    e_gemm = std::max(e_gemm, lsb_err((X * Y).template cast<double>(),
                                      X.template cast<double>() * Y.template cast<double>()));
  }
  figure(f, "eigen_matvec_6x6_err_lsb", e_mv, 3);
  figure(f, "eigen_matmat_6x6_err_lsb", e_mm, 3);
  figure(f, "eigen_transpose_matvec_err_lsb", e_tv, 3);
  figure(f, "eigen_dot_err_lsb", e_dot, 3);
  figure(f, "eigen_squaredNorm_err_lsb", e_sq, 3);
  figure(f, "eigen_norm_err_over_bound", e_norm, 1);  // bound: 0.5 + 1.5/norm LSB
  figure(f, "eigen_scalar_ops_err_lsb", e_sc, 1);
  figure(f, "eigen_gemm_24x24_err_lsb", e_gemm, 12);
  figure(f, "eigen_exact_mismatches", exact_bad, 0);
  CHECK(f, uvac::fixed_overflows() == 0);
  const M6 Rn = M6::Random();  // our random_impl: uniform in [-1, 1], no saturation
  CHECK(f, Rn.cwiseAbs().maxCoeff() <= T(1) && Rn.minCoeff() != Rn.maxCoeff());
  CHECK(f, uvac::fixed_overflows() == 0);

  // symmetric positive definite 6x6 solves. M = B B^T / 3 + 0.3 I (condition number <~ 60),
  // rounded to T; the reference is double LDLT on the same rounded M and b. A backward-stable
  // factorisation gives forward error ~ n * cond * |x| LSB, so the figure is normalised by
  // cond(M) * max(1, |x|_inf) and must stay below n = 6.
  double e_ldlt = 0, e_llt = 0, e_lu = 0, rel_ldlt = 0, worst_cond = 0, worst_abs = 0, res_ldlt = 0;
  for (int t = 0; t < trials; ++t) {
    const MXd Bd = rnd(6, 6);
    const M6d Md = Bd * Bd.transpose() / 3 + 0.3 * M6d::Identity();
    const M6 M = Md.template cast<T>();
    const V6 b = V6d(rnd(6, 1)).template cast<T>();
    const M6d Mr = M.template cast<double>();
    const V6d br = b.template cast<double>();
    const V6d xr = Mr.ldlt().solve(br);
    const double cond = spd_cond(Mr);
    const double scale = cond * std::max(1.0, xr.cwiseAbs().maxCoeff());
    worst_cond = std::max(worst_cond, cond);

    const Eigen::LDLT<M6> ldlt(M);
    CHECK(f, ldlt.info() == Eigen::Success && ldlt.isPositive());
    const V6 x1 = ldlt.solve(b);
    const double a1 = lsb_err(x1.template cast<double>(), xr);
    worst_abs = std::max(worst_abs, a1);
    e_ldlt = std::max(e_ldlt, a1 / scale);
    rel_ldlt = std::max(rel_ldlt, (x1.template cast<double>() - xr).norm() / xr.norm());
    res_ldlt = std::max(res_ldlt, lsb_err((M * x1 - b).template cast<double>(), V6d::Zero()));

    const Eigen::LLT<M6> llt(M);
    CHECK(f, llt.info() == Eigen::Success);
    e_llt = std::max(e_llt, lsb_err(llt.solve(b).template cast<double>(), xr) / scale);
    e_lu = std::max(e_lu, lsb_err(M.partialPivLu().solve(b).template cast<double>(), xr) / scale);
  }
  std::printf("info %s spd_solve worst_cond=%.3g worst_ldlt_err_lsb=%.3g\n", f.c_str(), worst_cond,
              worst_abs);
  figure(f, "ldlt_solve_err_lsb_per_cond", e_ldlt, 6);
  figure(f, "llt_solve_err_lsb_per_cond", e_llt, 6);
  figure(f, "partialpivlu_solve_err_lsb_per_cond", e_lu, 6);
  figure(f, "ldlt_solve_rel_err", rel_ldlt, 6 * worst_cond * l);
  figure(f, "ldlt_residual_err_lsb", res_ldlt, 16);
  CHECK(f, uvac::fixed_overflows() == 0);
}

}  // namespace

int main() {
  std::printf("info long_double_mantissa_bits=%d\n", LDBL_MANT_DIG);
  const int n = 200000;
  test_scalar<Q64>("Q64", n);
  test_scalar<Q32>("Q32", n);
  test_scalar<Q8_24>("Q8_24", n);
  test_scalar<Q7_8>("Q7_8", n);
  test_generic();

  // the spot checks of the brief, spelled out
  uvac::reset_fixed_overflows();
  CHECK("Q32", Q32(1e6) == Q32::max() && uvac::fixed_overflows() == 1);
  CHECK("Q8_24", Q8_24(20) * Q8_24(20) == Q8_24::max() && uvac::fixed_overflows() == 2);
  CHECK("Q64", Q64(1e5) * Q64(1e5) == Q64::max() && uvac::fixed_overflows() == 3);

  test_eigen<Q64>("Q64", 200);
  test_eigen<Q32>("Q32", 200);

  std::printf("summary checks=%d failures=%d\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}
