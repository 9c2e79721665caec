#pragma once
// Contact fabric (SPEC §5): the fabric tensor R = <n (x) n> over contacts, n = branch/|branch|,
// its anisotropy and principal direction in the shear (x-z) plane.
#include <array>
#include <vector>

#include "network/contact_graph.hpp"

namespace granrheo::network {

struct Fabric {
  /// [-] R_ab = <n_a n_b> (trace 1; isotropic: I/3).
  std::array<std::array<double, 3>, 3> tensor{};
  /// [-] eigenvalues of R, largest first (sum 1).
  std::array<double, 3> eigenvalues{};
  /// [-] a_c = (5/2)(R_1 - R_3): with E(n) = (1/4pi)(1 + a_ab n_a n_b) and
  /// a_ab = (15/2) dev R (Ouadfel & Rothenburg 2001), the axisymmetric
  /// E = (1/4pi)(1 + a_c (3 cos^2 theta - 1)) has R_1 - R_3 = (2/5) a_c. 0 when isotropic.
  double anisotropy = 0.0;
  /// [rad] direction of the major principal axis of the x-z block of R, measured from +x
  /// towards +z, in (-pi/2, pi/2]: (1/2) atan2(2 R_xz, R_xx - R_zz). In simple shear with the
  /// top plate moving along +x the contacts gather along the compressive axis, near -pi/4.
  double angle_xz = 0.0;
};

/// Fabric of the given contacts (at least one).
Fabric fabric_of(const ContactGraph& graph, const std::vector<ContactEdge>& contacts);

/// Eigenvalues (largest first), anisotropy and x-z angle of a fabric tensor (e.g. a mean of
/// several snapshots' tensors).
Fabric fabric_of_tensor(const std::array<std::array<double, 3>, 3>& tensor);

}  // namespace granrheo::network
