#pragma once
// Where the time of a DEM run goes: seconds per phase of the step, accumulated by the
// integrator. perf is not available on every machine this runs on, and a per-phase account is
// what decides which lever (gravity refresh, tree walk, contact kernel, threads) is worth
// pulling. The clock is the CPU time of the calling thread (the master thread of the parallel
// loops, which also takes its share of the work and waits at their ends), not wall time: on a
// shared machine the process is descheduled or paused for long stretches, and wall-clock phase
// times then measure the neighbours' jobs. Each phase is timed around whole loops, never inside
// them: two clock reads per phase and step (~0.2 us each here) against a step of ~1 ms.
#include <cstdint>
#include <ctime>
#include <string>

namespace roche::dem {

struct StepProfile {
  // Thread CPU seconds per phase.
  double neighbours = 0;    ///< collision flags, Verlet-list rebuild check and rebuilds [s]
  double contacts = 0;      ///< contact law of every candidate pair [s]
  double gather = 0;        ///< per-particle sums of the pair forces [s]
  double gravity_build = 0; ///< octree construction and moments [s]
  double gravity_walk = 0;  ///< tree walk (or direct summation) [s]
  double integration = 0;   ///< kicks, Coriolis rotations, drift, removal, accelerations [s]
  std::uint64_t steps = 0;
  std::uint64_t gravity_evaluations = 0;
  std::uint64_t rebuilds = 0;

  double total() const {
    return neighbours + contacts + gather + gravity_build + gravity_walk + integration;
  }
  /// One line per phase: seconds, share of the total, microseconds per step.
  std::string table() const;
};

/// CPU time of the calling thread [s].
inline double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Adds the thread CPU seconds between construction and destruction to `slot`.
class PhaseTimer {
public:
  explicit PhaseTimer(double &slot)
      : slot_(slot)
      , start_(thread_cpu_seconds()) {}
  ~PhaseTimer() { slot_ += thread_cpu_seconds() - start_; }
  PhaseTimer(const PhaseTimer &) = delete;
  PhaseTimer &operator=(const PhaseTimer &) = delete;

private:
  double &slot_;
  double start_;
};

} // namespace roche::dem
