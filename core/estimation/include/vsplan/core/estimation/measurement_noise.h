#pragma once
// What the user knows of the errors in a request: the pixel noise of the
// feature measurements and the uncertainty of the calibration. Estimation
// scales its inlier test, its model choice and its reported uncertainty with
// these (pose_estimation.h).

#include <optional>

#include "vsplan/core/base/result.h"

namespace vsplan {

struct MeasurementNoise {
  // Standard deviation of each pixel coordinate of every measurement, both
  // views (px, > 0).
  double pixel_sigma_px = 1.0;
  // Standard deviation of the relative calibration error (>= 0, < 0.5): of
  // fx, fy and xi relative to themselves, of cx and cy relative to fx and fy.
  double intrinsics_relative_sigma = 0.03;
};

// What estimation assumes when a request states nothing: 1 px of noise, and
// intrinsics known to 3 % (5 % errors are 1.7 sigma), the errors of ordinary
// feature detectors and calibrations.
inline constexpr MeasurementNoise kDefaultMeasurementNoise{};

// Empty when usable; otherwise invalid_measurement_noise with the field
// relative to the object ("/pixel_sigma_px", "/intrinsics_relative_sigma").
std::optional<Error> ValidateMeasurementNoise(const MeasurementNoise& noise);

}  // namespace vsplan
