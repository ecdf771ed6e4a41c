// One name <-> value table per option enum, shared by the CLI, both proto translators and the error messages.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/numerical/linear_solve.hpp"
#include "quadify/pairing.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/smoothing.hpp"
#include "quadify/status.hpp"

namespace quadify {

template <typename Enum>
struct OptionName {
  std::string_view name;
  Enum value;
};

// The table of an enum (specialised for each option enum below; pairing's comes from pairing_strategies()).
template <typename Enum>
std::span<const OptionName<Enum>> option_names();
// What the option is called in messages ("pairing", "smoothing", …).
template <typename Enum>
std::string_view option_title();

template <>
std::span<const OptionName<PairingStrategy>> option_names();
template <>
std::string_view option_title<PairingStrategy>();
template <>
std::span<const OptionName<SmoothingMethod>> option_names();
template <>
std::string_view option_title<SmoothingMethod>();
template <>
std::span<const OptionName<Averaging>> option_names();
template <>
std::string_view option_title<Averaging>();
template <>
std::span<const OptionName<FieldSource>> option_names();
template <>
std::string_view option_title<FieldSource>();
template <>
std::span<const OptionName<numerical::LinearSolver>> option_names();
template <>
std::string_view option_title<numerical::LinearSolver>();
template <>
std::span<const OptionName<AttachedField::At>> option_names();
template <>
std::string_view option_title<AttachedField::At>();
template <>
std::span<const OptionName<AttachedField::Kind>> option_names();
template <>
std::string_view option_title<AttachedField::Kind>();
template <>
std::span<const OptionName<Retriangulation>> option_names();
template <>
std::string_view option_title<Retriangulation>();
// Defined in status.cpp, beside fault_kind_name().
template <>
std::span<const OptionName<FaultKind>> option_names();
template <>
std::string_view option_title<FaultKind>();

// The value of a name, or nothing.
template <typename Enum>
std::optional<Enum> parse_option(std::string_view name) {
  for (const OptionName<Enum>& entry : option_names<Enum>())
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

// The name of a value ("?" for a value no entry has).
template <typename Enum>
std::string_view option_name(Enum value) {
  for (const OptionName<Enum>& entry : option_names<Enum>())
    if (entry.value == value) return entry.name;
  return "?";
}

// Every name, in table order (e.g. for a CLI's list of allowed values).
template <typename Enum>
std::vector<std::string> option_name_list() {
  std::vector<std::string> names;
  for (const OptionName<Enum>& entry : option_names<Enum>()) names.emplace_back(entry.name);
  return names;
}

// "a, b or c".
template <typename Enum>
std::string option_names_text() {
  std::string text;
  const auto table = option_names<Enum>();
  for (size_t k = 0; k < table.size(); ++k) {
    if (k > 0) text += k + 1 == table.size() ? " or " : ", ";
    text += table[k].name;
  }
  return text;
}

// Parses `name` into `out`; else kInvalidArgument naming the option, the value and the valid names.
template <typename Enum>
Status parse_option(std::string_view name, Enum& out) {
  if (const std::optional<Enum> value = parse_option<Enum>(name)) {
    out = *value;
    return Status::ok();
  }
  return {StatusCode::kInvalidArgument, std::string(option_title<Enum>()) + ": '" + std::string(name) +
                                            "' is not one of " + option_names_text<Enum>()};
}

}  // namespace quadify
