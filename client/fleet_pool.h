#ifndef EVROUTE_CLIENT_FLEET_POOL_H_
#define EVROUTE_CLIENT_FLEET_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace evr::fleet {

// A fixed set of worker threads that runs batches of tasks: Run() returns when every task of the
// batch has finished. The fleet's bounded concurrency: at most `threads` calls are in flight.
class TaskPool {
 public:
  explicit TaskPool(int threads);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void Run(std::vector<std::function<void()>> tasks);
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void Work();

  std::mutex mu_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<std::function<void()>> queue_;
  size_t running_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_POOL_H_
