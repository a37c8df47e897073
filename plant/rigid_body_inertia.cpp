#include "plant/rigid_body_inertia.hpp"

#include <Eigen/Eigenvalues>
#include <sstream>

namespace kurmet::plant {

std::optional<std::string> PhysicalInertiaProblem(const Eigen::Matrix3d& about_com) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(about_com);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  // A relative slack: tables are printed to three digits.
  const double slack = 1e-9 + 1e-6 * moments.cwiseAbs().maxCoeff();
  std::ostringstream why;
  if (moments[0] <= 0.0) {
    why << "principal moments about the centre of mass (" << moments.transpose()
        << ") kg*m^2 are not all positive";
    return why.str();
  }
  if (moments[0] + moments[1] + slack < moments[2]) {
    why << "principal moments about the centre of mass (" << moments.transpose()
        << ") kg*m^2 violate the triangle inequality";
    return why.str();
  }
  return std::nullopt;
}

}  // namespace kurmet::plant
