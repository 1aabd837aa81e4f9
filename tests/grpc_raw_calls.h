#ifndef EVROUTE_TESTS_GRPC_RAW_CALLS_H_
#define EVROUTE_TESTS_GRPC_RAW_CALLS_H_

// Calls by method name with hand-encoded bytes, for the services whose .proto we do not ship
// (grpc.health.v1, grpc.reflection.v1alpha): the tests need no generated code for them.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

namespace evr::testing {

// A unary call under a 10 s deadline; `response` gets the answer's bytes when the status is ok.
inline grpc::Status RawUnary(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                             const std::string& request, std::string* response) {
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::Slice slice(request);
  grpc::ByteBuffer req_buf(&slice, 1), resp_buf;
  auto call = generic.PrepareUnaryCall(&ctx, method, req_buf, &cq);
  call->StartCall();
  grpc::Status status;
  call->Finish(&resp_buf, &status, reinterpret_cast<void*>(1));
  void* tag = nullptr;
  bool ok = false;
  REQUIRE(cq.Next(&tag, &ok));
  std::vector<grpc::Slice> slices;
  if (status.ok()) {
    (void)resp_buf.Dump(&slices);
    for (const auto& s : slices) response->append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  return status;
}

// The services a server lists through reflection.
inline std::vector<std::string> ReflectionServices(const std::shared_ptr<grpc::Channel>& channel) {
  // ServerReflectionRequest{list_services = ""} (field 7) on the bidirectional stream; the
  // answer's field 6 lists the services.
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto call = generic.PrepareCall(&ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  const auto step = [&](intptr_t expected) {
    REQUIRE(cq.Next(&tag, &ok));
    REQUIRE(reinterpret_cast<intptr_t>(tag) == expected);
    return ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  REQUIRE(step(1));
  grpc::Slice slice(std::string("\x3a\x00", 2));
  grpc::ByteBuffer request(&slice, 1);
  call->Write(request, reinterpret_cast<void*>(2));
  REQUIRE(step(2));
  grpc::ByteBuffer answer;
  call->Read(&answer, reinterpret_cast<void*>(3));
  REQUIRE(step(3));
  call->WritesDone(reinterpret_cast<void*>(4));
  REQUIRE(step(4));
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  step(5);
  CHECK(status.ok());
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  std::vector<grpc::Slice> slices;
  REQUIRE(answer.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  google::protobuf::UnknownFieldSet top;
  REQUIRE(top.ParseFromString(bytes));
  std::vector<std::string> services;
  for (int i = 0; i < top.field_count(); ++i) {
    if (top.field(i).number() != 6) continue;
    google::protobuf::UnknownFieldSet list;
    REQUIRE(list.ParseFromString(top.field(i).length_delimited()));
    for (int j = 0; j < list.field_count(); ++j) {
      google::protobuf::UnknownFieldSet entry;
      REQUIRE(entry.ParseFromString(list.field(j).length_delimited()));
      services.push_back(entry.field(0).length_delimited());
    }
  }
  return services;
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_GRPC_RAW_CALLS_H_
