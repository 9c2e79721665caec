#pragma once
// Starting a run from the final state of an earlier run of the same cell (scene key
// run.start_from): a rate sweep pays the transient from rest only at its first point, and an
// up- or down-sweep carries the state across a discontinuous shear-thickening jump.
#include <optional>
#include <string>

#include "core/particles.hpp"
#include "rheometer/shear_cell.hpp"

namespace granrheo::rheometer {

/// What the earlier run ended with, beyond the grains' state.
struct RestartState {
  double top_velocity = 0.0;  ///< [m/s] V_top of the earlier run
  double strain = 0.0;        ///< [-] strain the earlier run ended at
};

/// Overwrites the positions, velocities and angular velocities of the freshly built `cell`
/// (grains matched by id) with the final state stored in `path`, and moves cell.top_plane to
/// where that run's top plate ended. Tangential springs start from zero (they rebuild within
/// a strain of ~0.01). Throws InputError naming the file when it lacks a final state or holds
/// another cell (other grain count, ids or radii: a different seed, size or packing).
RestartState restore_final_state(core::Particles& p, ShearCell& cell, const std::string& path);

/// The grains' velocities at the start of the shear, top plate at top_velocity [m/s] over
/// `gap` [m]: a linear profile from rest (a layer started so needs ~15 strain units to settle), or after a restart the earlier run's flow with its
/// affine part set to this rate and the fluctuations kept (they relax to the new rate within a
/// strain of ~1; scaling every velocity with the rate, Bagnold-like, overshoots in the elastic
/// regime, where the fluctuations grow more slowly than the rate: a 3x step then overlapped
/// soft grains by 10% within 50 steps). Frozen grains are left as they are.
void set_initial_shear_profile(core::Particles& p, const ShearCell& cell, double top_velocity, double gap,
                               const std::optional<RestartState>& restart);

}  // namespace granrheo::rheometer
