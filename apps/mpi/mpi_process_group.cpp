// The MPI process group of `trackdyn sweep` (only in the executable built with TRACKDYN_WITH_MPI): ranks
// of MPI_COMM_WORLD, results gathered on rank 0. Registers itself at static initialisation.
#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

#include "process_group.hpp"

namespace trackdyn::cli {

namespace {
// The counter in a one-sided window on rank 0 (MPI_Fetch_and_op under a passive-target epoch opened
// once): on one machine OpenMPI's shared-memory window makes it an atomic add in shared memory.
class MpiCounter final : public SharedCounter {
 public:
  MpiCounter() {
    long long* base = nullptr;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(long long)) : 0;
    if (MPI_Win_allocate(bytes, sizeof(long long), MPI_INFO_NULL, MPI_COMM_WORLD, &base, &win_) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Win_allocate failed");
    if (rank == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
      *base = 0;
      MPI_Win_unlock(0, win_);
    }
    MPI_Barrier(MPI_COMM_WORLD);  // set before anyone adds
    MPI_Win_lock_all(0, win_);
  }
  ~MpiCounter() override {
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
  }
  MpiCounter(const MpiCounter&) = delete;
  MpiCounter& operator=(const MpiCounter&) = delete;
  long long fetch_add(long long n) override {
    long long before = 0;
    MPI_Fetch_and_op(&n, &before, MPI_LONG_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return before;
  }

 private:
  MPI_Win win_ = MPI_WIN_NULL;
};

class MpiProcessGroup final : public ProcessGroup {
 public:
  MpiProcessGroup() {
    int already = 0;
    MPI_Initialized(&already);
    if (!already) {
#if defined(OPEN_MPI) && OPEN_MPI
      // A sweep exchanges data once (the gather at the end): OpenMPI's ob1 point-to-point layer serves
      // that on any machine and starts in about half the time it takes to probe for UCX (0.2 s less per
      // run here). A choice of the user's (OMPI_MCA_pml set) is kept.
      setenv("OMPI_MCA_pml", "ob1", 0);
#endif
      if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
      initialised_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiProcessGroup() override {
    if (initialised_) MPI_Finalize();
  }
  MpiProcessGroup(const MpiProcessGroup&) = delete;
  MpiProcessGroup& operator=(const MpiProcessGroup&) = delete;

  int rank() const override { return rank_; }
  std::unique_ptr<SharedCounter> shared_counter() const override { return std::make_unique<MpiCounter>(); }
  int size() const override { return size_; }

  bool all_ok(bool ok) const override {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return all != 0;
  }

  std::vector<std::string> gather(const std::string& bytes) const override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI gather: more than 2 GB from one rank");
    int mine = static_cast<int>(bytes.size());
    const auto n = static_cast<std::size_t>(size_);
    std::vector<int> sizes(n), offsets(n);
    MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (root()) {
      long long total = 0;
      for (std::size_t r = 0; r < n; ++r) {
        if (total > INT_MAX) throw std::runtime_error("MPI gather: more than 2 GB of results");
        offsets[r] = static_cast<int>(total);
        total += sizes[r];
      }
      if (total > INT_MAX) throw std::runtime_error("MPI gather: more than 2 GB of results");
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(bytes.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (root())
      for (std::size_t r = 0; r < n; ++r)
        out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
    return out;
  }

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

[[maybe_unused]] const bool registered = register_process_group([]() -> std::unique_ptr<ProcessGroup> { return std::make_unique<MpiProcessGroup>(); });
}  // namespace

}  // namespace trackdyn::cli
