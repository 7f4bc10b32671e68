// The hand-written Eigen tick (c_runtime/eigen/uvac_tick.hpp) timed like the generated one in
// bench_tick.c: same inputs, same sweep, the range recorder compiled out
// (-DUVAC_TICK_NO_RECORDER), diagnostics off (the hot path), built with the C loop's flags. Prints `TICK <repeat> <ns per tick>`.
// -DBENCH_SCALAR=float for the float tick.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "uvac_eigen_vehicle.hpp"

#ifndef BENCH_SCALAR
#define BENCH_SCALAR double
#endif

int main(int argc, char** argv) {
  using S = BENCH_SCALAR;
  using TickT = uvac::eigen::Tick<S, UVAC_EIGEN_NB, UVAC_EIGEN_NT>;
  long n = argc > 1 ? std::atol(argv[1]) : 200000;
  int repeats = argc > 2 ? std::atoi(argv[2]) : 9;
  uvac::eigen::LoopConfig cfg;
  cfg.start_at_setpoint = 1;
  cfg.diagnostics_every = 0;  // the hot path, as the generated tick it is compared with
  TickT tick(uvac_eigen_vehicle(), cfg);
  typename TickT::V6 eta = TickT::V6::Zero(), nu = TickT::V6::Zero(), x_d = TickT::V6::Zero();
  typename TickT::Output out;
  eta[2] = x_d[2] = S(2);
  double sink = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < n; ++k) {
      S s = S(k % 1000) * S(1e-4);
      eta[0] = s;
      eta[5] = S(0.5) * s;
      nu[0] = S(0.1) + s;
      x_d[0] = S(1.0);
      tick.step(eta, nu, x_d, out);
      sink += double(out.n[0]);
    }
    double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    std::printf("TICK %d %.3f\n", r, ns / double(n));
  }
  std::printf("SINK %g\n", sink);
  return 0;
}
