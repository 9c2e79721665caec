#include "apps/accuracy/collision_errors.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <iomanip>

#include "apps/common/output_file.hpp"
#include "contact/model_choice.hpp"
#include "core/binary_collision.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

double collision_impact_speed(const rheometer::Scene& s) {
  return std::max(1e-3, rheometer::imposed_shear_rate(s, s.cell.height_d * s.grains.diameter) * s.grains.diameter);
}

namespace {

struct Collision {
  double restitution = 0.0, duration = 0.0, steps = 0.0, cpu = 0.0;
};

Collision head_on(const rheometer::Scene& s, double fraction) {
  const contact::Material m = rheometer::scene_material(s);
  const double d = s.grains.diameter, v = collision_impact_speed(s);
  const double dt = m.time_step(0.5 * d, fraction);
  // Frictionless: head-on, the tangential law does nothing, and the normal law is the same for
  // every friction law.
  const auto model = contact::make_contact_model(m, {.law = "none"}, dt);
  Collision c;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto t0 = std::chrono::steady_clock::now();
  std::visit(
      [&](const auto& law) {
        const auto r = core::collide(law, m.density, d, {0, 0, 0}, {d, 0, 0}, {0.5 * v, 0, 0}, {-0.5 * v, 0, 0}, dt);
        c.restitution = (r.final_state.velocity[1].x - r.final_state.velocity[0].x) / v;
        c.duration = r.duration;
        c.steps = static_cast<double>(r.steps);
      },
      model);
  c.cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  omp_set_num_threads(threads);
  return c;
}

}  // namespace

std::vector<CollisionError> collision_errors(const rheometer::Scene& scene, const std::vector<double>& dt_fractions) {
  const Collision converged = head_on(scene, 1e-3);
  std::vector<CollisionError> out;
  for (double f : dt_fractions) {
    const Collision c = head_on(scene, f);
    out.push_back({f, c.steps, c.restitution, c.restitution / converged.restitution - 1.0,
                   c.duration / converged.duration - 1.0, c.cpu});
  }
  return out;
}

void write_collision_csv(const std::string& path, const std::vector<CollisionError>& rows, double speed) {
  write_atomically(path, [&](std::ostream& o) {
    o << "# head-on binary collision at " << speed << " m/s: errors against dt = t_R / 1000\n"
      << "dt_fraction,steps_in_contact,restitution,restitution_error,contact_time_error,cpu_seconds\n"
      << std::setprecision(8);
    for (const auto& r : rows)
      o << r.dt_fraction << "," << r.steps_in_contact << "," << r.restitution << "," << r.restitution_error << ","
        << r.contact_time_error << "," << r.cpu_seconds << "\n";
  });
}

}  // namespace granrheo::apps
