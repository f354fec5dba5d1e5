#pragma once
// Nielsen's damping rule for Levenberg-Marquardt (H. B. Nielsen, "Damping parameter in
// Marquardt's method", IMM-REP-1999-05, 1999): after a step with gain ratio rho > 0 the
// damping k shrinks by max(1/3, 1 - (2 rho - 1)^3) and nu resets to 2; after a rejected
// step k grows by nu and nu doubles.

#include <algorithm>
#include <cmath>

namespace pourplan::planner {

class LmDamping {
 public:
  LmDamping() = default;
  explicit LmDamping(double k) : k_(k) {}
  double k() const { return k_; }
  double nu() const { return nu_; }
  void StepAccepted(double rho) {
    const double f = 1.0 - std::pow(2.0 * rho - 1.0, 3);
    k_ *= std::max(1.0 / 3.0, f);
    nu_ = 2.0;
  }
  void StepRejected() {
    k_ *= nu_;
    nu_ *= 2.0;
  }
  void Reset(double k) {
    k_ = k;
    nu_ = 2.0;
  }

 private:
  double k_ = 1e-3;
  double nu_ = 2.0;
};

}  // namespace pourplan::planner
