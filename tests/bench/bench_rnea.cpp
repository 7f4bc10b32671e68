// Pinocchio RNEA of one free-flying rigid body (BlueROV2 Heavy inertia), the baseline of the
// inverse-dynamics benchmark. Prints RNEA <repeat> <ns per call>.
#include <chrono>
#include <cstdio>
#include <pinocchio/multibody.hpp>

#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
int main() {
  pinocchio::Model m;
  auto j = m.addJoint(0, pinocchio::JointModelFreeFlyer(), pinocchio::SE3::Identity(), "base");
  m.appendBodyToJoint(j, pinocchio::Inertia(13.5, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.26,0.23,0.37).asDiagonal()), pinocchio::SE3::Identity());
  pinocchio::Data d(m);
  Eigen::VectorXd q = pinocchio::neutral(m), v = Eigen::VectorXd::Zero(6), a = Eigen::VectorXd::Zero(6);
  double sink = 0; const long n = 1000000;
  for (int r = 0; r < 5; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < n; ++k) { v[0] = 1e-6 * (k % 1000); sink += pinocchio::rnea(m, d, q, v, a)[0]; }
    double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
    std::printf("RNEA %d %.3f\n", r, ns);
  }
  std::printf("SINK %g\n", sink);
}
