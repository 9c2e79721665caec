#pragma once
// Starting a run from the final state of an earlier run of the same cell (scene key
// run.start_from): a rate sweep pays the transient from rest only at its first point, and an
// up- or down-sweep carries the state across a discontinuous shear-thickening jump.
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

}  // namespace granrheo::rheometer
