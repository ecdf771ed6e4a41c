// Helpers for the mesh_io tests: files in a per-test temporary directory, and a byte builder for binary files.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "quadify/mesh_io.hpp"

namespace quadify::io::testing {

// A fresh directory for the running test.
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "quadify_mesh_io" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `contents` to `name` in the test's directory and returns the path.
inline std::filesystem::path write_file(const std::string& name, std::string_view contents) {
  const auto path = test_dir() / name;
  std::ofstream(path, std::ios::binary).write(contents.data(), static_cast<std::streamsize>(contents.size()));
  return path;
}

// Builds binary files: native little-endian values (Gmsh binary .msh, STL) or big-endian ones (VTK binary).
class Bytes {
 public:
  Bytes& text(std::string_view s) {
    data_.append(s);
    return *this;
  }
  Bytes& u16(uint16_t v) { return put(v, false); }
  Bytes& u32(uint32_t v) { return put(v, false); }
  Bytes& f32(float v) { return put(v, false); }
  Bytes& i32(int32_t v) { return put(v, false); }
  Bytes& u64(uint64_t v) { return put(v, false); }
  Bytes& f64(double v) { return put(v, false); }
  Bytes& be_i32(int32_t v) { return put(v, true); }
  Bytes& be_i64(int64_t v) { return put(v, true); }
  Bytes& be_f32(float v) { return put(v, true); }
  Bytes& be_f64(double v) { return put(v, true); }
  const std::string& str() const { return data_; }

 private:
  template <class T>
  Bytes& put(T v, bool big_endian) {
    static_assert(std::endian::native == std::endian::little, "these tests build little-endian files");
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if (big_endian) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    data_.append(bytes, sizeof(T));
    return *this;
  }
  std::string data_;
};

// Reads `contents` saved as `name`; the result of read_mesh.
inline ReadResult read_text(const std::string& name, std::string_view contents) {
  return read_mesh(write_file(name, contents));
}

inline bool has_note(const ReadResult& result, std::string_view text) {
  for (const auto& note : result.notes) {
    if (note.find(text) != std::string::npos) return true;
  }
  return false;
}

inline double signed_area(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()));
}

}  // namespace quadify::io::testing
