// fixed_point.hpp - a saturating two's-complement fixed-point scalar usable as an Eigen Scalar.
//
// uvac::Fixed<Raw, Wide, Frac> stores value = raw / 2^Frac in a signed integer Raw. Every
// operation is computed exactly in Wide (at least twice as wide as Raw), rounded to nearest
// (ties away from zero) and SATURATED to [min, max] on overflow, incrementing an overflow
// counter instead of wrapping. The maths functions (sqrt, sin, cos, floor, ceil, ...) are pure
// integer arithmetic - nothing goes through double - so the results are what an FPU-less
// target computing the same algorithm would produce, bit for bit.
//
// Purpose: the Eigen re-implementation of the control tick (uvac_tick.hpp) is templated on its
// Scalar; instantiating it with Q64/Q32 measures how much precision/range a fixed-point port of
// the controller needs, and where it overflows.
//
//   using Q64 = Fixed<std::int64_t, __int128, 32>;     // Q31.32: range +-2^31,  LSB 2.3e-10
//   using Q32 = Fixed<std::int32_t, std::int64_t, 16>; // Q15.16: range +-32768, LSB 1.5e-5
//
// Measured accuracy (test_fixed_point.cpp, 200k random operands per figure, against a
// long-double reference and against exact integer residuals; LSB = 2^-Frac):
//   + - unary-        exact (0 LSB) when no overflow
//   * / reciprocal    correctly rounded: <= 0.5 LSB (residual checked exactly in Wide)
//   sqrt              correctly rounded: <= 0.5 LSB (checked exactly in Wide)
//   sin cos           Q64 0.500 LSB, Q32 0.50005 LSB, Q8.24 0.52 LSB, Q7.8 0.515 LSB, both for
//                     |x| <= 100 and over the whole range (the final rounding dominates)
//   floor ceil abs    exact
//   Eigen 6x6 A*v, A*B, dot, squaredNorm <= 3 LSB (6 roundings); LDLT/LLT/PartialPivLU 6x6
//                     SPD solves within ~1.3 * cond(M) * max(1,|x|) LSB of double on the same data
// Eigen: works with Matrix products, transpose, dot, norm, squaredNorm, cwiseAbs, Zero,
// Identity, Random (see random_impl below), scalar*matrix with double literals (Eigen promotes
// them through the implicit constructor), llt(), ldlt(), partialPivLu(); fullPivLu,
// householderQr, colPivHouseholderQr, jacobiSvd, SelfAdjointEigenSolver, inverse() compile too.
// Calling convention in templated code: unqualified calls after `using std::sqrt;` etc. (ADL
// finds ours); std::sqrt(x) written qualified does not compile for Fixed.
// Header-only, C++17, no exceptions; Q64 needs GCC/Clang's __int128.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <type_traits>

namespace uvac {

// One overflow counter per thread. This harness is a host verification tool (it runs the tick
// in fixed point to measure it), so a thread_local counter is acceptable; firmware would use a
// status flag in its state struct instead. Tests read it after a tick: non-zero = saturation.
inline std::uint64_t& fixed_overflows() {
  thread_local std::uint64_t count = 0;
  return count;
}
inline void reset_fixed_overflows() { fixed_overflows() = 0; }

namespace detail {

// w / 2^n rounded to nearest, ties away from zero. Works on magnitudes so that no negative
// value is ever shifted (implementation-defined before C++20) and rounding is symmetric.
template <class W>
constexpr W round_shift(W w, int n) {
  if (n == 0) return w;
  const W half = W(1) << (n - 1);
  return w >= 0 ? (w + half) >> n : -((-w + half) >> n);
}

template <class W>
constexpr W wabs(W w) { return w < 0 ? -w : w; }

// floor(sqrt(n)) for 0 <= n, bit by bit (one result bit per iteration, no division).
template <class W>
constexpr W isqrt(W n) {
  W res = 0;
  W bit = W(1) << (int(sizeof(W)) * 8 - 2);  // highest power of four that is positive in W
  while (bit > n) bit >>= 2;
  while (bit != 0) {
    if (n >= res + bit) {
      n -= res + bit;
      res = (res >> 1) + bit;
    } else {
      res >>= 1;
    }
    bit >>= 2;
  }
  return res;
}

// round(pi/2 * 2^S) for 0 <= S <= 124, from pi/2 * 2^124 = H * 2^64 + L (125 bits, checked
// against mpmath). Lets every Wide get pi/2 to its own precision without floating point.
template <class W, int S>
constexpr W half_pi_scaled() {
  static_assert(S >= 0 && S <= 124, "pi/2 is stored to 124 fractional bits");
  constexpr std::uint64_t H = 0x1921FB54442D1846ULL, L = 0x9898CC51701B839AULL;
  if constexpr (S <= 60) {
    constexpr int sh = 60 - S;
    if constexpr (sh == 0) return W(H + (L >> 63));
    else return W(((H >> (sh - 1)) + 1) >> 1);
  } else {
    constexpr int e = S - 60;  // 1..64 bits of L are kept
    if constexpr (e == 64) return (W(H) << 64) + W(L);
    else return (W(H) << e) + ((W(L >> (63 - e)) + 1) >> 1);
  }
}

}  // namespace detail

template <typename Raw, typename Wide, int Frac>
class Fixed {
  static_assert(std::is_integral<Raw>::value && std::is_signed<Raw>::value, "Raw: signed integer");
  static_assert(sizeof(Wide) >= 2 * sizeof(Raw), "Wide must hold the exact product of two Raws");
  static_assert(Frac >= 0 && Frac < std::numeric_limits<Raw>::digits, "0 <= Frac < bits(Raw)-1");

 public:
  using raw_type = Raw;
  using wide_type = Wide;
  static constexpr int frac_bits = Frac;
  static constexpr int raw_bits = std::numeric_limits<Raw>::digits + 1;
  static constexpr Raw raw_max = std::numeric_limits<Raw>::max();
  static constexpr Raw raw_min = std::numeric_limits<Raw>::min();
  static constexpr Wide one_raw = Wide(1) << Frac;  // raw value of 1.0 (may exceed Raw)

  constexpr Fixed() : r_(0) {}
  // Implicit on purpose: templated code writes Scalar(0.5), Scalar(2), x * 2.0.
  Fixed(double d) : r_(raw_from_double(d)) {}
  template <class I, typename std::enable_if<std::is_integral<I>::value, int>::type = 0>
  Fixed(I i) : r_(raw_from_int(i)) {}

  static constexpr Fixed from_raw(Raw r) {
    Fixed f;
    f.r_ = r;
    return f;
  }
  // A Wide value in raw units (i.e. scaled by 2^Frac), saturated to Raw with overflow counting.
  static Fixed from_wide(Wide w) {
    if (w > Wide(raw_max)) return overflow(raw_max);
    if (w < Wide(raw_min)) return overflow(raw_min);
    return from_raw(Raw(w));
  }
  static constexpr Fixed max() { return from_raw(raw_max); }
  static constexpr Fixed lowest() { return from_raw(raw_min); }  // most negative
  static constexpr Fixed lsb() { return from_raw(1); }

  constexpr Raw raw() const { return r_; }
  double to_double() const { return std::ldexp(static_cast<double>(r_), -Frac); }
  explicit operator double() const { return to_double(); }
  explicit operator float() const { return static_cast<float>(to_double()); }
  explicit operator long double() const { return std::ldexp(static_cast<long double>(r_), -Frac); }

  friend Fixed operator+(Fixed a, Fixed b) { return from_wide(Wide(a.r_) + Wide(b.r_)); }
  friend Fixed operator-(Fixed a, Fixed b) { return from_wide(Wide(a.r_) - Wide(b.r_)); }
  friend Fixed operator-(Fixed a) { return from_wide(-Wide(a.r_)); }  // -min saturates to max
  friend Fixed operator+(Fixed a) { return a; }
  // Exact product in Wide (2*bits(Raw) fits), then one rounding back to Frac bits.
  friend Fixed operator*(Fixed a, Fixed b) {
    return from_wide(detail::round_shift(Wide(a.r_) * Wide(b.r_), Frac));
  }
  // (a * 2^Frac) / b in Wide, quotient rounded to nearest using the exact remainder.
  friend Fixed operator/(Fixed a, Fixed b) {
    if (b.r_ == 0) return overflow(a.r_ < 0 ? raw_min : raw_max);  // 0/0 -> +max
    const Wide n = Wide(a.r_) * one_raw, d = Wide(b.r_);
    Wide q = n / d;
    const Wide rem = n % d;  // |rem| < |d|, so 2|rem| cannot overflow Wide
    if (2 * detail::wabs(rem) >= detail::wabs(d)) q += ((n < 0) != (d < 0)) ? -1 : 1;
    return from_wide(q);
  }
  Fixed& operator+=(Fixed o) { return *this = *this + o; }
  Fixed& operator-=(Fixed o) { return *this = *this - o; }
  Fixed& operator*=(Fixed o) { return *this = *this * o; }
  Fixed& operator/=(Fixed o) { return *this = *this / o; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.r_ == b.r_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.r_ != b.r_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.r_ < b.r_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.r_ <= b.r_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.r_ > b.r_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.r_ >= b.r_; }

  friend std::ostream& operator<<(std::ostream& os, Fixed x) { return os << x.to_double(); }

 private:
  static Fixed overflow(Raw saturated) {
    ++fixed_overflows();
    return from_raw(saturated);
  }
  // Scaling by 2^Frac is exact in double, so the only rounding is std::round (ties away).
  static Raw raw_from_double(double d) {
    if (std::isnan(d)) return overflow(0).r_;
    const double s = std::round(std::ldexp(d, Frac));
    const double lim = std::ldexp(1.0, raw_bits - 1);  // 2^(bits-1), exact; raw_max < lim
    if (s >= lim) return overflow(raw_max).r_;
    if (s < -lim) return overflow(raw_min).r_;
    return static_cast<Raw>(s);
  }
  template <class I>
  static Raw raw_from_int(I i) {
    constexpr Wide max_int = Wide(raw_max) >> Frac;  // largest representable integer
    constexpr Wide min_int = -max_int - 1;           // = raw_min / 2^Frac exactly
    if constexpr (std::is_signed<I>::value) {  // compare in the wider of I and Wide
      using C = typename std::conditional<(sizeof(I) > sizeof(Wide)), I, Wide>::type;
      if (C(i) > C(max_int)) return overflow(raw_max).r_;
      if (C(i) < C(min_int)) return overflow(raw_min).r_;
    } else if constexpr (sizeof(I) >= sizeof(Wide)) {  // max_int (< 2^(bits(Wide)-1)) fits I
      if (i > static_cast<I>(max_int)) return overflow(raw_max).r_;
    } else {
      if (Wide(i) > max_int) return overflow(raw_max).r_;
    }
    return static_cast<Raw>(Wide(i) * one_raw);
  }

  Raw r_;
};

// __extension__: keeps -Wpedantic quiet about the (GCC/Clang) 128-bit integer.
__extension__ typedef __int128 int128;
using Q64 = Fixed<std::int64_t, int128, 32>;        // Q31.32
using Q32 = Fixed<std::int32_t, std::int64_t, 16>;  // Q15.16

// ---- maths: free functions found by ADL (write `using std::sqrt; sqrt(x)` in templates) ----

template <class R, class W, int F>
Fixed<R, W, F> abs(Fixed<R, W, F> x) { return x.raw() < 0 ? -x : x; }  // abs(min) saturates
template <class R, class W, int F>
Fixed<R, W, F> fabs(Fixed<R, W, F> x) { return abs(x); }
template <class R, class W, int F>
constexpr bool isfinite(Fixed<R, W, F>) { return true; }  // no inf/NaN: overflow saturates
template <class R, class W, int F>
constexpr bool isnan(Fixed<R, W, F>) { return false; }
template <class R, class W, int F>
constexpr bool isinf(Fixed<R, W, F>) { return false; }

// Exact: integer part by truncating division, corrected towards -inf for negative remainders.
template <class R, class W, int F>
Fixed<R, W, F> floor(Fixed<R, W, F> x) {
  using T = Fixed<R, W, F>;
  W q = W(x.raw()) / T::one_raw;
  if (W(x.raw()) % T::one_raw < 0) --q;
  return T::from_raw(R(q * T::one_raw));  // >= raw_min, never overflows
}
template <class R, class W, int F>
Fixed<R, W, F> ceil(Fixed<R, W, F> x) {
  using T = Fixed<R, W, F>;
  W q = W(x.raw()) / T::one_raw;
  if (W(x.raw()) % T::one_raw > 0) ++q;
  return T::from_wide(q * T::one_raw);  // ceil(max) is not representable: saturates, counted
}

// sqrt(raw / 2^F) * 2^F = sqrt(raw * 2^F): an integer square root of the Wide value, then
// rounded to nearest. Domain error (x < 0) returns 0 and counts an overflow.
template <class R, class W, int F>
Fixed<R, W, F> sqrt(Fixed<R, W, F> x) {
  using T = Fixed<R, W, F>;
  if (x.raw() < 0) {
    ++fixed_overflows();
    return T(0);
  }
  const W n = W(x.raw()) * T::one_raw;
  W s = detail::isqrt(n);
  // sqrt(n) >= s + 1/2  <=>  n >= s^2 + s + 1/4  <=>  n - s^2 > s   (n integer; no exact tie)
  if (n - s * s > s) ++s;
  return T::from_wide(s);
}

template <class R, class W, int F>
Fixed<R, W, F> reciprocal(Fixed<R, W, F> x) { return Fixed<R, W, F>(1) / x; }

namespace detail {

// sin(x + shift * pi/2). Internal format Q.P with P = bits(W)/2 - 2 (62 for __int128, 30 for
// int64), so a product of two values of magnitude <= 1 fits W exactly; P - F guard bits.
//  1. k = round(x / (pi/2)), r = x - k*pi/2 with pi/2 split Cody-Waite style into a Q.P part
//     and a Q.2P residual, so the reduction stays accurate for |x| up to max (k*pi/2 error
//     < k * 2^-2P). |r| <= pi/4 (+ rounding).
//  2. Taylor series of sin(r) through r^15 and cos(r) through r^16 by Horner in r^2: on
//     |r| <= 0.8 the truncation is < 0.8^17/17! ~ 5e-17 (Q64 LSB = 2.3e-10), and each of the
//     ~10 roundings costs 2^-(P+1). Minimax would save terms; Taylor is simple and exact enough.
//  3. Pick +-sin/+-cos by quadrant (k + shift) mod 4, round Q.P -> Q.F once (<= 0.5 LSB).
template <class W, int P>
struct TrigCoeffs {  // round(2^P / n!) for n = 0..16
  W inv_fact[17];
  constexpr TrigCoeffs() : inv_fact{} {
    using Big = typename std::conditional<(sizeof(W) > sizeof(long long)), W, long long>::type;
    Big f = 1;  // 16! needs 45 bits: more than a 32-bit Wide
    for (int n = 0; n <= 16; ++n) {
      if (n > 0) f *= n;
      inv_fact[n] = W(((Big(1) << P) + f / 2) / f);
    }
  }
};

template <class R, class W, int F>
Fixed<R, W, F> sin_quadrant(Fixed<R, W, F> x, int shift) {
  constexpr int P = int(sizeof(W)) * 4 - 2;
  static_assert(F <= P, "sin/cos need Frac <= bits(Wide)/2 - 2");
  constexpr int G = P - F;
  constexpr W c_hi = half_pi_scaled<W, P>();                      // pi/2 in Q.P
  constexpr W c_lo = half_pi_scaled<W, 2 * P>() - (c_hi << P);  // remainder, in Q.2P
  static constexpr TrigCoeffs<W, P> tab{};

  const W xp = W(x.raw()) * (W(1) << G);  // x in Q.P, exact
  W k = xp / c_hi;
  if (2 * wabs(xp % c_hi) >= c_hi) k += xp < 0 ? -1 : 1;
  const W r = xp - k * c_hi - round_shift(k * c_lo, P);

  const W r2 = round_shift(r * r, P);
  W s = 0, c = 0;
  for (int j = 7; j >= 0; --j)  // sin(r)/r = sum (-1)^j r^2j / (2j+1)!
    s = ((j & 1) ? -tab.inv_fact[2 * j + 1] : tab.inv_fact[2 * j + 1]) + round_shift(r2 * s, P);
  s = round_shift(r * s, P);
  for (int j = 8; j >= 0; --j)  // cos(r) = sum (-1)^j r^2j / (2j)!
    c = ((j & 1) ? -tab.inv_fact[2 * j] : tab.inv_fact[2 * j]) + round_shift(r2 * c, P);

  const int q = int(((k % 4) + 4 + shift) % 4);
  const W v = q == 0 ? s : q == 1 ? c : q == 2 ? -s : -c;
  return Fixed<R, W, F>::from_wide(round_shift(v, G));  // |v| <= 1: saturates only if 1 > max
}

}  // namespace detail

template <class R, class W, int F>
Fixed<R, W, F> sin(Fixed<R, W, F> x) { return detail::sin_quadrant(x, 0); }
template <class R, class W, int F>
Fixed<R, W, F> cos(Fixed<R, W, F> x) { return detail::sin_quadrant(x, 1); }

// ---- helpers so that reports can express errors in LSB for any Scalar ----

template <class S>
struct is_fixed : std::false_type {};
template <class R, class W, int F>
struct is_fixed<Fixed<R, W, F>> : std::true_type {};
template <class S>
inline constexpr bool is_fixed_v = is_fixed<S>::value;

// Fractional bits: Frac for Fixed, mantissa bits for float/double (so lsb<S>() == 2^-bits, i.e.
// the fixed LSB or the floating-point epsilon).
template <class S>
inline constexpr int fixed_frac_bits = std::numeric_limits<S>::digits - 1;
template <class R, class W, int F>
inline constexpr int fixed_frac_bits<Fixed<R, W, F>> = F;

template <class S>
constexpr double lsb() {
  double v = 1.0;
  for (int i = 0; i < fixed_frac_bits<S>; ++i) v *= 0.5;
  return v;
}
template <class S>
constexpr double max_value() {
  if constexpr (is_fixed_v<S>) return double(S::raw_max) * lsb<S>();
  else return double(std::numeric_limits<S>::max());
}
template <class S>
double to_double(const S& x) {
  if constexpr (is_fixed_v<S>) return x.to_double();
  else return static_cast<double>(x);
}

}  // namespace uvac

// Exact, bounded, no inf/NaN. min() is the smallest positive value, as for floating types
// (Eigen's LDLT uses numeric_limits::min() as its pivot tolerance). digits/digits10 count the
// value bits like for integers (digits = bits(Raw) - 1).
template <class R, class W, int F>
struct std::numeric_limits<uvac::Fixed<R, W, F>> {
  using T = uvac::Fixed<R, W, F>;

  static constexpr bool is_specialized = true;
  static constexpr bool is_signed = true, is_integer = false, is_exact = true;
  static constexpr bool has_infinity = false, has_quiet_NaN = false, has_signaling_NaN = false;
  static constexpr std::float_denorm_style has_denorm = std::denorm_absent;
  static constexpr bool has_denorm_loss = false, is_iec559 = false, is_bounded = true;
  static constexpr bool is_modulo = false, traps = false, tinyness_before = false;
  static constexpr std::float_round_style round_style = std::round_to_nearest;
  static constexpr int radix = 2, digits = std::numeric_limits<R>::digits;
  static constexpr int digits10 = digits * 30103 / 100000, max_digits10 = digits10 + 2;
  static constexpr int min_exponent = 0, min_exponent10 = 0, max_exponent = 0, max_exponent10 = 0;
  static constexpr T min() noexcept { return T::from_raw(1); }
  static constexpr T max() noexcept { return T::max(); }
  static constexpr T lowest() noexcept { return T::lowest(); }
  static constexpr T epsilon() noexcept { return T::from_raw(1); }
  static constexpr T round_error() noexcept { return T::from_raw(1); }  // 1/2 LSB, rounded up
  static constexpr T infinity() noexcept { return T::max(); }
  static constexpr T quiet_NaN() noexcept { return T(); }
  static constexpr T signaling_NaN() noexcept { return T(); }
  static constexpr T denorm_min() noexcept { return T::from_raw(1); }
};

namespace Eigen {
// Packet size 1 (not vectorised), so Eigen uses its generic scalar kernels with our operators.
template <class R, class W, int F>
struct NumTraits<uvac::Fixed<R, W, F>> : GenericNumTraits<uvac::Fixed<R, W, F>> {
  using T = uvac::Fixed<R, W, F>;
  typedef T Real;
  typedef T NonInteger;
  typedef T Literal;
  typedef T Nested;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,  // trivially copyable: Eigen may memcpy it
    ReadCost = 1,
    AddCost = 1,
    MulCost = 2
  };
  static inline T epsilon() { return T::from_raw(1); }
  static inline T dummy_precision() { return T::from_raw(8); }  // isApprox() etc.: 8 LSB
  static inline T highest() { return T::max(); }
  static inline T lowest() { return T::lowest(); }
  static inline T infinity() { return T::max(); }
  static inline T quiet_NaN() { return T(); }
  static inline int digits10() { return std::numeric_limits<T>::digits10; }
  static inline int digits() { return std::numeric_limits<T>::digits; }
  static inline int max_digits10() { return std::numeric_limits<T>::max_digits10; }
};

namespace internal {
// Matrix::Random(): Eigen's generic version computes Scalar(RAND_MAX) (2^31 - 1), which
// saturates every format here; draw uniformly on the raw grid instead (test utility only).
template <class R, class W, int F>
struct random_impl<uvac::Fixed<R, W, F>> {
  using T = uvac::Fixed<R, W, F>;
  static inline T run(const T& x, const T& y) {
    const long double u = static_cast<long double>(std::rand()) / RAND_MAX;
    const long double lo = x.raw(), hi = y.raw();
    return T::from_raw(static_cast<R>(std::llround(lo + u * (hi - lo))));
  }
  static inline T run() { return run(T(-1), T(1)); }
};
}  // namespace internal
}  // namespace Eigen
