#include "bench.hpp"

#include <absl/status/status.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/support/proto_buffer_reader.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "conversion.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "report.hpp"
#include "rpc.hpp"

namespace quadify::client {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

grpc::ByteBuffer serialized(const google::protobuf::Message& message) {
  const std::string bytes = message.SerializeAsString();
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

// How many of `size` bytes are below 0x80 (a varint's last byte): eight at a time, by their high bits.
uint64_t last_bytes_of_varints(const unsigned char* bytes, size_t size) {
  uint64_t count = 0;
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t word;
    std::memcpy(&word, bytes + i, 8);
    count += static_cast<uint64_t>(std::popcount(~word & 0x8080808080808080ull));
  }
  for (; i < size; ++i) count += bytes[i] < 0x80;
  return count;
}

// ---- what is sent ----

struct PreparedMalformed {
  std::string name;
  v1::FaultKind fault;
  grpc::ByteBuffer request;
};

// One mesh file, its valid request and its malformed variants, serialized once.
struct Target {
  std::string file;
  uint64_t triangles = 0;
  grpc::ByteBuffer valid;
  std::vector<PreparedMalformed> malformed;
};

// False (the error printed) when the file cannot be read or its field built.
bool prepare_target(const std::string& file, const BenchArgs& args, const FieldSpec& spec, Target& target) {
  TriMesh mesh;
  std::vector<std::string> notes;
  const Outcome read = read_input(file, mesh, notes);
  for (const std::string& note : notes) std::cerr << "quadify: note: " << file << ": " << note << "\n";
  if (!read.ok()) {
    std::cerr << "quadify: " << read.message << "\n";
    return false;
  }
  if (mesh.triangles.size() < 2) {
    std::cerr << "quadify: " << file << ": bench needs a mesh of at least two triangles\n";
    return false;
  }
  ConvertOptions options;
  std::vector<std::string> warnings;
  if (const Outcome made = make_options(args, spec, mesh, options, warnings); !made.ok()) {
    std::cerr << "quadify: " << made.message << "\n";
    return false;
  }
  for (const std::string& warning : warnings) std::cerr << "quadify: warning: " << file << ": " << warning << "\n";
  v1::ConvertRequest request = wire::to_proto(mesh, options);
  request.set_faults_in_response(args.all_faults);
  target.file = file;
  target.triangles = mesh.triangles.size();
  target.valid = serialized(request);
  for (MalformedRequest& bad : malformed_variants(request)) {
    target.malformed.push_back({std::move(bad.name), bad.fault, serialized(bad.request)});
  }
  return true;
}

// ---- what came back ----

struct ClassTally {
  uint64_t requests = 0;
  std::map<std::string, uint64_t> expected, unexpected;  // by outcome label
};

// One client's counts; merged into the run's at the end.
struct Tally {
  std::array<ClassTally, kRequestClasses> classes;
  std::map<std::string, uint64_t> status_codes;    // by code name
  std::map<std::string, uint64_t> malformed_sent;  // by variant name
  std::vector<std::vector<double>> conversion_ms;  // per target: valid requests answered OK
  std::vector<std::string> unexpected_examples;    // the first few, with their messages
  static constexpr size_t kMaxExamples = 10;

  void merge(const Tally& other) {
    for (int c = 0; c < kRequestClasses; ++c) {
      classes[c].requests += other.classes[c].requests;
      for (const auto& [label, n] : other.classes[c].expected) classes[c].expected[label] += n;
      for (const auto& [label, n] : other.classes[c].unexpected) classes[c].unexpected[label] += n;
    }
    for (const auto& [code, n] : other.status_codes) status_codes[code] += n;
    for (const auto& [name, n] : other.malformed_sent) malformed_sent[name] += n;
    conversion_ms.resize(std::max(conversion_ms.size(), other.conversion_ms.size()));
    for (size_t t = 0; t < other.conversion_ms.size(); ++t) {
      conversion_ms[t].insert(conversion_ms[t].end(), other.conversion_ms[t].begin(), other.conversion_ms[t].end());
    }
    for (const std::string& example : other.unexpected_examples) {
      if (unexpected_examples.size() < kMaxExamples) unexpected_examples.push_back(example);
    }
  }
};

// Shared by the clients and read by the progress line.
struct LiveCounts {
  std::atomic<uint64_t> requests{0}, not_ok{0}, unexpected{0};
  std::atomic<uint64_t> malformed_drawn{0};  // malformed requests so far, all clients: the next variant's turn
};

// ---- one client ----

const std::string& convert_method() {
  static const std::string method = "/" + std::string(v1::MeshConverter::service_full_name()) + "/Convert";
  return method;
}

// One call within `timeout_seconds` (0: none); a deadline `limit` after the start for kDeadline instead, a TryCancel
// `limit` after it for kCancel.
grpc::Status call_once(const Connection& connection, grpc::GenericStub& stub, const grpc::ByteBuffer& request,
                       grpc::ByteBuffer& response, RequestClass request_class, std::chrono::microseconds limit,
                       double timeout_seconds) {
  grpc::ClientContext context;
  connection.prepare(context);
  if (request_class == RequestClass::kDeadline) {
    context.set_deadline(std::chrono::system_clock::now() + limit);
  } else {
    set_timeout(context, timeout_seconds);
  }
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  grpc::Status status;
  stub.UnaryCall(&context, convert_method(), grpc::StubOptions(), &request, &response, [&](grpc::Status s) {
    std::lock_guard lock(mutex);
    status = std::move(s);
    done = true;
    finished.notify_one();
  });
  std::unique_lock lock(mutex);
  if (request_class == RequestClass::kCancel && !finished.wait_for(lock, limit, [&] { return done; })) {
    context.TryCancel();
  }
  finished.wait(lock, [&] { return done; });
  return status;
}

struct ClientPlan {
  const Connection* connection;
  const std::vector<Target>* targets;
  double malformed_fraction, cancel_fraction;
  double timeout_seconds;
  bool all_quad;
  Clock::time_point end;
  uint64_t seed;
};

RequestClass class_of_draw(double draw, const ClientPlan& plan) {
  if (draw < plan.malformed_fraction) return RequestClass::kMalformed;
  draw -= plan.malformed_fraction;
  if (draw < plan.cancel_fraction / 2) return RequestClass::kDeadline;
  if (draw < plan.cancel_fraction) return RequestClass::kCancel;
  return RequestClass::kValid;
}

Tally run_client(const ClientPlan& plan, grpc::GenericStub& stub, LiveCounts& live) {
  const std::vector<Target>& targets = *plan.targets;
  Tally tally;
  tally.conversion_ms.resize(targets.size());
  // A deadline or cancel comes uniformly within the mesh's typical conversion time, so that some calls are caught in
  // the queue, some mid-conversion and some finish first. Until a mesh has been converted, 5 ms.
  std::vector<double> typical_ms(targets.size(), 5.0);
  std::mt19937_64 random(plan.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (Clock::now() < plan.end) {
    const size_t t = std::uniform_int_distribution<size_t>(0, targets.size() - 1)(random);
    const Target& target = targets[t];
    const RequestClass request_class = class_of_draw(unit(random), plan);
    const grpc::ByteBuffer* request = &target.valid;
    v1::FaultKind fault = v1::FAULT_UNSPECIFIED;
    if (request_class == RequestClass::kMalformed) {
      // The variants take turns across all clients, so that any 9 malformed requests cover all 9 ways.
      const PreparedMalformed& bad = target.malformed[live.malformed_drawn.fetch_add(1) % target.malformed.size()];
      request = &bad.request;
      fault = bad.fault;
      ++tally.malformed_sent[bad.name];
    }
    const auto within_typical = [&] {
      return std::chrono::microseconds(static_cast<int64_t>(1000 * typical_ms[t] * unit(random)));
    };

    grpc::ByteBuffer response_bytes;
    const auto start = Clock::now();
    const grpc::Status status = call_once(*plan.connection, stub, *request, response_bytes, request_class,
                                          within_typical(), plan.timeout_seconds);
    const double ms = ms_between(start, Clock::now());

    bool consistent = true;
    if (status.ok()) {
      v1::ConvertResponse response;
      consistent = grpc::SerializationTraits<v1::ConvertResponse>::Deserialize(&response_bytes, &response).ok() &&
                   response_accounts_for_input(response, target.triangles, plan.all_quad);
    }
    const bool expected = is_expected(request_class, status, fault, consistent);
    const std::string label = outcome_label(status) + (consistent ? "" : ":inconsistent");
    ClassTally& counts = tally.classes[static_cast<int>(request_class)];
    ++counts.requests;
    ++(expected ? counts.expected : counts.unexpected)[label];
    ++tally.status_codes[absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()))];
    if (request_class == RequestClass::kValid && status.ok()) {
      tally.conversion_ms[t].push_back(ms);
      typical_ms[t] = 0.8 * typical_ms[t] + 0.2 * ms;
    }
    if (!expected && tally.unexpected_examples.size() < Tally::kMaxExamples) {
      tally.unexpected_examples.push_back(std::string(class_name(request_class)) + " " + target.file + ": " + label +
                                          ": " + status.error_message().substr(0, 200));
    }
    live.requests.fetch_add(1, std::memory_order_relaxed);
    if (!status.ok()) live.not_ok.fetch_add(1, std::memory_order_relaxed);
    if (!expected) live.unexpected.fetch_add(1, std::memory_order_relaxed);
    // Refused as busy: come back within a typical conversion time, as a client that heeds the push-back would,
    // rather than spin on refusals.
    if (label == "RESOURCE_EXHAUSTED:busy") std::this_thread::sleep_for(within_typical());
  }
  return tally;
}

// ---- the report ----

nlohmann::json latency_json(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (const double x : ms) sum += x;
  return {{"count", ms.size()},        {"mean", ms.empty() ? 0.0 : sum / static_cast<double>(ms.size())},
          {"p50", percentile(ms, 50)}, {"p95", percentile(ms, 95)},
          {"p99", percentile(ms, 99)}, {"max", ms.empty() ? 0.0 : ms.back()}};
}

nlohmann::json report_json(const BenchArgs& args, const std::vector<Target>& targets, const Tally& tally,
                           double elapsed_s) {
  uint64_t requests = 0, expected = 0, unexpected = 0;
  nlohmann::json classes = nlohmann::json::object();
  for (int c = 0; c < kRequestClasses; ++c) {
    const ClassTally& counts = tally.classes[c];
    requests += counts.requests;
    for (const auto& [label, n] : counts.expected) expected += n;
    for (const auto& [label, n] : counts.unexpected) unexpected += n;
    classes[class_name(static_cast<RequestClass>(c))] = {
        {"requests", counts.requests}, {"expected", counts.expected}, {"unexpected", counts.unexpected}};
  }
  std::vector<double> all_ms;
  nlohmann::json meshes = nlohmann::json::array();
  for (size_t t = 0; t < targets.size(); ++t) {
    const std::vector<double> ms = t < tally.conversion_ms.size() ? tally.conversion_ms[t] : std::vector<double>{};
    all_ms.insert(all_ms.end(), ms.begin(), ms.end());
    meshes.push_back({{"file", targets[t].file},
                      {"triangles", targets[t].triangles},
                      {"conversions_per_s", static_cast<double>(ms.size()) / elapsed_s},
                      {"latency_ms", latency_json(ms)}});
  }
  const uint64_t conversions = all_ms.size();
  return {{"server", args.connection.server},
          {"clients", args.clients},
          {"duration_s", args.duration_seconds},
          {"elapsed_s", elapsed_s},
          {"field", args.field},
          {"pairing", args.pairing},
          {"malformed_fraction", args.malformed_fraction},
          {"cancel_fraction", args.cancel_fraction},
          {"seed", args.seed},
          {"requests", requests},
          {"requests_per_s", static_cast<double>(requests) / elapsed_s},
          {"conversions", conversions},
          {"conversions_per_s", static_cast<double>(conversions) / elapsed_s},
          {"latency_ms", latency_json(all_ms)},
          {"status_counts", tally.status_codes},
          {"expected", expected},
          {"unexpected", unexpected},
          {"classes", classes},
          {"malformed_sent", tally.malformed_sent},
          {"meshes", meshes},
          {"unexpected_examples", tally.unexpected_examples}};
}

std::string counts_text(const nlohmann::json& counts) {
  std::string text;
  for (const auto& [label, n] : counts.items()) text += (text.empty() ? "" : ", ") + label + " " + n.dump();
  return text.empty() ? "-" : text;
}

void print_report(const nlohmann::json& r) {
  const auto& lat = r["latency_ms"];
  std::printf("%llu requests in %.1f s: %.1f requests/s, %.1f conversions/s (%d clients)\n",
              static_cast<unsigned long long>(r["requests"].get<uint64_t>()), r["elapsed_s"].get<double>(),
              r["requests_per_s"].get<double>(), r["conversions_per_s"].get<double>(), r["clients"].get<int>());
  std::printf("conversion latency (ms): p50 %.2f  p95 %.2f  p99 %.2f  max %.2f\n", lat["p50"].get<double>(),
              lat["p95"].get<double>(), lat["p99"].get<double>(), lat["max"].get<double>());
  std::printf("status codes: %s\n", counts_text(r["status_counts"]).c_str());
  for (const auto& [name, c] : r["classes"].items()) {
    if (c["requests"].get<uint64_t>() == 0) continue;
    std::printf("  %-9s %8llu requests; expected: %s; unexpected: %s\n", name.c_str(),
                static_cast<unsigned long long>(c["requests"].get<uint64_t>()), counts_text(c["expected"]).c_str(),
                counts_text(c["unexpected"]).c_str());
  }
  for (const auto& mesh : r["meshes"]) {
    const auto& m = mesh["latency_ms"];
    std::printf("  %s (%llu triangles): %.1f conversions/s, p50 %.2f  p95 %.2f  p99 %.2f ms\n",
                mesh["file"].get<std::string>().c_str(),
                static_cast<unsigned long long>(mesh["triangles"].get<uint64_t>()),
                mesh["conversions_per_s"].get<double>(), m["p50"].get<double>(), m["p95"].get<double>(),
                m["p99"].get<double>());
  }
  std::printf("unexpected statuses: %llu\n", static_cast<unsigned long long>(r["unexpected"].get<uint64_t>()));
  for (const auto& example : r["unexpected_examples"]) std::printf("  %s\n", example.get<std::string>().c_str());
}

}  // namespace

// ---- the parts ----

const char* class_name(RequestClass request_class) {
  switch (request_class) {
    case RequestClass::kValid:
      return "valid";
    case RequestClass::kMalformed:
      return "malformed";
    case RequestClass::kDeadline:
      return "deadline";
    case RequestClass::kCancel:
      return "cancel";
  }
  return "?";
}

std::vector<MalformedRequest> malformed_variants(const v1::ConvertRequest& valid) {
  const v1::Mesh& mesh = valid.mesh();
  const auto vertex_count = static_cast<uint32_t>(mesh.coordinates_size() / 2);
  std::vector<MalformedRequest> out;
  const auto variant = [&](std::string name, v1::FaultKind fault) -> v1::ConvertRequest& {
    out.push_back({std::move(name), fault, valid});
    return out.back().request;
  };
  // Adds a triangle on three new vertices, away from the mesh (beyond its largest x).
  const auto add_isolated_triangle = [](v1::ConvertRequest& request, std::array<double, 6> corners) {
    v1::Mesh& m = *request.mutable_mesh();
    double x_max = -INFINITY;
    for (int i = 0; i < m.coordinates_size(); i += 2) x_max = std::max(x_max, m.coordinates(i));
    const auto first = static_cast<uint32_t>(m.coordinates_size() / 2);
    for (int i = 0; i < 6; i += 2) {
      m.add_coordinates(x_max + 1 + corners[i]);
      m.add_coordinates(corners[i + 1]);
    }
    for (uint32_t v = first; v < first + 3; ++v) m.add_triangles(v);
    if (m.regions_size() > 0) m.add_regions(m.regions(0));
  };

  variant("index out of range", v1::FAULT_INDEX_OUT_OF_RANGE).mutable_mesh()->set_triangles(0, vertex_count);
  {
    v1::Mesh& m = *variant("repeated vertex", v1::FAULT_REPEATED_VERTEX).mutable_mesh();
    m.set_triangles(1, m.triangles(0));
  }
  add_isolated_triangle(variant("zero area", v1::FAULT_ZERO_AREA), {0, 0, 1, 1, 2, 2});
  add_isolated_triangle(variant("coordinate range", v1::FAULT_COORDINATE_RANGE), {0, 0, 1e-120, 0, 0, 1e-120});
  variant("non-finite coordinate", v1::FAULT_NON_FINITE_COORDINATE).mutable_mesh()->set_coordinates(0, NAN);
  {
    v1::Mesh& m = *variant("duplicate triangle", v1::FAULT_DUPLICATE_TRIANGLE).mutable_mesh();
    for (int i = 0; i < 3; ++i) m.add_triangles(m.triangles(i));
    if (m.regions_size() > 0) m.add_regions(m.regions(0));
  }
  variant("ragged triangle list", v1::FAULT_MALFORMED_REQUEST).mutable_mesh()->add_triangles(0);
  {
    v1::Mesh& m = *variant("empty mesh", v1::FAULT_EMPTY_MESH).mutable_mesh();
    m.clear_coordinates();
    m.clear_triangles();
    m.clear_regions();
    m.clear_tagged_edges();
    m.clear_tagged_edge_tags();
  }
  variant("weight out of range", v1::FAULT_BAD_WEIGHT).mutable_field()->set_weight(1.5);
  return out;
}

std::string outcome_label(const grpc::Status& status) {
  std::string label = absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()));
  if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED &&
      status.error_message().find("busy") != std::string::npos) {
    label += ":busy";
  }
  return label;
}

bool is_expected(RequestClass request_class, const grpc::Status& status, v1::FaultKind fault,
                 bool response_consistent) {
  if (outcome_label(status) == "RESOURCE_EXHAUSTED:busy") return true;
  if (status.ok() && !response_consistent) return false;
  switch (request_class) {
    case RequestClass::kValid:
      return status.ok();
    case RequestClass::kMalformed: {
      v1::FaultReport faults;
      if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT || !faults_of(status, faults)) return false;
      return std::any_of(faults.faults().begin(), faults.faults().end(),
                         [&](const v1::Fault& f) { return f.kind() == fault; });
    }
    case RequestClass::kDeadline:
      return status.ok() || status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
    case RequestClass::kCancel:
      return status.ok() || status.error_code() == grpc::StatusCode::CANCELLED;
  }
  return false;
}

bool response_accounts_for_input(const v1::ConvertResponse& response, uint64_t input_triangles, bool all_quad) {
  if (response.quads_size() % 4 != 0 || response.triangles_size() % 3 != 0 ||
      response.quad_sources_size() != response.quads_size() / 2 ||
      response.triangle_sources_size() != response.triangles_size() / 3) {
    return false;
  }
  std::vector<uint32_t> uses(input_triangles, 0);
  const auto use = [&](int32_t source) {
    if (source < 0 || static_cast<uint64_t>(source) >= input_triangles) return false;
    ++uses[static_cast<size_t>(source)];
    return true;
  };
  for (int q = 0; q < response.quad_sources_size(); q += 2) {
    const int32_t second = response.quad_sources(q + 1);
    if (!use(response.quad_sources(q)) || !((all_quad && second == -1) || use(second))) return false;
  }
  for (const int32_t source : response.triangle_sources()) {
    if (!use(source)) return false;
  }
  return std::all_of(uses.begin(), uses.end(), [&](uint32_t n) { return all_quad ? n >= 1 : n == 1; });
}

bool count_output_values(grpc::ByteBuffer& bytes, uint64_t& quad_values, uint64_t& triangle_values) {
  using google::protobuf::internal::WireFormatLite;
  quad_values = triangle_values = 0;
  grpc::ProtoBufferReader reader(&bytes);
  google::protobuf::io::CodedInputStream input(&reader);
  for (uint32_t tag = input.ReadTag(); tag != 0; tag = input.ReadTag()) {
    const int field = WireFormatLite::GetTagFieldNumber(tag);
    uint64_t* count = field == 3 ? &quad_values : field == 4 ? &triangle_values : nullptr;
    if (count == nullptr) {
      if (!WireFormatLite::SkipField(&input, tag)) return false;
    } else if (WireFormatLite::GetTagWireType(tag) == WireFormatLite::WIRETYPE_VARINT) {  // one unpacked value
      uint64_t value = 0;
      if (!input.ReadVarint64(&value)) return false;
      ++*count;
    } else {
      uint32_t length = 0;
      if (WireFormatLite::GetTagWireType(tag) != WireFormatLite::WIRETYPE_LENGTH_DELIMITED ||
          !input.ReadVarint32(&length)) {
        return false;
      }
      while (length > 0) {
        const void* data = nullptr;
        int size = 0;
        if (!input.GetDirectBufferPointer(&data, &size) || size <= 0) return false;
        const uint32_t chunk = std::min<uint32_t>(length, static_cast<uint32_t>(size));
        *count += last_bytes_of_varints(static_cast<const unsigned char*>(data), chunk);
        length -= chunk;
        input.Skip(static_cast<int>(chunk));
      }
    }
  }
  return input.ConsumedEntireMessage();
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const auto rank = static_cast<size_t>(std::ceil(p / 100 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1];
}

// ---- the command ----

CLI::App* add_bench_command(CLI::App& app, BenchArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "load a server with concurrent conversions; prints throughput, latency percentiles and status counts");
  cmd->add_option("--clients", args.clients, "concurrent clients (calls in flight), on one channel")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--duration", args.duration_seconds, "seconds to start new calls for")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--mesh", args.meshes, "triangle mesh files, each read once; every call picks one at random")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--malformed-fraction", args.malformed_fraction,
                  "fraction of calls with one bad-input fault (expected: INVALID_ARGUMENT naming it)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--cancel-fraction", args.cancel_fraction,
                  "fraction of calls given a short deadline or cancelled mid-call (expected: DEADLINE_EXCEEDED or "
                  "CANCELLED, or OK when they finish first)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", args.seed, "seed of the clients' choices")->capture_default_str();
  cmd->add_option("--json", args.json, "write the report as one JSON object");
  return cmd;
}

int run_bench(const BenchArgs& args) {
  if (args.malformed_fraction + args.cancel_fraction > 1) {
    std::cerr << "quadify: --malformed-fraction plus --cancel-fraction is more than 1\n";
    return kExitUsage;
  }
  FieldSpec spec;
  if (const Outcome parsed = parse_field(args.field, spec); !parsed.ok()) {
    std::cerr << "quadify: " << parsed.message << "\n";
    return parsed.exit_code;
  }
  std::vector<Target> targets(args.meshes.size());
  for (size_t t = 0; t < targets.size(); ++t) {
    if (!prepare_target(args.meshes[t], args, spec, targets[t])) return kExitBadInput;
  }
  std::string error;
  const auto connection = connect(with_environment(args.connection), error);
  if (!connection) {
    std::cerr << "quadify: " << error << "\n";
    return kExitUsage;
  }
  if (!wait_connected(*connection->channel, std::chrono::system_clock::now() + std::chrono::seconds(5))) {
    std::cerr << "quadify: cannot reach the server at " << args.connection.server << "\n";
    return kExitUnreachable;
  }
  grpc::GenericStub stub(connection->channel);

  LiveCounts live;
  const auto start = Clock::now();
  const ClientPlan plan{
      .connection = &*connection,
      .targets = &targets,
      .malformed_fraction = args.malformed_fraction,
      .cancel_fraction = args.cancel_fraction,
      .timeout_seconds = args.timeout_seconds,
      .all_quad = args.all_quad,
      .end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(args.duration_seconds)),
      .seed = 0,
  };
  std::vector<Tally> tallies(static_cast<size_t>(args.clients));
  std::vector<std::thread> clients;
  for (int c = 0; c < args.clients; ++c) {
    clients.emplace_back([&, c] {
      ClientPlan mine = plan;
      mine.seed = args.seed * 1000003 + static_cast<uint64_t>(c);
      tallies[static_cast<size_t>(c)] = run_client(mine, stub, live);
    });
  }
  if (isatty(STDERR_FILENO)) {
    while (Clock::now() < plan.end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const double elapsed = ms_between(start, Clock::now()) / 1000;
      const uint64_t requests = live.requests.load();
      std::fprintf(stderr, "\r%6.1f / %.0f s  %llu requests  %.1f/s  not OK %llu (unexpected %llu)   ", elapsed,
                   args.duration_seconds, static_cast<unsigned long long>(requests),
                   static_cast<double>(requests) / elapsed, static_cast<unsigned long long>(live.not_ok.load()),
                   static_cast<unsigned long long>(live.unexpected.load()));
    }
    std::fprintf(stderr, "\n");
  }
  for (std::thread& client : clients) client.join();
  const double elapsed_s = ms_between(start, Clock::now()) / 1000;

  Tally total;
  for (const Tally& tally : tallies) total.merge(tally);
  const nlohmann::json report = report_json(args, targets, total, elapsed_s);
  print_report(report);
  if (!args.json.empty()) {
    if (const std::string json_error = write_json(args.json, report); !json_error.empty()) {
      std::cerr << "quadify: " << json_error << "\n";
      return kExitFailure;
    }
  }
  return report["unexpected"].get<uint64_t>() == 0 ? kExitOk : kExitFailure;
}

}  // namespace quadify::client
