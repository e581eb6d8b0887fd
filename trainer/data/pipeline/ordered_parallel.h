// Parallel work with ordered, deterministic output: the objects of a dataset are
// converted on all cores, but written in input order whatever the scheduling.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace ptn::data {

// What produce(i) gave: a value, or the one-line message of the exception it threw.
template <class T>
struct Produced {
  std::optional<T> value;
  std::string error;
};

// Runs produce(i) for i in [0, n) on `threads` workers and calls consume(i, Produced<T>&)
// on the calling thread for i = 0, 1, ... in order. At most `window` results wait to be
// consumed, which bounds memory. An exception from consume stops the workers and is
// rethrown after they have joined.
template <class T, class Produce, class Consume>
void ordered_parallel(std::size_t n, unsigned threads, std::size_t window, Produce produce, Consume consume) {
  threads = std::max(1u, threads);
  window = std::max<std::size_t>(window, threads);
  std::mutex mutex;
  std::condition_variable ready, room;
  std::map<std::size_t, Produced<T>> done;
  std::size_t next_task = 0, next_out = 0;
  bool stop = false;

  auto work = [&] {
    for (;;) {
      std::size_t i;
      {
        std::unique_lock lock(mutex);
        room.wait(lock, [&] { return stop || next_task >= n || next_task < next_out + window; });
        if (stop || next_task >= n) return;
        i = next_task++;
      }
      Produced<T> r;
      try {
        r.value.emplace(produce(i));
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      std::lock_guard lock(mutex);
      done.emplace(i, std::move(r));
      ready.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)); ++t) pool.emplace_back(work);

  std::exception_ptr failure;
  try {
    while (next_out < n) {
      Produced<T> r;
      {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return done.count(next_out) != 0; });
        auto it = done.find(next_out);
        r = std::move(it->second);
        done.erase(it);
      }
      consume(next_out, r);
      {
        std::lock_guard lock(mutex);
        ++next_out;
      }
      room.notify_all();
    }
  } catch (...) {
    failure = std::current_exception();
  }
  {
    std::lock_guard lock(mutex);
    stop = true;
  }
  room.notify_all();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace ptn::data
