#pragma once

// The circular statistics a correction table's cells and its likelihood
// share (model/CorrectionTable.h): how a cell's spread becomes a von Mises
// concentration, and that density's normaliser.

#include "Angles.h"
#include "AntennaPairs.h"

#include <array>

namespace reloki::correction {

/// Spreads below this are taken as this: a cell of a few identical
/// readings would otherwise claim a precision no reading has.
inline constexpr double kMinSpreadRad = degToRad(1.0);

/// The von Mises concentration whose mean resultant length is that of a
/// wrapped normal of this circular standard deviation (Best and Fisher's
/// approximation of the inverse of I1/I0).
double concentrationOfSpread(double spreadRad);

/// log(2 pi I0(kappa)) - kappa summed over the pairs: what the von Mises
/// densities' normalisers add to kappa (1 - cos r) in a negative log.
/// Summed in one go because the likelihood only needs the sum: the six
/// series run side by side and one log is taken of their product.
double summedLogVonMisesNormalisers(const std::array<double, kPairCount> &kappa);

/// Below this a gap's standard deviation is taken as this: a DW1000's
/// power estimates are not better than about half a dB.
inline constexpr double kMinGapSdDb = 0.5;

/// The least a gap of this standard deviation adds to a negative log
/// likelihood (its log, the deviation at least kMinGapSdDb): what the gap's
/// term is when the gap is the mean.
double gapFloor(double sdDb);

} // namespace reloki::correction
