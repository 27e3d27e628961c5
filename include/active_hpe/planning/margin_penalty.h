#pragma once
// The penalty shape of the paper's perception-aware planner ("Perception-aware motion planning",
// c(p_k)): c(Xi) = (Xi - rho)^2 / (2 rho) for Xi <= rho, 0 above. Used with Xi = ESDF distance and
// rho = safety margin for the collision term, and with Xi = P-ESDF value for J_pose.

namespace active_hpe::planning {

// Returns c(xi); writes dc/dxi to *derivative. rho must be > 0.
inline double marginPenalty(double xi, double rho, double* derivative) {
  if (xi > rho) {
    *derivative = 0.0;
    return 0.0;
  }
  const double below = xi - rho;
  *derivative = below / rho;
  return below * below / (2.0 * rho);
}

}  // namespace active_hpe::planning
