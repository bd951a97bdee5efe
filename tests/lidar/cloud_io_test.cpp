#include "lpvimo/lidar/cloud_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/lidar/voxel_filter.hpp"

namespace lpvimo {
namespace {

std::string temp_file(const std::string& name, const std::string& contents) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

template <typename T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

TEST(CloudIo, ReadsBinaryPlyWithRingAndTime) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float "
      "y\nproperty float z\nproperty float scalar_intensity\nproperty ushort ring\nproperty double "
      "time\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 2; ++i) {
    append<float>(s, 1.0f + i);
    append<float>(s, 2.0f);
    append<float>(s, 3.0f);
    append<float>(s, 50.0f);
    append<std::uint16_t>(s, static_cast<std::uint16_t>(7 + i));
    append<double>(s, 0.05 * i);
  }
  const LidarScan scan = load_point_cloud(temp_file("lpvimo_io_test.ply", s));
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_TRUE(scan.has_ring);
  EXPECT_TRUE(scan.has_time);
  EXPECT_EQ(scan.points[1].x, 2.0f);
  EXPECT_EQ(scan.points[1].intensity, 50.0f);
  EXPECT_EQ(scan.points[1].ring, 8);
  EXPECT_FLOAT_EQ(scan.points[1].time, 0.05f);
}

TEST(CloudIo, ReadsAsciiPlyAndPcd) {
  const LidarScan ply = load_point_cloud(temp_file(
      "lpvimo_io_test_ascii.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty "
      "float z\nend_header\n1 2 3\n4 5 6\n"));
  ASSERT_EQ(ply.points.size(), 2u);
  EXPECT_FALSE(ply.has_ring);
  EXPECT_FALSE(ply.has_time);
  EXPECT_EQ(ply.points[1].z, 6.0f);
  const LidarScan pcd = load_point_cloud(
      temp_file("lpvimo_io_test.pcd",
                "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\n"
                "TYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
                "1 2 3 10 4 0.01\n-1 -2 -3 20 5 0.02\n"));
  ASSERT_EQ(pcd.points.size(), 2u);
  EXPECT_TRUE(pcd.has_ring && pcd.has_time);
  EXPECT_EQ(pcd.points[1].ring, 5);
  EXPECT_EQ(pcd.points[1].y, -2.0f);
}

TEST(CloudIo, ReadsBinaryPcd) {
  std::string s =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
      "binary\n";
  append<float>(s, 0.5f);
  append<float>(s, -0.5f);
  append<float>(s, 2.0f);
  const LidarScan scan = load_point_cloud(temp_file("lpvimo_io_test_bin.pcd", s));
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_EQ(scan.points[0].y, -0.5f);
}

// The dataset's scans are read by this reader too: fields by name in any order, unknown ones
// skipped, and a type it cannot decode (here x as a 2-byte float) an error, not a zero.
TEST(CloudIo, PcdFieldsInAnyOrderUnknownOnesSkippedUndecodableRefused) {
  const auto pcd = [](const std::string& x_type) {
    return temp_file("lpvimo_io_fields.pcd",
                     "VERSION 0.7\nFIELDS time extra z y x\nSIZE 4 4 4 4 " + x_type.substr(1) +
                         "\nTYPE F F F F " + x_type.substr(0, 1) +
                         "\nPOINTS 2\nDATA ascii\n0.05 9 3 2 1\n0.06 9 6 5 4\n");
  };
  for (const std::string x_type : {"F4", "I4", "U8"}) {
    const LidarScan scan = load_point_cloud(pcd(x_type));
    ASSERT_EQ(scan.points.size(), 2u) << x_type;
    EXPECT_TRUE(scan.has_time && !scan.has_ring);
    const LidarPoint& p = scan.points[1];
    EXPECT_EQ(std::vector<float>({p.x, p.y, p.z, p.time}), std::vector<float>({4, 5, 6, 0.06f}));
  }
  EXPECT_THROW(load_point_cloud(pcd("F2")), InputError);
}

// An Ouster's "t" is an unsigned integer of nanoseconds after the scan's stamp; "time" (and a
// float "t") is seconds.
TEST(CloudIo, AnIntegerTFieldIsNanoseconds) {
  for (const std::string type : {"U 4", "F 4"}) {
    const std::string value = type[0] == 'U' ? "50000000" : "0.05";
    const LidarScan scan = load_point_cloud(
        temp_file("lpvimo_io_t.pcd", "VERSION 0.7\nFIELDS x y z t\nSIZE 4 4 4 " + type.substr(2) +
                                         "\nTYPE F F F " + type.substr(0, 1) +
                                         "\nPOINTS 1\nDATA ascii\n1 2 3 " + value + "\n"));
    ASSERT_TRUE(scan.has_time);
    EXPECT_FLOAT_EQ(scan.points.at(0).time, 0.05f) << type;
  }
}

// PCL writes nan for a point without a return; such a point is read (and dropped later as a
// missed return, scan_preprocess), not refused with the whole file.
TEST(CloudIo, AnAsciiNanIsReadAsAMissedReturn) {
  const LidarScan scan =
      load_point_cloud(temp_file("lpvimo_io_nan.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS "
                                 "2\nDATA ascii\nnan NaN -nan\n1 +2 3e0\n"));
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_TRUE(std::isnan(scan.points[0].x) && std::isnan(scan.points[0].y) &&
              std::isnan(scan.points[0].z));
  EXPECT_EQ(std::vector<float>({scan.points[1].x, scan.points[1].y, scan.points[1].z}),
            std::vector<float>({1, 2, 3}));
}

TEST(CloudIo, BadFilesRaiseInputErrorNamingTheFile) {
  EXPECT_THROW(load_point_cloud("/nonexistent/cloud.ply"), InputError);
  const std::string truncated = temp_file(
      "lpvimo_io_truncated.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\nproperty float "
      "y\nproperty float z\nend_header\nabc");
  try {
    load_point_cloud(truncated);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(truncated), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_point_cloud(temp_file("lpvimo_io_noxyz.pcd",
                                          "FIELDS a\nSIZE 4\nTYPE F\nPOINTS 0\nDATA ascii\n")),
               InputError);
  EXPECT_THROW(load_point_cloud(temp_file("lpvimo_io.xyz", "1 2 3\n")), InputError);
}

// A header that lies used to end in std::invalid_argument (SIZE x), std::length_error
// (POINTS -1) or a 512 MB allocation (COUNT 4000000000), which no caller expects, or to cut the
// cloud short without a word (POINTS below the records, no POINTS at all, a PLY vertex count
// below the data); an ASCII value with trailing characters was read in part, an integer field
// out of its type's range cast with undefined behaviour; a WIDTH × HEIGHT that wraps passed.
TEST(CloudIo, AHeaderThatLiesIsAnInputErrorNotATruncatedCloud) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  std::string five;
  for (int k = 0; k < 15; ++k) append(five, static_cast<float>(k));
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"size_x",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 x\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n"},
      {"points_negative", head + "POINTS -1\nDATA binary\n" + five},
      {"count_huge", head + "COUNT 1 1 4000000000\nPOINTS 1\nDATA binary\n" + five},
      {"points_huge", head + "POINTS 4611686018427387904\nDATA binary\n" + five},
      {"points_short", head + "POINTS 3\nDATA binary\n" + five},
      {"no_points", head + "DATA binary\n" + five},
      {"width_height", head + "WIDTH 7\nHEIGHT 1\nPOINTS 5\nDATA binary\n" + five},
      // 2³² × 2³² wrapped to 0 in size_t and passed as an empty cloud.
      {"width_height_wrap", head + "WIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 0\nDATA binary\n"},
      {"ascii_extra", head + "POINTS 1\nDATA ascii\n1 2 3\n4 5 6\n"},
      {"ascii_partial", head + "POINTS 1\nDATA ascii\n1.5abc 2 3\n"},
      {"ascii_hex", head + "POINTS 1\nDATA ascii\n0x10 2 3\n"},  // strtod read 16
      {"ring_range",
       "VERSION 0.7\nFIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\nPOINTS 1\nDATA "
       "ascii\n1 2 3 1e30\n"},
  };
  for (const auto& [name, contents] : bad) {
    const std::string path = temp_file("lpvimo_io_" + name + ".pcd", contents);
    try {
      load_point_cloud(path);
      ADD_FAILURE() << name << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << name << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what() << " is not an InputError";
    }
  }
  // Binary bytes read as text used to be printed raw into the message.
  try {
    load_point_cloud(
        temp_file("lpvimo_io_binary_token.pcd", head + "POINTS 1\nDATA ascii\n1 2 \x01\x02\n"));
    ADD_FAILURE() << "binary token accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\x01'), std::string::npos) << what;
    EXPECT_NE(what.find("??"), std::string::npos) << what;
  }
  const std::string ply_short =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nend_header\n" +
      five;
  EXPECT_THROW(load_point_cloud(temp_file("lpvimo_io_short.ply", ply_short)), InputError);
  // The same records with the right counts load.
  EXPECT_EQ(load_point_cloud(temp_file("lpvimo_io_ok.pcd", head +
                                                               "WIDTH 5\nHEIGHT 1\nPOINTS "
                                                               "5\nDATA binary\n" +
                                                               five))
                .points.size(),
            5u);
}

TEST(VoxelFilter, AveragesPointsPerVoxel) {
  const PointCloud3f pts{{0.1f, 0.1f, 0.1f}, {0.3f, 0.3f, 0.3f}, {1.5f, 0.1f, 0.1f}};
  const PointCloud3f out = voxel_downsample(pts, 1.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x(), 0.2f, 1e-6);
  EXPECT_NEAR(out[1].x(), 1.5f, 1e-6);
  EXPECT_THROW(voxel_downsample(pts, 0.0), InputError);
}

// Voxels far from the origin stay apart (a packed key used to clamp every index beyond 2^20
// voxels onto one boundary voxel); a coordinate without a voxel is an error.
TEST(VoxelFilter, FarVoxelsStayApartAndNonFinitePointsAreRefused) {
  const PointCloud3f far{{200e3f, 0, 0}, {300e3f, 0, 0}, {-250e3f, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(voxel_downsample(far, 0.1).size(), 4u);
  const PointCloud3f bad{{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}};
  EXPECT_THROW(voxel_downsample(bad, 0.1), InputError);
}

TEST(VoxelFilter, NearestPointStaysOnTheSurfacesOfACorner) {
  // A floor (z = 0) and a wall (x = 0.5) meet inside the voxel [0, 1)³: the centroid of their
  // points lies on neither, the representative point is one of the floor's or wall's points.
  PointCloud3f pts;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      pts.emplace_back(0.05f + 0.045f * static_cast<float>(i),
                       0.05f + 0.09f * static_cast<float>(j), 0.0f);
      pts.emplace_back(0.5f, 0.05f + 0.09f * static_cast<float>(j),
                       0.05f + 0.09f * static_cast<float>(i));
    }
  }
  pts.emplace_back(1.5f, 0.5f, 0.5f);  // a second voxel with one point
  const auto off_surfaces = [](const Eigen::Vector3f& p) {
    return std::min(std::abs(p.z()), std::abs(p.x() - 0.5f));
  };
  const PointCloud3f centroid = voxel_downsample(pts, 1.0, VoxelPoint::kCentroid);
  const PointCloud3f nearest = voxel_downsample(pts, 1.0, VoxelPoint::kNearestToCentroid);
  ASSERT_EQ(centroid.size(), 2u);
  ASSERT_EQ(nearest.size(), 2u);
  EXPECT_GT(off_surfaces(centroid[0]), 0.1f);
  EXPECT_EQ(off_surfaces(nearest[0]), 0.0f);
  EXPECT_NE(std::find(pts.begin(), pts.end(), nearest[0]), pts.end());
  // No point is nearer the centroid than the one chosen.
  for (const Eigen::Vector3f& p : pts) {
    if (p.x() < 1.0f) {
      EXPECT_GE((p - centroid[0]).squaredNorm(), (nearest[0] - centroid[0]).squaredNorm());
    }
  }
  EXPECT_EQ(nearest[1], Eigen::Vector3f(1.5f, 0.5f, 0.5f));
}

}  // namespace
}  // namespace lpvimo
