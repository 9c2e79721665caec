#pragma once
// The parameters of a friction's sliding-speed dependence and of a 2-D friction table, as the
// scene gives them (contact/speed_friction.hpp turns them into laws). Plain data, so that
// the scene, the contact-model choice and the rigid engine's checks share one description.
#include <string>
#include <vector>

namespace granrheo::contact {

/// How the speed law combines with the force law.
enum class SpeedCombination { product, sum };

/// mu_p = f(Fn) g(v_t) (product) or max(0, f(Fn) + g(v_t)) (sum).
struct SpeedLawSpec {
  std::string law = "none";  ///< none | log | table
  SpeedCombination combination = SpeedCombination::product;
  double a = 0.0;    ///< [-] log: a of a ln(1 + v/v0)
  double v0 = 1e-3;  ///< [m/s] log: v0
  std::vector<double> table_v = {}, table_value = {};  ///< [m/s], [-] table: g at those speeds
  double max = 10.0;  ///< [m/s] tabulated up to here, constant beyond
  bool active() const { return law != "none"; }
};

/// friction.law = "table2d": mu_p at forces [N] x speeds [m/s], one row per force.
struct Table2DSpec {
  std::vector<double> forces = {}, speeds = {};
  std::vector<std::vector<double>> mu = {};
};

}  // namespace granrheo::contact
