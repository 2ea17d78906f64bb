#pragma once
// The processes a sweep runs in: MPI ranks when the `trackdyn` executable was built with MPI
// (TRACKDYN_WITH_MPI: apps/mpi/ registers itself) and started by a launcher (mpirun), otherwise this
// process alone. MPI is initialised only when a launcher is detected (its environment variables), so a
// plain `trackdyn sweep`, and the Python module, never touch MPI.
#include <memory>
#include <string>
#include <vector>

namespace trackdyn::cli {

// A counter shared by every process of a group (on rank 0): fetch_add(n) adds n and returns the value
// before, atomically across processes, without rank 0 taking part (MPI one-sided).
class SharedCounter {
 public:
  virtual ~SharedCounter() = default;
  virtual long long fetch_add(long long n) {
    const long long v = value_;
    value_ += n;
    return v;
  }

 private:
  long long value_ = 0;
};

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  bool root() const { return rank() == 0; }
  // True on every rank when `ok` is true on every rank (a collective: all ranks must call it).
  virtual bool all_ok(bool ok) const { return ok; }
  // Rank 0 receives every rank's bytes, in rank order; the other ranks receive nothing.
  virtual std::vector<std::string> gather(const std::string& bytes) const { return {bytes}; }
  // A new counter starting at 0 (a collective, like its destruction: every rank creates one and
  // destroys it, in the same order relative to the other collectives).
  virtual std::unique_ptr<SharedCounter> shared_counter() const { return std::make_unique<SharedCounter>(); }
};

// The group of this run. UsageError when a launcher started several processes but this executable has
// no MPI (each would run the whole study).
std::unique_ptr<ProcessGroup> make_process_group();

// How the MPI build makes its group (called once, at static initialisation, by apps/mpi/).
using ProcessGroupFactory = std::unique_ptr<ProcessGroup> (*)();
bool register_process_group(ProcessGroupFactory factory);
// Whether an MPI group is registered (this executable was built with MPI).
bool built_with_mpi();

}  // namespace trackdyn::cli
