#include "csdb/sqlite_store.h"

#include <chrono>
#include <cstring>
#include <type_traits>
#include <utility>

#include <sqlite3.h>

#include "absl/strings/str_cat.h"

namespace evr::csdb {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS scenario(
  name TEXT PRIMARY KEY, weekday_statistics INTEGER NOT NULL, learn_statistics INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS stop(
  scenario TEXT NOT NULL, vehicle TEXT NOT NULL, trip TEXT NOT NULL, idx INTEGER NOT NULL,
  station INTEGER NOT NULL, arrival_ms INTEGER NOT NULL, duration_ms INTEGER NOT NULL, ord INTEGER NOT NULL,
  connectors INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY(scenario, vehicle, trip, idx)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS station_state(
  scenario TEXT NOT NULL, station INTEGER NOT NULL, busy_until BLOB NOT NULL, learned BLOB NOT NULL,
  published BLOB NOT NULL, last_observed_ms INTEGER NOT NULL,
  PRIMARY KEY(scenario, station)) WITHOUT ROWID;
)sql";

absl::Status SqlError(sqlite3* db, absl::string_view what) {
  return absl::InternalError(absl::StrCat("SQLite ", what, ": ", sqlite3_errmsg(db)));
}

absl::Status Exec(sqlite3* db, const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    absl::Status s = absl::InternalError(absl::StrCat("SQLite '", sql, "': ", error ? error : "?"));
    sqlite3_free(error);
    return s;
  }
  return absl::OkStatus();
}

// A store written before stops had connectors (issue #18 "Plugs") gets the column, "any" for the
// stops it holds, which is what they meant.
absl::Status AddStopConnectors(sqlite3* db) {
  sqlite3_stmt* probe = nullptr;
  const bool has = sqlite3_prepare_v2(db, "SELECT connectors FROM stop LIMIT 0", -1, &probe, nullptr) == SQLITE_OK;
  sqlite3_finalize(probe);
  if (has) return absl::OkStatus();
  return Exec(db, "ALTER TABLE stop ADD COLUMN connectors INTEGER NOT NULL DEFAULT 0");
}

// A prepared statement, reset after each use.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  bool ok() const { return stmt_ != nullptr; }
  Statement& Bind(int i, absl::string_view text) {
    sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Statement& BindBlob(int i, const void* data, size_t bytes) {
    sqlite3_bind_blob(stmt_, i, data, static_cast<int>(bytes), SQLITE_TRANSIENT);
    return *this;
  }
  absl::Status Run() {
    const int rc = sqlite3_step(stmt_);
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    return rc == SQLITE_DONE ? absl::OkStatus() : SqlError(db_, "write");
  }
  bool Step() { return sqlite3_step(stmt_) == SQLITE_ROW; }
  int64_t Int(int col) { return sqlite3_column_int64(stmt_, col); }
  std::string Text(int col) {
    const unsigned char* t = sqlite3_column_text(stmt_, col);
    return t ? std::string(reinterpret_cast<const char*>(t), static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
             : std::string();
  }
  template <typename T>
  void Blob(int col, T* out, size_t count) {
    const size_t bytes = static_cast<size_t>(sqlite3_column_bytes(stmt_, col));
    const void* data = sqlite3_column_blob(stmt_, col);
    if (data != nullptr) std::memcpy(out, data, std::min(bytes, count * sizeof(T)));
  }
  size_t BlobBytes(int col) { return static_cast<size_t>(sqlite3_column_bytes(stmt_, col)); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

absl::StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const std::string& path, SqliteOptions options) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr) !=
      SQLITE_OK) {
    absl::Status s = absl::FailedPreconditionError(
        absl::StrCat("cannot open store '", path, "': ", db ? sqlite3_errmsg(db) : "out of memory"));
    sqlite3_close(db);
    return s;
  }
  for (const char* sql :
       {"PRAGMA journal_mode=WAL", options.synchronous_full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL",
        kSchema}) {
    if (absl::Status s = Exec(db, sql); !s.ok()) {
      sqlite3_close(db);
      return absl::FailedPreconditionError(absl::StrCat("store '", path, "': ", s.message()));
    }
  }
  if (absl::Status s = AddStopConnectors(db); !s.ok()) {
    sqlite3_close(db);
    return absl::FailedPreconditionError(absl::StrCat("store '", path, "': ", s.message()));
  }
  return std::unique_ptr<SqliteStore>(new SqliteStore(db, std::move(options.on_commit)));
}

SqliteStore::SqliteStore(sqlite3* db, std::function<void(double, size_t)> on_commit)
    : db_(db), on_commit_(std::move(on_commit)), writer_([this] { WriterLoop(); }) {}

SqliteStore::~SqliteStore() {
  (void)Close();
  sqlite3_close(db_);
}

absl::StatusOr<Store::Contents> SqliteStore::Load() {
  std::lock_guard<std::mutex> lock(mu_);  // the writer holds mu_ only around the queue; reads are before writes
  Contents c;
  {
    Statement q(db_, "SELECT name, weekday_statistics, learn_statistics FROM scenario");
    if (!q.ok()) return SqlError(db_, "load scenarios");
    while (q.Step()) c.scenarios.push_back({q.Text(0), q.Int(1) != 0, q.Int(2) != 0});
  }
  {
    Statement q(db_,
                "SELECT scenario, vehicle, trip, idx, station, arrival_ms, duration_ms, ord, connectors FROM stop");
    if (!q.ok()) return SqlError(db_, "load stops");
    while (q.Step()) {
      c.stops.push_back({q.Text(0), q.Text(1), q.Text(2), static_cast<uint32_t>(q.Int(3)),
                         static_cast<uint32_t>(q.Int(4)), q.Int(5), q.Int(6), static_cast<uint64_t>(q.Int(7)),
                         static_cast<uint8_t>(q.Int(8))});
    }
  }
  {
    Statement q(db_, "SELECT scenario, station, busy_until, learned, published, last_observed_ms FROM station_state");
    if (!q.ok()) return SqlError(db_, "load stations");
    while (q.Step()) {
      StationRow r;
      r.scenario = q.Text(0);
      r.station = static_cast<uint32_t>(q.Int(1));
      r.busy_until.resize(q.BlobBytes(2) / sizeof(TimeMs));
      q.Blob(2, r.busy_until.data(), r.busy_until.size());
      q.Blob(3, r.learned.busy_ms.data(), 2 * kStatisticBuckets);  // busy_ms then observed_ms, adjacent
      q.Blob(4, r.published.busy_ms.data(), 2 * kStatisticBuckets);
      r.last_observed = q.Int(5);
      c.stations.push_back(std::move(r));
    }
  }
  return c;
}

uint64_t SqliteStore::Submit(std::vector<Mutation> batch) {
  std::lock_guard<std::mutex> lock(mu_);
  queue_.push_back(std::move(batch));
  ++submitted_;
  work_cv_.notify_one();
  return submitted_;
}

void SqliteStore::WhenDurable(uint64_t ticket, std::function<void(absl::Status)> done) {
  std::unique_lock<std::mutex> lock(mu_);
  if (!failure_.ok()) {
    absl::Status s = failure_;
    lock.unlock();
    done(s);
    return;
  }
  if (ticket <= durable_) {
    lock.unlock();
    done(absl::OkStatus());
    return;
  }
  waiters_.emplace(ticket, std::move(done));
}

absl::Status SqliteStore::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closing_ && !writer_.joinable()) return failure_;
    closing_ = true;
    work_cv_.notify_one();
  }
  if (writer_.joinable()) writer_.join();
  std::lock_guard<std::mutex> lock(mu_);
  return failure_;
}

uint64_t SqliteStore::transactions() const {
  std::lock_guard<std::mutex> lock(mu_);
  return transactions_;
}

void SqliteStore::WriterLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    work_cv_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) break;  // closing and drained
    std::vector<std::vector<Mutation>> batches(std::make_move_iterator(queue_.begin()),
                                               std::make_move_iterator(queue_.end()));
    queue_.clear();
    const uint64_t last = submitted_;
    absl::Status status = failure_.ok() ? absl::OkStatus() : failure_;
    lock.unlock();
    if (status.ok()) {
      const auto start = std::chrono::steady_clock::now();
      status = Write(batches);
      if (status.ok() && on_commit_) {
        on_commit_(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), batches.size());
      }
    }
    lock.lock();
    if (status.ok()) {
      durable_ = last;
      ++transactions_;
    } else {
      failure_ = status;
    }
    std::vector<std::function<void(absl::Status)>> ready;
    for (auto it = waiters_.begin(); it != waiters_.end() && (!failure_.ok() || it->first <= durable_);) {
      ready.push_back(std::move(it->second));
      it = waiters_.erase(it);
    }
    const absl::Status result = failure_;
    lock.unlock();
    for (auto& done : ready) done(result);
    lock.lock();
  }
}

absl::Status SqliteStore::Write(const std::vector<std::vector<Mutation>>& batches) {
  if (absl::Status s = Exec(db_, "BEGIN IMMEDIATE"); !s.ok()) return s;
  Statement put_scenario(db_, "INSERT OR REPLACE INTO scenario VALUES(?, ?, ?)");
  Statement drop_scenario(db_, "DELETE FROM scenario WHERE name = ?");
  Statement clear_stops(db_, "DELETE FROM stop WHERE scenario = ?");
  Statement clear_stations(db_, "DELETE FROM station_state WHERE scenario = ?");
  Statement clear_live(db_, "UPDATE station_state SET busy_until = x'', last_observed_ms = -1 WHERE scenario = ?");
  Statement put_stop(db_, "INSERT OR REPLACE INTO stop VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
  Statement delete_stop(db_, "DELETE FROM stop WHERE scenario = ? AND vehicle = ? AND trip = ? AND idx = ?");
  Statement put_station(db_, "INSERT OR REPLACE INTO station_state VALUES(?, ?, ?, ?, ?, ?)");
  absl::Status status;
  for (const auto& batch : batches) {
    for (const Mutation& m : batch) {
      if (!status.ok()) break;
      if (const auto* r = std::get_if<ScenarioRow>(&m)) {
        status = put_scenario.Bind(1, r->name)
                     .Bind(2, int64_t{r->weekday_statistics})
                     .Bind(3, int64_t{r->learn_statistics})
                     .Run();
      } else if (const auto* d = std::get_if<DropScenario>(&m)) {
        status = drop_scenario.Bind(1, d->name).Run();
        if (status.ok()) status = clear_stops.Bind(1, d->name).Run();
        if (status.ok()) status = clear_stations.Bind(1, d->name).Run();
      } else if (const auto* c = std::get_if<ClearScenario>(&m)) {
        status = clear_stops.Bind(1, c->name).Run();
        if (status.ok()) status = (c->keep_statistics ? clear_live : clear_stations).Bind(1, c->name).Run();
      } else if (const auto* s = std::get_if<StopRow>(&m)) {
        status = put_stop.Bind(1, s->scenario)
                     .Bind(2, s->vehicle)
                     .Bind(3, s->trip)
                     .Bind(4, int64_t{s->index})
                     .Bind(5, int64_t{s->station})
                     .Bind(6, s->arrival)
                     .Bind(7, s->duration)
                     .Bind(8, static_cast<int64_t>(s->order))
                     .Bind(9, int64_t{s->connectors})
                     .Run();
      } else if (const auto* x = std::get_if<DeleteStop>(&m)) {
        status = delete_stop.Bind(1, x->scenario).Bind(2, x->vehicle).Bind(3, x->trip).Bind(4, int64_t{x->index}).Run();
      } else if (const auto* st = std::get_if<StationRow>(&m)) {
        status = put_station.Bind(1, st->scenario)
                     .Bind(2, int64_t{st->station})
                     .BindBlob(3, st->busy_until.data(), st->busy_until.size() * sizeof(TimeMs))
                     .BindBlob(4, st->learned.busy_ms.data(), 2 * kStatisticBuckets * sizeof(double))
                     .BindBlob(5, st->published.busy_ms.data(), 2 * kStatisticBuckets * sizeof(double))
                     .Bind(6, st->last_observed)
                     .Run();
      }
    }
  }
  if (!status.ok()) {
    (void)Exec(db_, "ROLLBACK");
    return status;
  }
  return Exec(db_, "COMMIT");
}

}  // namespace evr::csdb
