#pragma once
// The onset of discontinuous shear thickening in measured flow curves at fixed volume (DEM or
// any other), by a criterion that does not depend on the step between the imposed values.
// The mean field's onset (meanfield/dst_onset.hpp) is where the curve Gamma(tau) at fixed phi
// first turns vertical: the smallest slope g = d ln gammadot / d ln tau along it reaches 0,
// and above the onset it is negative on the middle, shear-weakening branch. Under imposed
// shear stress that branch is reached (s-curve), so g is measured between neighbouring imposed
// stresses:
//  - a monotone curve has every discrete slope > 0 whatever the step, so g <= 0 beyond errors
//    is DST, at any resolution;
//  - near the onset the flow curve is a cusp: the smallest slope is linear in phi on both
//    sides, g = c (phi_DST - phi), so the onset is the root of the line through g(phi) of the
//    curves near it (within `half_width` in phi of the bracket between the last monotone and
//    the first S-shaped curve, or of the root of the line through all curves without one);
//    g(phi) bends, steeper above the onset, so with 5 different phi or more a parabola
//    through them gives the root instead.
// With noisy data the smallest of many pair slopes is biased low (the minimum of noise), so
// the slope can instead come from a weighted cubic fit of ln gammadot against ln tau over the
// whole curve: its smallest derivative over the measured range, with the fit's error
// (SlopeEstimate::cubic_fit, which needs 6 points or more).
// Under imposed rate the middle branch is not reached; the discrete slopes there say
// "continuous" or "a jump at least this steep" only, and the same function reports them.
#include <string>
#include <vector>

namespace granrheo::meanfield {

/// One steady state of a run at fixed phi.
struct FlowCurveSample {
  double rate = 0.0;              ///< [1/s] (any unit) the shear rate, > 0
  double rate_error = 0.0;        ///< its standard error
  double stress = 0.0;            ///< [Pa] (any unit) the shear stress (or the pressure), > 0
  double stress_error = 0.0;
};

enum class ImposedQuantity { stress, rate };

struct MeasuredCurve {
  std::string label;
  double volume_fraction = 0.0;        ///< [-] the curve's (bulk) phi
  double volume_fraction_error = 0.0;  ///< [-] its standard error
  ImposedQuantity imposed = ImposedQuantity::stress;  ///< the neighbours are neighbours in it
  std::vector<FlowCurveSample> points;
};

struct CurveSlope {
  double slope = 0.0;        ///< [-] g: smallest Delta ln gammadot / Delta ln tau of neighbours
  double slope_error = 0.0;  ///< from the two points' errors
  double coarse_slope = 0.0;  ///< [-] the same over every other point (twice the step), for the step dependence
  double step = 0.0;         ///< [-] mean Delta ln of the imposed quantity between neighbours
  double at_stress = 0.0;    ///< geometric mean stress of the pair (its unit)
  double at_rate = 0.0;      ///< geometric mean rate of the pair
  /// The cubic fit (NaN with fewer than 6 points): its smallest d ln gammadot/d ln tau over the
  /// measured stresses, the error of that, where, and chi^2 per degree of freedom.
  double fitted_slope = 0.0, fitted_slope_error = 0.0, fitted_at_stress = 0.0, fit_chi2_dof = 0.0;
};

enum class SlopeEstimate { neighbours, cubic_fit };

/// The slope of one curve; InputError for fewer than 3 points, a non-positive value or a
/// repeated imposed value.
CurveSlope curve_slope(const MeasuredCurve& curve);

struct MeasuredOnset {
  double volume_fraction = 0.0;  ///< [-] phi_DST, the root of the line g(phi); NaN without one
  double error = 0.0;            ///< [-] its standard error (line covariance, scaled by chi^2/dof > 1)
  double highest_monotone = 0.0;  ///< [-] largest phi of a curve with g > significance sigma (NaN: none)
  double lowest_dst = 0.0;        ///< [-] smallest phi of a curve with g < -significance sigma (NaN: none)
  int monotone = 0, dst = 0, undecided = 0;  ///< curves of each kind
  double intercept = 0.0, slope = 0.0;       ///< the line g = intercept + slope phi
  int line_curves = 0;                       ///< curves the line went through (within half_width)
  bool parabola = false;  ///< the onset is the root of a weighted parabola through them (5 or more phi)
  SlopeEstimate estimate = SlopeEstimate::neighbours;  ///< which g the classification and the line use
  std::vector<CurveSlope> curves;            ///< in the order given
  std::vector<double> g, g_error;            ///< the g used, per curve
};

/// The onset from curves at several phi (see the header comment); all curves enter the line
/// when fewer than 2 different phi lie within half_width. InputError with fewer than 2
/// different phi in all.
MeasuredOnset measured_onset(const std::vector<MeasuredCurve>& curves, double significance = 2.0,
                             double half_width = 0.006, SlopeEstimate estimate = SlopeEstimate::neighbours);

}  // namespace granrheo::meanfield
