// The scene's drives, and the step limit every servoed plate obeys.
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "rheometer/drive.hpp"

namespace granrheo::rheometer {

std::vector<std::unique_ptr<Drive>> make_drives(const Scene& scene, bool restarted) {
  std::vector<std::unique_ptr<Drive>> drives;
  if (scene.drive.stress_imposed()) drives.push_back(make_stress_plate_drive());
  if (scene.drive.mode == DriveMode::pressure)
    drives.push_back(scene.cell.lees_edwards ? make_pressure_lees_edwards_drive() : make_pressure_plate_drive(restarted));
  return drives;
}

void check_plate_step(const DriveHost& host, double velocity, const char* component) {
  const double dt = host.time_step();
  const double limit = host.max_step_fraction() * 0.5 * host.cell().diameter;  // [m]
  if (std::abs(velocity) * dt <= limit) return;
  std::ostringstream msg;
  msg << "wall servo: the top plate moved " << std::abs(velocity) * dt / (0.5 * host.cell().diameter)
      << " radii in one step at step " << host.steps() << " (" << component << " = " << velocity
      << " m/s, limit max_step_fraction = " << host.max_step_fraction()
      << " radii); the servo is unstable for this plate mass and layer stiffness: use drive.servo.integrator = "
         "\"bdf\" or a larger drive.servo.mass_ratio";
  throw SimulationError(msg.str());
}

}  // namespace granrheo::rheometer
