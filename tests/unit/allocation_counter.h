#pragma once
// Counts heap allocations for the no-allocation tests: allocation_counter.cpp replaces the
// global operator new (and malloc), which count while g_counting (g_counting_malloc) is
// set, on every thread. A binary that links it has them replaced everywhere.
#include <atomic>

extern std::atomic<long> g_allocations;
extern std::atomic<long> g_bytes;  // what operator new was asked for while counting
extern std::atomic<bool> g_counting;
// Eigen takes its heap from malloc, not operator new: counted apart, for the tests that
// ask (the IK's fixed-size Eigen types must really stay off the heap).
extern std::atomic<long> g_mallocs;
extern std::atomic<bool> g_counting_malloc;

//! Opens the counting window: operator new and malloc, counts (and g_bytes) from 0.
inline void startCounting() {
  g_allocations = 0;
  g_bytes = 0;
  g_mallocs = 0;
  g_counting = true;
  g_counting_malloc = true;
}

//! Closes the window opened by startCounting(); the counts stay for the test to read.
inline void stopCounting() {
  g_counting = false;
  g_counting_malloc = false;
}
