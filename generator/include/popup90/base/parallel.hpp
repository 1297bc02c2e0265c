// Independent work on the machine's cores: f(0) ... f(n - 1), each once, in any order, the calling
// thread among the workers. Only for work that shares nothing mutable (the layout search's voxel
// models: no CGAL, no caches); the first exception is rethrown once all have stopped. `on_done`
// runs on the calling thread only, with how many are done (progress).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace popup90 {

template <class F, class Done>
void parallel_for(size_t n, F&& f, Done&& on_done) {
  std::atomic<size_t> next{0}, done{0};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&](bool caller) {
    for (size_t i; (i = next++) < n;) {
      try {
        f(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = n;
      }
      ++done;
      if (caller) on_done(done.load());
    }
  };
  const size_t workers = std::min<size_t>(n, std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace popup90
