#pragma once
// The example pictures flydar-plot-demo writes (also rendered by the tests): a rate-estimation
// style figure and an occupancy map with overlays, from synthetic data.
#include <string>

#include "flydar/plot/figure.hpp"
#include "flydar/plot/map_render.hpp"

namespace flydar::plot::demo {

// Three stacked panels over 60 s: truth / saturated gyro / two estimates, their errors (with a NaN
// gap), and an error histogram. `samples` points per series.
Figure rate_figure(int samples = 60000);

// A 20 m x 14 m room at 5 cm, with the true and estimated trajectory, scan points, poses and a
// loop-closure edge.
MapImage room_map();

}  // namespace flydar::plot::demo
