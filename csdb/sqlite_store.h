#ifndef EVROUTE_CSDB_SQLITE_STORE_H_
#define EVROUTE_CSDB_SQLITE_STORE_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "csdb/store.h"

struct sqlite3;

namespace evr::csdb {

struct SqliteOptions {
  // FULL: a commit is on disk (survives power loss). NORMAL: in the OS after commit (survives
  // kill -9 of the server, not a power cut), faster.
  bool synchronous_full = true;
  // When set, hears the wall time of every committed transaction (BEGIN to COMMIT, in seconds)
  // and the batches it held, on the writer thread; it must be quick and thread-safe. The servers
  // feed their commit latency histogram from it (the core knows no metrics library).
  std::function<void(double seconds, size_t batches)> on_commit;
};

// The embedded default store: SQLite in WAL mode. One writer thread takes every batch queued
// since its last commit and writes them in one transaction (group commit), so many concurrent
// writers share one fsync.
class SqliteStore final : public Store {
 public:
  static absl::StatusOr<std::unique_ptr<SqliteStore>> Open(const std::string& path, SqliteOptions options = {});
  ~SqliteStore() override;

  absl::StatusOr<Contents> Load() override;
  uint64_t Submit(std::vector<Mutation> batch) override;
  void WhenDurable(uint64_t ticket, std::function<void(absl::Status)> done) override;
  absl::Status Close() override;

  uint64_t transactions() const;  // commits so far (to see group commit at work)

 private:
  SqliteStore(sqlite3* db, std::function<void(double, size_t)> on_commit);
  void WriterLoop();
  absl::Status Write(const std::vector<std::vector<Mutation>>& batches);

  sqlite3* db_;
  std::function<void(double, size_t)> on_commit_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;
  std::deque<std::vector<Mutation>> queue_;
  uint64_t submitted_ = 0;  // tickets handed out
  uint64_t durable_ = 0;    // tickets committed
  uint64_t transactions_ = 0;
  absl::Status failure_;  // sticky: after a failed commit nothing more is durable
  bool closing_ = false;
  std::multimap<uint64_t, std::function<void(absl::Status)>> waiters_;
  std::thread writer_;
};

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_SQLITE_STORE_H_
