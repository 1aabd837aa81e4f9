#ifndef EVROUTE_ROUTER_IMPORT_IMPORT_ISSUES_H_
#define EVROUTE_ROUTER_IMPORT_IMPORT_ISSUES_H_

#include <cstdint>
#include <string>
#include <vector>

namespace evr {

// Problems in input data that do not stop an import (a bad row, an unparsable maxspeed). The
// core keeps the count and the first few messages; the main decides how to log them.
class ImportIssues {
 public:
  static constexpr size_t kKeptMessages = 10;

  void Add(std::string message) {
    ++count_;
    if (messages_.size() < kKeptMessages) messages_.push_back(std::move(message));
  }
  int64_t count() const { return count_; }
  const std::vector<std::string>& first_messages() const { return messages_; }

 private:
  int64_t count_ = 0;
  std::vector<std::string> messages_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_IMPORT_ISSUES_H_
