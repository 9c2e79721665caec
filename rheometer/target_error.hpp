#pragma once
// The target-error stop (run.target_relative_error, docs/accuracy.md): the steady values it
// waits for, the smallest steady part it trusts, and the strain at which a run is expected to
// stop, from the statistical error laws measured on the paper cell.
#include <cstddef>
#include <string_view>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// The stop trusts a block-averaging error only over at least 256 steady samples (16 blocks of
/// 16) and run.target_min_steady_strain steady strain units (default 2; blocks must outlast
/// the correlation strain, which reaches ~1 for phi at I <= 0.02).
constexpr std::size_t target_error_min_samples = 256;

/// The steady values whose relative standard error must reach the target: mu and the bulk
/// volume fraction; under imposed volume also P/(rho d^2 gdot^2), what the volume-imposed
/// flow curves plot.
std::vector<std::string_view> target_error_observables(const Scene& scene);

/// [-] A of the relative standard error A / sqrt(averaging strain) of a steady value in the
/// scene's cell: measured on the paper cell (20 d plates, mu_p = 0.5, I = 0.1, E/P = 1e4) and
/// scaled to the scene's plate side as the quick (10 d) and paper cells measured.
double error_prefactor(std::string_view observable, const Scene& scene);

/// [-] The strain at which the run is expected to stop: run.strain without a target, else the
/// first whole strain unit by which every target_error_observables value reaches the target
/// after `transient_strain` (its error law, at least the minimum steady part), at most
/// run.strain.
double expected_stop_strain(const Scene& scene, double transient_strain);

}  // namespace granrheo::rheometer
