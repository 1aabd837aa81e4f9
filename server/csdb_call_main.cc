// csdb-call: calls one method of the CSDB with a JSON request and prints the JSON answer (one
// line per message for the streaming Watch). A small stand-in for grpcurl, which Debian lacks.
#include <cstdio>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "proto/csdb.grpc.pb.h"
#include "router/tools/flags.h"
#include "router/tools/token_flags.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage: csdb-call [--target HOST:PORT] [--token-file FILE] [--timeout-s S] METHOD [JSON]
  METHOD is a method of evr.csdb.v1.Csdb (EstimateWaits, AnnounceStops, Watch, ...).
  JSON is the request (proto3 JSON, field names as in proto/csdb.proto); "-" reads it from stdin;
  default "{}". The answer goes to stdout as JSON; errors to stderr with the status code.
  Exit code: 0 OK, 1 the call failed, 2 bad command line.
)";

namespace pb = google::protobuf;

std::string ToJson(const pb::Message& m) {
  std::string out;
  pb::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  (void)pb::util::MessageToJsonString(m, &out, options);
  return out;
}

grpc::ByteBuffer Serialize(const pb::Message& m) {
  const std::string bytes = m.SerializeAsString();
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

bool Parse(const grpc::ByteBuffer& buffer, pb::Message* m) {
  std::vector<grpc::Slice> slices;
  if (!buffer.Dump(&slices).ok()) return false;
  std::string bytes;
  for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return m->ParseFromString(bytes);
}

int Fail(const grpc::Status& s) {
  std::fprintf(stderr, "error %d: %s\n", static_cast<int>(s.error_code()), s.error_message().c_str());
  return 1;
}

int Run(int argc, char** argv) {
  std::string target = "127.0.0.1:50052", method_name, json = "{}";
  TokenFlags token_flags;
  double timeout_s = 30;
  Flags flags("csdb-call", kUsage);
  flags.String("--target", "HOST:PORT", &target, "the CSDB (default 127.0.0.1:50052)");
  AddTokenFlags(flags, &token_flags, "for writes");
  flags.Value("--timeout-s", "S", "deadline of the call (default 30)", NumberIn(&timeout_s, 0, 1e6));
  auto keep = [](std::string* out) {
    return [out](const std::string& v) {
      *out = v;
      return absl::OkStatus();
    };
  };
  flags.Positional("METHOD", "a method of evr.csdb.v1.Csdb", keep(&method_name));
  flags.Positional("JSON", "the request; \"-\" reads stdin (default {})", keep(&json));
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  absl::StatusOr<std::string> token = ResolveToken(token_flags, "csdb-call");
  if (!token.ok()) return flags.UsageError(token.status().message());
  if (json == "-") json.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  // Referencing a generated type links proto/csdb.pb.cc and so registers its descriptors.
  const pb::ServiceDescriptor* service = csdb::v1::PingRequest::descriptor()->file()->FindServiceByName("Csdb");
  const pb::MethodDescriptor* method = service ? service->FindMethodByName(method_name) : nullptr;
  if (method == nullptr || method->client_streaming()) {
    return flags.UsageError(absl::StrCat("unknown method '", method_name, "'"));
  }
  pb::MessageFactory* factory = pb::MessageFactory::generated_factory();
  std::unique_ptr<pb::Message> request(factory->GetPrototype(method->input_type())->New());
  if (auto s = pb::util::JsonStringToMessage(json, request.get()); !s.ok()) {
    std::fprintf(stderr, "request is not a valid %s: %s\n", method->input_type()->full_name().c_str(),
                 std::string(s.message()).c_str());
    return 2;
  }

  auto channel = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  if (!token->empty()) ctx.AddMetadata("authorization", "Bearer " + *token);
  const std::string path = "/" + service->full_name() + "/" + method->name();
  grpc::CompletionQueue cq;
  void* tag = nullptr;
  bool ok = false;
  std::unique_ptr<pb::Message> response(factory->GetPrototype(method->output_type())->New());
  grpc::Status status;
  if (!method->server_streaming()) {
    auto call = stub.PrepareUnaryCall(&ctx, path, Serialize(*request), &cq);
    call->StartCall();
    grpc::ByteBuffer answer;
    call->Finish(&answer, &status, &ctx);
    cq.Next(&tag, &ok);
    if (!status.ok()) return Fail(status);
    if (!Parse(answer, response.get())) return Fail(grpc::Status(grpc::StatusCode::INTERNAL, "unparsable answer"));
    std::printf("%s\n", ToJson(*response).c_str());
    return 0;
  }
  auto call = stub.PrepareCall(&ctx, path, &cq);
  call->StartCall(&ctx);
  cq.Next(&tag, &ok);
  call->Write(Serialize(*request), &ctx);
  cq.Next(&tag, &ok);
  call->WritesDone(&ctx);
  cq.Next(&tag, &ok);
  while (true) {
    grpc::ByteBuffer answer;
    call->Read(&answer, &ctx);
    if (!cq.Next(&tag, &ok) || !ok) break;
    if (Parse(answer, response.get())) std::printf("%s\n", ToJson(*response).c_str());
    std::fflush(stdout);
  }
  call->Finish(&status, &ctx);
  cq.Next(&tag, &ok);
  return status.ok() ? 0 : Fail(status);
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
