// Minimal PLY and PCD readers (lpvimo's own: PCL's io module drags VTK into the link).
// PLY: ascii / binary_little_endian / binary_big_endian, the `vertex` element first, scalar
// properties. PCD: DATA ascii / binary (binary_compressed is refused with a clear error).
#include "lpvimo/lidar/cloud_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/csv_table.hpp"

namespace lpvimo {
namespace {

// Header bounds: far beyond any LiDAR scan or map, small enough that count × stride cannot
// overflow.
constexpr std::size_t kMaxPoints = std::size_t{1} << 32;
constexpr std::size_t kMaxFieldCount = 1024;

struct Field {
  std::string name;
  char kind = 'F';       // F float, I signed, U unsigned
  std::size_t size = 4;  // bytes
  std::size_t offset = 0;
};

// A table of points: fields at fixed offsets in rows of `stride` bytes (host byte order).
struct RawCloud {
  std::vector<Field> fields;
  std::size_t stride = 0;
  std::size_t count = 0;
  std::vector<unsigned char> data;

  const Field* find(std::initializer_list<const char*> names) const {
    for (const char* n : names) {
      for (const Field& f : fields) {
        if (f.name == n) return &f;
      }
    }
    return nullptr;
  }
  double value(std::size_t row, const Field& f) const {
    const unsigned char* src = data.data() + row * stride + f.offset;
    if (f.kind == 'F') return f.size == 8 ? read<double>(src) : read<float>(src);
    if (f.kind == 'I') {
      switch (f.size) {
        case 1:
          return read<std::int8_t>(src);
        case 2:
          return read<std::int16_t>(src);
        case 4:
          return read<std::int32_t>(src);
        default:
          return static_cast<double>(read<std::int64_t>(src));
      }
    }
    switch (f.size) {
      case 1:
        return read<std::uint8_t>(src);
      case 2:
        return read<std::uint16_t>(src);
      case 4:
        return read<std::uint32_t>(src);
      default:
        return static_cast<double>(read<std::uint64_t>(src));
    }
  }
  void add_field(const std::string& name, char kind, std::size_t size) {
    fields.push_back({name, kind, size, stride});
    stride += size;
  }
  // Stores one ASCII token as the field's binary value; false for a token that is not a whole
  // number of the field's type (trailing characters, out of its range: a cast would be UB).
  bool store_ascii(std::size_t row, const Field& f, const std::string& token) {
    unsigned char* dst = data.data() + row * stride + f.offset;
    // Decimal only (strtod took hex, blanks and the locale); nan and inf mark missed returns.
    const std::optional<double> parsed = parse_decimal(token);
    if (!parsed) return false;
    const double v = *parsed;
    if (f.kind != 'F') {
      const double bits = 8.0 * static_cast<double>(f.size);
      const double lo = f.kind == 'I' ? -std::ldexp(1.0, static_cast<int>(bits) - 1) : 0.0;
      const double hi = f.kind == 'I' ? std::ldexp(1.0, static_cast<int>(bits) - 1)
                                      : std::ldexp(1.0, static_cast<int>(bits));
      if (!(v >= lo && v < hi) || v != std::floor(v)) return false;
    }
    if (f.kind == 'F') {
      f.size == 8 ? write<double>(dst, v) : write<float>(dst, static_cast<float>(v));
    } else if (f.kind == 'I') {
      const auto i = static_cast<std::int64_t>(v);
      std::memcpy(dst, &i, f.size);  // little-endian host: the low bytes come first
    } else {
      const auto u = static_cast<std::uint64_t>(v);
      std::memcpy(dst, &u, f.size);
    }
    return true;
  }

 private:
  template <typename T>
  static double read(const unsigned char* src) {
    T v;
    std::memcpy(&v, src, sizeof(T));
    return static_cast<double>(v);
  }
  template <typename T>
  static void write(unsigned char* dst, T v) {
    std::memcpy(dst, &v, sizeof(T));
  }
};

// Non-printable bytes (binary data read as a header or an ASCII token) are shown as '?', so a
// message stays one readable line.
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  std::string printable = what;
  for (char& c : printable) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';
  }
  throw InputError(path + ": " + printable);
}

// Bytes from the stream's position to the end of the file.
std::size_t bytes_left(std::istream& in) {
  const std::istream::pos_type here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::istream::pos_type end = in.tellg();
  in.seekg(here);
  return here < 0 || end < here ? 0 : static_cast<std::size_t>(end - here);
}

// A count in a header: a whole decimal number, at most `max`.
std::size_t header_count(const std::string& path, const std::string& key, const std::string& token,
                         std::size_t max) {
  const bool digits = !token.empty() && token.size() <= 19 &&
                      token.find_first_not_of("0123456789") == std::string::npos;
  const unsigned long long v = digits ? std::stoull(token) : 0;
  if (!digits || v > max) {
    fail(path,
         "header " + key + " '" + token + "' is not a count (0.." + std::to_string(max) + ")");
  }
  return static_cast<std::size_t>(v);
}

// Points the header promises must fit in what is left of the file: no allocation for a count
// the file cannot hold (`min_bytes_per_point`: the stride, or 2 per ASCII value).
void check_count_fits(std::istream& in, const RawCloud& cloud, std::size_t min_bytes_per_point,
                      const std::string& path) {
  const std::size_t left = bytes_left(in);
  if (min_bytes_per_point > 0 && cloud.count > left / min_bytes_per_point) {
    fail(path, "the header promises " + std::to_string(cloud.count) + " points, the file holds " +
                   std::to_string(left) + " bytes after it");
  }
}

void read_binary(std::istream& in, RawCloud& cloud, bool swap_bytes, const std::string& path,
                 bool must_end) {
  check_count_fits(in, cloud, cloud.stride, path);
  cloud.data.resize(cloud.count * cloud.stride);
  in.read(reinterpret_cast<char*>(cloud.data.data()),
          static_cast<std::streamsize>(cloud.data.size()));
  if (static_cast<std::size_t>(in.gcount()) != cloud.data.size()) {
    fail(path, "file ends before its " + std::to_string(cloud.count) + " points");
  }
  if (must_end && in.peek() != std::char_traits<char>::eof()) {
    fail(path, "data after the " + std::to_string(cloud.count) + " points the header promises");
  }
  if (!swap_bytes) return;
  for (std::size_t row = 0; row < cloud.count; ++row) {
    for (const Field& f : cloud.fields) {
      unsigned char* p = cloud.data.data() + row * cloud.stride + f.offset;
      std::reverse(p, p + f.size);
    }
  }
}

void read_ascii(std::istream& in, RawCloud& cloud, const std::string& path, bool must_end) {
  check_count_fits(in, cloud, 2 * cloud.fields.size(), path);
  cloud.data.assign(cloud.count * cloud.stride, 0);
  std::string token;
  for (std::size_t row = 0; row < cloud.count; ++row) {
    for (const Field& f : cloud.fields) {
      if (!(in >> token))
        fail(path, "file ends before its " + std::to_string(cloud.count) + " points");
      if (!cloud.store_ascii(row, f, token)) {
        fail(path, "bad value '" + token + "' for field '" + f.name + "' in point " +
                       std::to_string(row));
      }
    }
  }
  if (must_end && in >> token) {
    fail(path, "data after the " + std::to_string(cloud.count) + " points the header promises");
  }
}

// PLY type names → (kind, size).
bool ply_type(const std::string& t, char& kind, std::size_t& size) {
  static const struct {
    const char* a;
    const char* b;
    char kind;
    std::size_t size;
  } kTypes[] = {{"char", "int8", 'I', 1},     {"uchar", "uint8", 'U', 1},
                {"short", "int16", 'I', 2},   {"ushort", "uint16", 'U', 2},
                {"int", "int32", 'I', 4},     {"uint", "uint32", 'U', 4},
                {"float", "float32", 'F', 4}, {"double", "float64", 'F', 8}};
  for (const auto& e : kTypes) {
    if (t == e.a || t == e.b) {
      kind = e.kind;
      size = e.size;
      return true;
    }
  }
  return false;
}

RawCloud read_ply(std::istream& in, const std::string& path) {
  std::string line, format;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) fail(path, "not a PLY file (no 'ply' magic)");
  RawCloud cloud;
  bool in_vertex = false, seen_element = false, only_vertex = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "end_header") break;
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      std::string name;
      ls >> name;
      if (!seen_element && name != "vertex") fail(path, "the first PLY element must be 'vertex'");
      in_vertex = !seen_element;
      only_vertex = !seen_element;
      seen_element = true;
      if (in_vertex) {
        std::string count;
        ls >> count;
        cloud.count = header_count(path, "'element vertex'", count, kMaxPoints);
      }
    } else if (key == "property" && in_vertex) {
      std::string type, name;
      ls >> type >> name;
      char kind;
      std::size_t size;
      if (type == "list") fail(path, "list properties in 'vertex' are not supported");
      if (!ply_type(type, kind, size)) fail(path, "unknown PLY property type '" + type + "'");
      cloud.add_field(name, kind, size);
    }
  }
  if (!seen_element) fail(path, "no 'element vertex' in the PLY header");
  // Other elements (faces) may follow the vertices; only a vertex-only file must end there.
  if (format == "ascii") {
    read_ascii(in, cloud, path, only_vertex);
  } else if (format == "binary_little_endian" || format == "binary_big_endian") {
    read_binary(in, cloud, format == "binary_big_endian", path, only_vertex);
  } else {
    fail(path, "unknown PLY format '" + format + "'");
  }
  return cloud;
}

RawCloud read_pcd(std::istream& in, const std::string& path) {
  std::vector<std::string> names, types;
  std::vector<std::size_t> sizes, counts;
  std::string line, data;
  RawCloud cloud;
  bool has_points = false;
  std::size_t width = 0, height = 0;
  bool has_width = false, has_height = false;
  while (data.empty() && std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key, tok;
    ls >> key;
    if (key == "FIELDS") {
      while (ls >> tok) names.push_back(tok);
    } else if (key == "SIZE") {
      while (ls >> tok) sizes.push_back(header_count(path, "SIZE", tok, 8));
    } else if (key == "TYPE") {
      while (ls >> tok) types.push_back(tok);
    } else if (key == "COUNT") {
      while (ls >> tok) counts.push_back(header_count(path, "COUNT", tok, kMaxFieldCount));
    } else if (key == "POINTS") {
      ls >> tok;
      cloud.count = header_count(path, "POINTS", tok, kMaxPoints);
      has_points = true;
    } else if (key == "WIDTH" || key == "HEIGHT") {
      ls >> tok;
      (key == "WIDTH" ? width : height) = header_count(path, key, tok, kMaxPoints);
      (key == "WIDTH" ? has_width : has_height) = true;
    } else if (key == "DATA") {
      ls >> data;
    }
  }
  if (!has_points) fail(path, "no POINTS in the PCD header");
  // Compared by division: each may be up to 2³², so their product can wrap to POINTS.
  const bool product_is_count =
      height == 0 ? cloud.count == 0 : cloud.count % height == 0 && cloud.count / height == width;
  if (has_width && has_height && !product_is_count) {
    fail(path, "PCD header WIDTH × HEIGHT (" + std::to_string(width) + " × " +
                   std::to_string(height) + ") is not POINTS (" + std::to_string(cloud.count) +
                   ")");
  }
  if (counts.empty()) counts.assign(names.size(), 1);
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    fail(path, "PCD header FIELDS/SIZE/TYPE/COUNT disagree");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const char kind = types[i].empty() ? '?' : types[i][0];
    const bool known = (kind == 'F' && (sizes[i] == 4 || sizes[i] == 8)) ||
                       ((kind == 'I' || kind == 'U') &&
                        (sizes[i] == 1 || sizes[i] == 2 || sizes[i] == 4 || sizes[i] == 8));
    if (!known) {
      fail(path, "PCD field '" + names[i] + "' has unsupported type " + types[i] +
                     std::to_string(sizes[i]));
    }
    for (std::size_t c = 0; c < counts[i]; ++c) {
      cloud.add_field(c == 0 ? names[i] : names[i] + "_" + std::to_string(c), kind, sizes[i]);
    }
  }
  if (data == "ascii") {
    read_ascii(in, cloud, path, true);
  } else if (data == "binary") {
    read_binary(in, cloud, false, path, true);
  } else {
    fail(path, "PCD DATA '" + data + "' is not supported (use ascii or binary)");
  }
  return cloud;
}

}  // namespace

LidarScan load_point_cloud(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".ply" && ext != ".pcd")
    fail(path, "unknown point cloud format (expected .pcd or .ply)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file");
  const RawCloud cloud = ext == ".ply" ? read_ply(in, path) : read_pcd(in, path);
  const Field* x = cloud.find({"x"});
  const Field* y = cloud.find({"y"});
  const Field* z = cloud.find({"z"});
  if (!x || !y || !z) fail(path, "the cloud has no x/y/z fields");
  const Field* intensity = cloud.find({"intensity", "scalar_intensity", "reflectivity"});
  const Field* ring = cloud.find({"ring"});
  const Field* time = cloud.find({"time", "t"});
  // "time" is seconds after the scan's stamp (Velodyne drivers, our own files); an Ouster's "t"
  // is an unsigned integer of nanoseconds. A float "t" is taken as seconds.
  const double time_scale = time && time->name == "t" && time->kind != 'F' ? 1e-9 : 1.0;
  LidarScan scan;
  scan.has_ring = ring != nullptr;
  scan.has_time = time != nullptr;
  scan.points.resize(cloud.count);
  for (std::size_t i = 0; i < cloud.count; ++i) {
    LidarPoint& p = scan.points[i];
    p.x = static_cast<float>(cloud.value(i, *x));
    p.y = static_cast<float>(cloud.value(i, *y));
    p.z = static_cast<float>(cloud.value(i, *z));
    if (intensity) p.intensity = static_cast<float>(cloud.value(i, *intensity));
    if (ring) p.ring = static_cast<std::uint16_t>(std::clamp(cloud.value(i, *ring), 0.0, 65535.0));
    if (time) p.time = static_cast<float>(cloud.value(i, *time) * time_scale);
  }
  return scan;
}

}  // namespace lpvimo
