#pragma once
// One revolution of headed laser samples -> a planar scan about the spin axis.
//
// Point direction (the beam's compass heading psi_j, then alpha_j = pi/2 - psi_j in ENU):
//  - per_sample: psi_j is the heading interpolated at the sample's own instant;
//  - paper: psi_j = psi_cut + w_mean * (t_j - t_cut), the revolution's points spread evenly at its
//    mean rate, as Tan et al. (ICRA 2020, sec. II.E) do: m = N 2 pi / w points per revolution
//    (eq. 20) at a resolution of 2 pi / m (eq. 21). During climb and descent the rate changes
//    within a revolution and these angles drift from the truth; per_sample does not.
// Mounting offset: the laser sits at (x forward, y right) in the body and its beam points at
// mount_yaw from body +x. A return at range r from the laser lies at
//     p = R(alpha_body) [x, -y]^T + r [cos alpha_beam, sin alpha_beam]^T      (ENU, spin axis at 0)
// with alpha_body = pi/2 - (psi_beam - mount_yaw) and alpha_beam = pi/2 - psi_beam; the scan
// stores p in polar form (|p|, atan2), so a consumer treats it as a scan taken at the spin axis.
// Range limits apply to the measured range; samples outside them, like no-return samples, are kept
// with range 0 and quality 0 at the beam direction.
#include <cstdint>

#include "flydar/scan_assembler/config.hpp"
#include "flydar/scan_assembler/revolution_cutter.hpp"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan {

struct GeometryCounts {
  std::uint64_t points = 0;
  std::uint64_t no_return = 0;     // range 0 or quality 0 from the laser
  std::uint64_t out_of_range = 0;  // outside [range_min_m, range_max_m] or not finite
};

// Uses the angle mode, mounting and range limits of `config`.
Scan make_scan(const Revolution& revolution, const AssemblerConfig& config, GeometryCounts* counts = nullptr);

}  // namespace flydar::scan
