// GCPs simulated from a rigorous sensor model (samples/): image positions
// at random, ground positions from the model at the given heights, Gaussian
// image noise, gross errors (blunders) of given size in random directions.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/sensors/sensor_model.hpp"

namespace rfm::test {

/// The rigorous model of a sample, read once: "spot_pushbroom.json",
/// "aerial_frame.json".
const SensorModel& sample_sensor(const std::string& name);

/// n GCPs at random image positions (fixed seed) cycling over `heights`, or
/// uniformly in [heights.front(), heights.back()] when `uniform`; image
/// positions perturbed by Gaussian noise of `sigma` px per axis.
FitPoints simulate_gcps(const SensorModel& s, std::size_t n, const std::vector<double>& heights,
                        double sigma, unsigned seed, bool uniform = false);

/// Adds blunders of `min_px`..`max_px` in random directions to `count`
/// points chosen at random; returns their ids.
std::set<std::string> add_blunders(FitPoints& pts, std::size_t count, unsigned seed,
                                   double min_px = 20.0, double max_px = 50.0);

/// RMS per axis of model - truth at exact points.
double rms_against(const RfmModel& m, const FitPoints& truth);
/// Largest Euclidean model - truth.
double max_against(const RfmModel& m, const FitPoints& truth);

}  // namespace rfm::test
