#include "network/fabric.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace granrheo::network {

Fabric fabric_of_tensor(const std::array<std::array<double, 3>, 3>& tensor) {
  Fabric f;
  f.tensor = tensor;
  Eigen::Matrix3d r;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r(a, b) = tensor[a][b];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(r, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ascending = solver.eigenvalues();
  f.eigenvalues = {ascending(2), ascending(1), ascending(0)};
  f.anisotropy = 2.5 * (f.eigenvalues[0] - f.eigenvalues[2]);
  double angle = 0.5 * std::atan2(2.0 * tensor[0][2], tensor[0][0] - tensor[2][2]);
  if (angle <= -0.5 * std::numbers::pi) angle += std::numbers::pi;
  f.angle_xz = angle;
  return f;
}

Fabric fabric_of(const ContactGraph& graph, const std::vector<ContactEdge>& contacts) {
  require(!contacts.empty(), "network fabric contacts", 0, "at least one contact in the sample");
  std::array<std::array<double, 3>, 3> r{};
  for (const ContactEdge e : contacts) {
    const auto& b = graph[e].branch;
    const double length = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double n[3] = {b[0] / length, b[1] / length, b[2] / length};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) r[a][c] += n[a] * n[c];
  }
  const double count = static_cast<double>(contacts.size());
  for (auto& row : r)
    for (double& x : row) x /= count;
  return fabric_of_tensor(r);
}

}  // namespace granrheo::network
