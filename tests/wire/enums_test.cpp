// The core's option tables against the proto's enums: each core value has its proto value and back, and every proto
// value but the unspecified one names a core value, so that adding a value to one side only fails here.
#include "quadify/wire/enums.hpp"

#include <gtest/gtest.h>

#include <set>

#include "quadify/v1/quadify.pb.h"
#include "quadify/wire/convert.hpp"
#include "quadify/wire/faults.hpp"

namespace quadify::wire {
namespace {

// Both directions over the whole of both enums; `wire_only`: proto values with no core counterpart.
template <typename Enum, typename ProtoEnum>
void expect_one_to_one(std::set<int> wire_only = {}) {
  std::set<int> seen;
  for (const OptionName<Enum>& entry : option_names<Enum>()) {
    const ProtoEnum proto = to_proto_enum<ProtoEnum>(entry.value);
    EXPECT_NE(static_cast<int>(proto), 0) << entry.name << " has no proto value";
    EXPECT_TRUE(seen.insert(static_cast<int>(proto)).second) << entry.name << " shares its proto value";
    EXPECT_EQ((from_proto_enum<Enum, ProtoEnum>(proto)), entry.value) << entry.name;
  }
  const auto* descriptor = google::protobuf::GetEnumDescriptor<ProtoEnum>();
  for (int k = 0; k < descriptor->value_count(); ++k) {
    const int number = descriptor->value(k)->number();
    if (number == 0 || wire_only.count(number)) {
      EXPECT_EQ((from_proto_enum<Enum, ProtoEnum>(number)), std::nullopt) << descriptor->value(k)->name();
      continue;
    }
    EXPECT_TRUE(seen.count(number)) << descriptor->value(k)->name() << " has no core value";
  }
  EXPECT_EQ((from_proto_enum<Enum, ProtoEnum>(1000)), std::nullopt);
}

TEST(WireEnums, EveryOptionEnumMapsOneToOne) {
  expect_one_to_one<PairingStrategy, v1::PairingStrategy>();
  expect_one_to_one<SmoothingMethod, v1::SmoothingMethod>();
  expect_one_to_one<Averaging, v1::Averaging>();
  expect_one_to_one<Retriangulation, v1::Retriangulation>();
  expect_one_to_one<AttachedField::At, v1::AttachedField::Location>();
  expect_one_to_one<AttachedField::Kind, v1::AttachedField::Kind>();
}

TEST(WireEnums, EveryFaultKindMapsOneToOneButTheWiresOwn) {
  expect_one_to_one<FaultKind, v1::FaultKind>({v1::FAULT_MALFORMED_REQUEST});
  EXPECT_EQ(wire::to_proto(FaultKind::kZeroArea), v1::FAULT_ZERO_AREA);  // by name, whatever the numbers
  EXPECT_EQ(wire::from_proto(v1::FAULT_NON_ORIENTABLE), FaultKind::kNonOrientable);
  EXPECT_EQ(wire::from_proto(v1::FAULT_MALFORMED_REQUEST), std::nullopt);
}

TEST(WireEnums, NamesFollowTheCoreTable) {
  EXPECT_EQ(proto_enum_prefix<v1::PairingStrategy>(), "PAIRING_");
  EXPECT_EQ(proto_enum_name<v1::FaultKind>("index_out_of_range"), "FAULT_INDEX_OUT_OF_RANGE");
  EXPECT_EQ(proto_enum_name<v1::SmoothingMethod>("a-b"), "SMOOTHING_A_B");
  EXPECT_EQ((proto_enum_names_text<PairingStrategy, v1::PairingStrategy>()),
            "PAIRING_GREEDY, PAIRING_REPAIR or PAIRING_OPTIMAL");
}

// An unknown value is a fault naming the field, the value and every value there is, from the same table.
TEST(WireEnums, UnknownValuesAreFaultsListingTheKnownOnes) {
  v1::ConvertRequest request;
  request.mutable_options()->set_pairing(static_cast<v1::PairingStrategy>(77));
  request.mutable_options()->set_smoothing(static_cast<v1::SmoothingMethod>(5));
  request.mutable_field()->mutable_attached()->set_kind(static_cast<v1::AttachedField::Kind>(9));
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(request, out, faults);
  ASSERT_EQ(faults.total(), 3u);
  for (const v1::Fault& fault : faults.faults()) EXPECT_EQ(fault.kind(), v1::FAULT_BAD_OPTION);
  EXPECT_EQ(faults.faults(0).message(),
            "field.attached.kind has unknown value 9; the attached field kind is one of KIND_VECTOR or KIND_TENSOR");
  EXPECT_EQ(faults.faults(1).message(),
            "options.pairing has unknown value 77; the pairing is one of PAIRING_GREEDY, PAIRING_REPAIR or "
            "PAIRING_OPTIMAL");
  EXPECT_EQ(faults.faults(2).message(),
            "options.smoothing has unknown value 5; the smoothing is one of SMOOTHING_GUARDED or SMOOTHING_LAPLACIAN");
}

TEST(WireEnums, UnspecifiedValuesAreTheCoreDefaults) {
  CoreRequest out;
  v1::FaultReport faults;
  v1::ConvertRequest request;
  request.mutable_field()->mutable_attached();
  from_proto(request, out, faults);
  ASSERT_EQ(faults.total(), 0u);
  const ConvertOptions defaults;
  EXPECT_EQ(out.options.pairing, defaults.pairing);
  EXPECT_EQ(out.options.smoothing, defaults.smoothing);
  EXPECT_EQ(out.options.field.averaging, defaults.field.averaging);
  EXPECT_EQ(out.options.field.attached.at, AttachedField{}.at);
  EXPECT_EQ(out.options.field.attached.kind, AttachedField{}.kind);
}

}  // namespace
}  // namespace quadify::wire
