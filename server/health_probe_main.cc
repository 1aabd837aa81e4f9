// evr-health: one grpc.health.v1.Health/Check call, for container HEALTHCHECKs and scripts.
// The request and the answer are two tiny messages, so they are encoded by hand on a generic stub:
// Debian ships no generated code for health.proto, and a probe should not need the project's
// protos to ask any gRPC server whether it is serving.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "router/tools/flags.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage: evr-health ADDR [--service NAME] [--timeout-ms MS] [--quiet]

Asks ADDR (host:port, or any gRPC target such as dns:///router:50051) for grpc.health.v1
Check(service = NAME; default "", the whole server) and prints the status.
Exit 0: SERVING. 1: any other status, unknown service, unreachable or timed out. 2: bad command line.
)";

// grpc.health.v1.HealthCheckResponse.ServingStatus.
constexpr uint64_t kServing = 1;
constexpr const char* kStatusNames[] = {"UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN"};

struct Options {
  std::string target;
  std::string service;
  int timeout_ms = 2000;
  bool quiet = false;
};

// HealthCheckRequest{service = 1}: tag 0x0a, varint length, bytes.
std::string EncodeRequest(const std::string& service) {
  std::string out;
  if (service.empty()) return out;  // proto3 leaves a default string out
  out.push_back('\x0a');
  for (uint64_t n = service.size();; n >>= 7) {
    const auto low = static_cast<unsigned char>(n & 0x7f);
    if (n < 0x80) {
      out.push_back(static_cast<char>(low));
      break;
    }
    out.push_back(static_cast<char>(low | 0x80));
  }
  return out + service;
}

bool ReadVarint(const std::string& in, size_t* pos, uint64_t* value) {
  *value = 0;
  for (int shift = 0; shift < 64 && *pos < in.size(); shift += 7) {
    const auto byte = static_cast<unsigned char>(in[(*pos)++]);
    *value |= static_cast<uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0) return true;
  }
  return false;
}

// HealthCheckResponse{status = 1 (enum)}; other fields are skipped, as a proto parser would.
// An empty message is status UNKNOWN (0). Returns nullopt for bytes that are not a message.
std::optional<uint64_t> DecodeStatus(const std::string& in) {
  uint64_t status = 0;
  for (size_t pos = 0; pos < in.size();) {
    uint64_t key = 0, value = 0;
    if (!ReadVarint(in, &pos, &key)) return std::nullopt;
    switch (key & 7) {
      case 0:
        if (!ReadVarint(in, &pos, &value)) return std::nullopt;
        if (key >> 3 == 1) status = value;
        break;
      case 1:
        pos += 8;
        break;
      case 5:
        pos += 4;
        break;
      case 2:
        if (!ReadVarint(in, &pos, &value) || value > in.size() - pos) return std::nullopt;
        pos += value;
        break;
      default:
        return std::nullopt;
    }
    if (pos > in.size()) return std::nullopt;
  }
  return status;
}

void AddFlags(Flags& flags, Options* o) {
  flags.Positional(
      "ADDR", "host:port or any gRPC target",
      [o](const std::string& v) {
        if (!o->target.empty()) {
          return absl::InvalidArgumentError(absl::StrCat("one address only, got '", o->target, "' and '", v, "'"));
        }
        o->target = v;
        return absl::OkStatus();
      },
      /*repeated=*/true);
  flags.String("--service", "NAME", &o->service, "the service to ask about (default \"\", the whole server)");
  flags.Value("--timeout-ms", "MS", "deadline (default 2000)", [o](const std::string& v) {
    if (!IntIn(&o->timeout_ms, 1, 3'600'000)(v).ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("must be a whole number of milliseconds in [1, 3600000], not '", v, "'"));
    }
    return absl::OkStatus();
  });
  flags.Switch("--quiet", &o->quiet, true, "do not print the status, only exit with it");
}

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("evr-health"));
  Options options;
  Flags flags("evr-health", kUsage);
  AddFlags(flags, &options);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (options.target.empty()) return flags.UsageError("ADDR is required");

  auto channel = grpc::CreateChannel(options.target, grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(options.timeout_ms));
  grpc::CompletionQueue cq;
  grpc::Slice slice(EncodeRequest(options.service));
  grpc::ByteBuffer request(&slice, 1), response;
  auto call = stub.PrepareUnaryCall(&ctx, "/grpc.health.v1.Health/Check", request, &cq);
  call->StartCall();
  grpc::Status status;
  call->Finish(&response, &status, nullptr);
  void* tag = nullptr;
  bool ok = false;
  (void)cq.Next(&tag, &ok);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }

  const std::string what = options.service.empty() ? options.target : options.target + " " + options.service;
  if (!status.ok()) {
    // The default health service answers NOT_FOUND for a service it was never told about.
    const bool unknown = status.error_code() == grpc::StatusCode::NOT_FOUND;
    if (!options.quiet) std::printf("%s\n", unknown ? "SERVICE_UNKNOWN" : "UNREACHABLE");
    spdlog::error("{}: {} ({})", what, status.error_message(), static_cast<int>(status.error_code()));
    return 1;
  }
  std::vector<grpc::Slice> slices;
  std::string bytes;
  if (response.Dump(&slices).ok()) {
    for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  const std::optional<uint64_t> serving = DecodeStatus(bytes);
  if (!serving) {
    spdlog::error("{}: the answer is not a HealthCheckResponse", what);
    return 1;
  }
  if (!options.quiet) std::printf("%s\n", *serving < 4 ? kStatusNames[*serving] : "UNKNOWN");
  return *serving == kServing ? 0 : 1;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
