// The hand-over queues (handover.hpp) under ThreadSanitizer: DDS-thread producers and a worker
// thread running at once, as the services use them. Built with -fsanitize=thread (CMakeLists),
// so a data race fails the test; each test also checks what the queue promises: nothing torn,
// nothing lost that is not counted.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/mesh/handover.hpp"

namespace orcamesh::mesh {
namespace {

using namespace std::chrono_literals;

// A frame: every element holds the frame's number, so a torn hand-over shows.
std::vector<int> frame(int id) { return std::vector<int>(512, id); }
bool whole(const std::vector<int>& f) {
  for (int v : f)
    if (v != f.front()) return false;
  return !f.empty();
}

// GIVEN two producers exchanging frames into one slot and a worker taking them and giving each
// buffer back WHEN 20,000 frames are handed over THEN every taken frame is whole, each
// producer's frames arrive in order, and taken + overwritten = put.
TEST(HandoverTsan, LatestExchangeAndGiveBackUnderTwoProducersAndAWorker) {
  Latest<std::vector<int>> slot;
  constexpr int kPerProducer = 10000;
  std::atomic<int> producers_done{0};
  std::size_t taken = 0;
  bool torn = false, out_of_order = false;
  std::thread worker([&] {
    int last[2] = {-1, -1};
    for (;;) {
      std::optional<std::vector<int>> f = slot.wait_take(5ms);
      if (!f) {
        if (producers_done.load() == 2) {
          if (auto rest = slot.try_take()) f = std::move(rest);
          else break;
        } else {
          continue;
        }
      }
      ++taken;
      torn = torn || !whole(*f);
      const int who = f->front() % 2, n = f->front() / 2;
      out_of_order = out_of_order || n <= last[who];
      last[who] = n;
      slot.give_back(std::move(*f));
    }
  });
  std::vector<std::thread> producers;
  for (int p = 0; p < 2; ++p) {
    producers.emplace_back([&, p] {
      std::vector<int> buffer;
      for (int i = 0; i < kPerProducer; ++i) {
        std::vector<int> next = frame(2 * i + p);
        buffer.swap(next);  // what the reader deserialized
        slot.exchange(buffer);
      }
      producers_done.fetch_add(1);
    });
  }
  for (auto& t : producers) t.join();
  worker.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(out_of_order);
  EXPECT_EQ(taken + slot.overwritten(), static_cast<std::size_t>(2 * kPerProducer));
}

// GIVEN a bounded queue fed by two producers WHEN a worker drains it THEN taken + dropped = put.
TEST(HandoverTsan, BoundedQueueCountsEveryElementTakenOrDropped) {
  BoundedQueue<int> q(64);
  constexpr int kPerProducer = 20000;
  std::atomic<int> producers_done{0};
  std::size_t taken = 0;
  std::thread worker([&] {
    for (;;) {
      if (q.wait_take(2ms)) {
        ++taken;
      } else if (producers_done.load() == 2) {
        while (q.wait_take(0ms)) ++taken;
        break;
      }
    }
  });
  std::vector<std::thread> producers;
  for (int p = 0; p < 2; ++p) {
    producers.emplace_back([&] {
      for (int i = 0; i < kPerProducer; ++i) q.put(i);
      producers_done.fetch_add(1);
    });
  }
  for (auto& t : producers) t.join();
  worker.join();
  EXPECT_EQ(taken + q.dropped(), static_cast<std::size_t>(2 * kPerProducer));
}

// GIVEN one producer per slot WHEN a worker takes all unread values at once THEN each slot's
// values come in order and taken + overwritten = put, per slot.
TEST(HandoverTsan, LatestPerSlotKeepsEachSlotsOrderAndCount) {
  constexpr std::size_t kSlots = 3;
  constexpr int kPerSlot = 10000;
  LatestPerSlot<int> slots(kSlots);
  std::atomic<int> producers_done{0};
  std::vector<std::size_t> taken(kSlots, 0);
  bool out_of_order = false;
  std::thread worker([&] {
    std::vector<int> last(kSlots, -1);
    for (;;) {
      auto due = slots.wait_take_all(2ms);
      for (const auto& [k, v] : due) {
        ++taken[k];
        out_of_order = out_of_order || v <= last[k];
        last[k] = v;
      }
      if (due.empty() && producers_done.load() == static_cast<int>(kSlots)) {
        for (const auto& [k, v] : slots.wait_take_all(0ms)) {
          ++taken[k];
          out_of_order = out_of_order || v <= last[k];
          last[k] = v;
        }
        break;
      }
    }
  });
  std::vector<std::thread> producers;
  for (std::size_t k = 0; k < kSlots; ++k) {
    producers.emplace_back([&, k] {
      for (int i = 0; i < kPerSlot; ++i) slots.put(k, i);
      producers_done.fetch_add(1);
    });
  }
  for (auto& t : producers) t.join();
  worker.join();
  EXPECT_FALSE(out_of_order);
  for (std::size_t k = 0; k < kSlots; ++k) {
    EXPECT_EQ(taken[k] + slots.overwritten(k, k + 1), static_cast<std::size_t>(kPerSlot)) << "slot " << k;
  }
}

}  // namespace
}  // namespace orcamesh::mesh
