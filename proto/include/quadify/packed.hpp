// Copies between flat element arrays (std::array<T, K>, fixed-size Eigen vectors) and packed repeated fields of T.
// Each element is K values of T with no padding, so a whole array moves in one memcpy instead of value by value:
// a 1M-triangle mesh is about 20 MB each way.
#pragma once

#include <google/protobuf/repeated_field.h>

#include <cstring>
#include <type_traits>
#include <vector>

namespace quadify::proto {

template <typename Element, typename T>
constexpr size_t packed_width() {
  static_assert(std::is_same_v<typename Element::value_type, T>, "element and field hold different value types");
  static_assert(sizeof(Element) % sizeof(T) == 0, "element has padding");
  return sizeof(Element) / sizeof(T);
}

// Appends every value of `in`, element by element, to `out`.
template <typename Element, typename T>
void append_packed(const std::vector<Element>& in, google::protobuf::RepeatedField<T>& out) {
  const size_t values = in.size() * packed_width<Element, T>();
  if (values == 0) return;
  out.Reserve(out.size() + static_cast<int>(values));
  std::memcpy(out.AddNAlreadyReserved(static_cast<int>(values)), in.data(), values * sizeof(T));
}

// Replaces `out` with the elements `in` holds; values past the last whole element are ignored (callers check
// the length first).
template <typename Element, typename T>
void assign_packed(const google::protobuf::RepeatedField<T>& in, std::vector<Element>& out) {
  out.resize(static_cast<size_t>(in.size()) / packed_width<Element, T>());
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), in.data(), out.size() * sizeof(Element));
}

// Appends the first `dimension` coordinates of each point (a fixed-size Eigen vector of at least that many).
template <typename Point>
void append_points(const std::vector<Point>& in, int dimension, google::protobuf::RepeatedField<double>& out) {
  if (dimension == static_cast<int>(Point::RowsAtCompileTime)) return append_packed(in, out);
  out.Reserve(out.size() + static_cast<int>(in.size()) * dimension);
  for (const Point& p : in)
    for (int k = 0; k < dimension; ++k) out.AddAlreadyReserved(p[k]);
}

// Replaces `out` with the points of `dimension` values each that `in` holds; components past `dimension` are 0.
template <typename Point>
void assign_points(const google::protobuf::RepeatedField<double>& in, int dimension, std::vector<Point>& out) {
  if (dimension == static_cast<int>(Point::RowsAtCompileTime)) return assign_packed(in, out);
  out.assign(static_cast<size_t>(in.size()) / static_cast<size_t>(dimension), Point::Zero());
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < dimension; ++k) out[i][k] = in[static_cast<int>(i) * dimension + k];
}

}  // namespace quadify::proto
