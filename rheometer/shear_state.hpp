#pragma once
// What the shear loop, its engine and the engine's drives share between two steps.

namespace granrheo::rheometer {

/// The stage a step belongs to.
enum class ShearStage : int { settling = 0, shear = 1 };

/// The state of the shear that the loop, the engine and its drives share [SI].
struct ShearState {
  double strain = 0.0;        ///< [-] V_top t / h, summed over the shear stage
  double time = 0.0;          ///< [s] since the shear started
  double top_plane = 0.0;     ///< [m] inner plane of the top plate (box height with Lees-Edwards)
  double top_velocity = 0.0;  ///< [m/s] V_top (images' velocity with Lees-Edwards)
  double plate_vz = 0.0;      ///< [m/s] top plate's (or box height's) vertical speed, last step
};

}  // namespace granrheo::rheometer
