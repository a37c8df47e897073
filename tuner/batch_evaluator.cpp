#include "tuner/batch_evaluator.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace kurmet::tuner {

int ResolveWorkers(int workers) {
  if (workers > 0) return workers;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void ParallelFor(int count, int workers, const std::function<void(int index)>& evaluate) {
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (int i = next++; i < count && !failed; i = next++) {
      try {
        evaluate(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min(std::max(1, workers), std::max(1, count));
  for (int t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace kurmet::tuner
