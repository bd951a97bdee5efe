#include "lpvimo/imu/imu_sample.hpp"

#include <string>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

ImuSample interpolate(const ImuSample& a, const ImuSample& b, TimeNs t_ns) {
  if (!(a.t_ns < b.t_ns) || t_ns < a.t_ns || t_ns > b.t_ns) {
    throw InputError("interpolate(ImuSample): stamp " + std::to_string(t_ns) +
                     " ns is not inside [" + std::to_string(a.t_ns) + ", " +
                     std::to_string(b.t_ns) + "] ns");
  }
  // Differences in int64 first: absolute epoch stamps do not fit a double exactly.
  const double w = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  ImuSample s;
  s.t_ns = t_ns;
  s.acc_mps2 = (1.0 - w) * a.acc_mps2 + w * b.acc_mps2;
  s.gyro_radps = (1.0 - w) * a.gyro_radps + w * b.gyro_radps;
  return s;
}

}  // namespace lpvimo
