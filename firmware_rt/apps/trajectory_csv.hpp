#pragma once
// --trajectory-csv: the joint trajectory of a lockstep run, sampled every
// `every_ticks` ticks into storage reserved before the loop starts (the loop
// thread records between ticks, never allocating), written as CSV after it:
//   t_s,mode,q1_rad,...,qn_rad
// One row per sample; `mode` is the safety mode's name. stiffrt-analyze
// trajectory reads it back (core/apps/cmd_trajectory.cpp).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/events.hpp"

namespace stiffrt::firmware_rt::app {

class TrajectoryCsv {
 public:
  // Room for max_ticks / every_ticks + 2 samples of n joints.
  TrajectoryCsv(int n, std::uint64_t max_ticks, std::uint64_t every_ticks);

  // After tick number `tick` (1-based count of ticks run); keeps every
  // every_ticks-th. Full storage drops (and counts) further samples.
  void after_tick(std::uint64_t tick, double t_s, Mode mode, std::span<const double> q_rad) noexcept;

  std::uint64_t dropped() const noexcept { return dropped_; }
  std::size_t rows() const noexcept { return rows_; }

  // The CSV text (header and rows); cmd_run writes it with common::OutputFile.
  std::string csv() const;

 private:
  int n_;
  std::uint64_t every_;
  std::size_t capacity_;
  std::size_t rows_ = 0;
  std::uint64_t dropped_ = 0;
  std::vector<double> t_s_;
  std::vector<Mode> mode_;
  std::vector<double> q_;  // rows x n
};

}  // namespace stiffrt::firmware_rt::app
