#include "lpvimo/io/pcd_io.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

namespace {
// The LidarPoint member a PCD field fills; other fields are read past.
enum class PointMember { x, y, z, intensity, ring, time, none };

PointMember member_named(const std::string& name) {
  if (name == "x") return PointMember::x;
  if (name == "y") return PointMember::y;
  if (name == "z") return PointMember::z;
  if (name == "intensity") return PointMember::intensity;
  if (name == "ring") return PointMember::ring;
  if (name == "time") return PointMember::time;
  return PointMember::none;
}

// One field of the PCD header: its name, byte size, type letter and byte offset in a record.
// The name is resolved to a member once per file: per point it was a quarter of a LIOMO run.
struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int offset = 0;
  PointMember member = PointMember::none;
};

// The type/size pairs read_value() decodes.
bool readable(const PcdField& f) {
  switch (f.type) {
    case 'F':
      return f.size == 4 || f.size == 8;
    case 'U':
      return f.size == 1 || f.size == 2 || f.size == 4;
    case 'I':
      return f.size == 2 || f.size == 4;
    default:
      return false;
  }
}

double read_value(const unsigned char* p, const PcdField& f) {
  if (f.type == 'F' && f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'F' && f.size == 8) {
    double v;
    std::memcpy(&v, p, 8);
    return v;
  }
  if (f.type == 'U' && f.size == 2) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  if (f.type == 'U' && f.size == 1) return *p;
  if (f.type == 'U' && f.size == 4) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'I' && f.size == 4) {
    std::int32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'I' && f.size == 2) {
    std::int16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  return 0.0;
}

void assign(LidarPoint& pt, PointMember member, double v) {
  switch (member) {
    case PointMember::x:
      pt.x = static_cast<float>(v);
      break;
    case PointMember::y:
      pt.y = static_cast<float>(v);
      break;
    case PointMember::z:
      pt.z = static_cast<float>(v);
      break;
    case PointMember::intensity:
      pt.intensity = static_cast<float>(v);
      break;
    case PointMember::ring:
      pt.ring = static_cast<std::uint16_t>(v);
      break;
    case PointMember::time:
      pt.time = static_cast<float>(v);
      break;
    case PointMember::none:
      break;
  }
}
}  // namespace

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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open PCD file");
  std::vector<PcdField> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data_kind, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      std::string f;
      while (ls >> f) fields.push_back({f, 4, 'F', 0});
    } else if (key == "SIZE") {
      int s;
      while (ls >> s) sizes.push_back(s);
    } else if (key == "TYPE") {
      char c;
      while (ls >> c) types.push_back(c);
    } else if (key == "COUNT") {
      int c;
      while (ls >> c) counts.push_back(c);
    } else if (key == "POINTS") {
      ls >> points;
    } else if (key == "DATA") {
      ls >> data_kind;
      break;
    }
  }
  if (fields.empty() || data_kind.empty())
    throw InputError(path + ": not a PCD file (no FIELDS/DATA)");
  if (sizes.size() != fields.size() || types.size() != fields.size()) {
    throw InputError(path + ": PCD header FIELDS/SIZE/TYPE have different lengths");
  }
  int offset = 0;
  bool has_x = false, has_ring = false, has_time = false;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!counts.empty() && counts[i] != 1) throw InputError(path + ": PCD COUNT != 1 unsupported");
    fields[i].size = sizes[i];
    fields[i].type = types[i];
    fields[i].offset = offset;
    fields[i].member = member_named(fields[i].name);
    if (fields[i].member != PointMember::none && !readable(fields[i])) {
      throw InputError(path + ": PCD field '" + fields[i].name + "' has unsupported type " +
                       std::string(1, types[i]) + std::to_string(sizes[i]));
    }
    offset += sizes[i];
    has_x |= fields[i].member == PointMember::x;
    has_ring |= fields[i].member == PointMember::ring;
    has_time |= fields[i].member == PointMember::time;
  }
  if (!has_x) throw InputError(path + ": PCD has no x field");
  LidarScan scan;
  scan.t_ns = t_ns;
  scan.has_ring = has_ring;
  scan.has_time = has_time;
  scan.points.resize(points);
  if (data_kind == "binary") {
    std::vector<unsigned char> buf(points * static_cast<std::size_t>(offset));
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
    if (static_cast<std::size_t>(in.gcount()) != buf.size()) {
      throw InputError(path + ": PCD data truncated (" + std::to_string(in.gcount()) + " of " +
                       std::to_string(buf.size()) + " bytes)");
    }
    for (std::size_t i = 0; i < points; ++i) {
      for (const PcdField& f : fields) {
        assign(scan.points[i], f.member, read_value(buf.data() + i * offset + f.offset, f));
      }
    }
  } else if (data_kind == "ascii") {
    for (std::size_t i = 0; i < points; ++i) {
      for (const PcdField& f : fields) {
        double v;
        if (!(in >> v))
          throw InputError(path + ": PCD ascii data truncated at point " + std::to_string(i));
        assign(scan.points[i], f.member, v);
      }
    }
  } else {
    throw InputError(path + ": PCD DATA '" + data_kind + "' unsupported (binary or ascii)");
  }
  return scan;
}

}  // namespace lpvimo
