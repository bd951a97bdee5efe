#include "lpvimo/io/pcd_io.hpp"

#include <cstring>
#include <fstream>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/lidar/cloud_io.hpp"

namespace lpvimo {

void write_pcd(const std::string& path, const LidarScan& scan) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot write PCD file");
  const std::size_t n = scan.points.size();
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      << "FIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\nTYPE F F F F U F\n"
      << "COUNT 1 1 1 1 1 1\nWIDTH " << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
      << "\nDATA binary\n";
  constexpr std::size_t kRecord = 22;  // 4·4 + 2 + 4 bytes, packed
  std::vector<unsigned char> buf(n * kRecord);
  for (std::size_t i = 0; i < n; ++i) {
    const LidarPoint& p = scan.points[i];
    unsigned char* r = buf.data() + i * kRecord;
    std::memcpy(r + 0, &p.x, 4);
    std::memcpy(r + 4, &p.y, 4);
    std::memcpy(r + 8, &p.z, 4);
    std::memcpy(r + 12, &p.intensity, 4);
    std::memcpy(r + 16, &p.ring, 2);
    std::memcpy(r + 18, &p.time, 4);
  }
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  if (!out) throw InputError(path + ": write failed");
}

LidarScan read_pcd(const std::string& path, TimeNs t_ns) {
  LidarScan scan = load_point_cloud(path);
  scan.t_ns = t_ns;
  return scan;
}

}  // namespace lpvimo
