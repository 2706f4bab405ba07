// A fixed-size parallel map for sweeps: results land at the index of their input, so the
// output does not depend on scheduling (each task must be a pure function of its input).
// Not real-time.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace isa::sim {

// Worker count for sweeps: $ISA_SIM_WORKERS if set (>= 1), else 2 (the machines have two
// cores; the study is specified for both), capped at the hardware concurrency if known.
int default_worker_count();

// Calls fn(inputs[i]) for every i on `workers` threads and returns the results in input
// order. The first exception thrown by a task is rethrown after all workers have stopped.
template <typename In, typename Fn>
auto parallel_map(const std::vector<In>& inputs, Fn fn, int workers = default_worker_count())
    -> std::vector<decltype(fn(inputs.front()))> {
  using Out = decltype(fn(inputs.front()));
  std::vector<Out> results(inputs.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t i = next++; i < inputs.size(); i = next++) {
      try {
        results[i] = fn(inputs[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = inputs.size();
      }
    }
  };
  const auto count = static_cast<std::size_t>(std::max(1, workers));
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < std::min(count, inputs.size()); ++w) threads.emplace_back(work);
  work();
  for (auto& thread : threads) thread.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace isa::sim
