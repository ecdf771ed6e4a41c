// Core enum <-> proto enum, by name: the core's option table (option_names.hpp) is the one table of each enum,
// and a proto enum's values are named after it. A core value "cg-diagonal" is the proto value PREFIX_CG_DIAGONAL,
// where PREFIX_ is what the proto enum's zero value, PREFIX_UNSPECIFIED, starts with (PAIRING_, SMOOTHING_, …).
// Adding a value to both enums needs no translation code; tests/wire checks that the two agree.
#pragma once

#include <google/protobuf/generated_enum_reflection.h>

#include <optional>
#include <string>
#include <string_view>

#include "quadify/option_names.hpp"

namespace quadify::wire {

// The prefix of a proto enum's value names: PAIRING_ of PAIRING_UNSPECIFIED.
template <typename ProtoEnum>
std::string proto_enum_prefix() {
  constexpr std::string_view kZero = "UNSPECIFIED";
  const std::string& zero = google::protobuf::GetEnumDescriptor<ProtoEnum>()->FindValueByNumber(0)->name();
  return zero.size() >= kZero.size() ? zero.substr(0, zero.size() - kZero.size()) : std::string();
}

// The proto name a core option name stands for: PREFIX_ and the name in capitals, '-' as '_'.
template <typename ProtoEnum>
std::string proto_enum_name(std::string_view core_name) {
  std::string name = proto_enum_prefix<ProtoEnum>();
  for (const char c : core_name) name += c == '-' ? '_' : static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return name;
}

// The proto value of a core value; the zero value (PREFIX_UNSPECIFIED) when the proto enum has no such name.
template <typename ProtoEnum, typename Enum>
ProtoEnum to_proto_enum(Enum value) {
  const auto* found =
      google::protobuf::GetEnumDescriptor<ProtoEnum>()->FindValueByName(proto_enum_name<ProtoEnum>(option_name(value)));
  return static_cast<ProtoEnum>(found == nullptr ? 0 : found->number());
}

// The core value of a proto value; nothing for the zero value (unspecified) or a number neither side knows.
template <typename Enum, typename ProtoEnum>
std::optional<Enum> from_proto_enum(int value) {
  if (value == 0) return std::nullopt;
  for (const OptionName<Enum>& entry : option_names<Enum>())
    if (static_cast<int>(to_proto_enum<ProtoEnum>(entry.value)) == value) return entry.value;
  return std::nullopt;
}

// "PAIRING_GREEDY, PAIRING_REPAIR or PAIRING_OPTIMAL": the proto names of the core's values, for messages.
template <typename Enum, typename ProtoEnum>
std::string proto_enum_names_text() {
  std::string text;
  const auto table = option_names<Enum>();
  for (size_t k = 0; k < table.size(); ++k) {
    if (k > 0) text += k + 1 == table.size() ? " or " : ", ";
    text += proto_enum_name<ProtoEnum>(table[k].name);
  }
  return text;
}

}  // namespace quadify::wire
