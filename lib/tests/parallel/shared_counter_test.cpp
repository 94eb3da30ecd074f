// SharedCounter (parallel.hpp) on 1 and 2 MPI ranks: the ranks draw tickets
// as fast as they can, racing for the same counter, and every number from 0
// up is handed out exactly once, with none skipped (what `mpirun -n R sphv
// verify` relies on to run each geometry group exactly once).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <vector>

#include "sphv/parallel.hpp"

namespace sphv {
namespace {

TEST(SharedCounter, EveryTicketToExactlyOneRank) {
  constexpr long kTickets = 2000;
  const int ranks = parallel_size();
  std::vector<long> mine;
  {
    SharedCounter counter;
    for (long t = counter.next(); t < kTickets; t = counter.next()) mine.push_back(t);
    // Each rank's tickets rise: a later call never gets an earlier number.
    EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
  }
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> offsets(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<long> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(mine.data(), count, MPI_LONG, all.data(), counts.data(), offsets.data(), MPI_LONG,
                 MPI_COMM_WORLD);
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), static_cast<std::size_t>(kTickets));
  for (long t = 0; t < kTickets; ++t) ASSERT_EQ(all[static_cast<std::size_t>(t)], t);
  // A second counter starts again from 0 (collective construction).
  SharedCounter again;
  const long first = again.next();
  EXPECT_LT(first, ranks);
}

}  // namespace
}  // namespace sphv
