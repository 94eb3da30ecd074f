// Neighbour search (method.md §1: all j with |r_ij| < h, self included),
// three ways on the same particle sets (support/problems.hpp, h/dx = 2):
//
//   Neighbors2D/CellList/N    sphv::find_neighbors (uniform grid, cell = h)
//   Neighbors2D/CellListRefill/N  the same search into one NeighborList kept
//                             from call to call (a time step's rebuild)
//   Neighbors2D/KdTree/N      nanoflann k-d tree radius search, same CSR output
//   Neighbors2D/BruteForce/N  sphv::find_neighbors_brute_force, O(N^2), small N
//   Neighbors3D/...           the same in 3D
//
// Every peer's list is compared entry by entry with the cell list's before
// it is timed: a mismatch aborts that benchmark with an error, so a peer can
// never be "faster" by solving a different problem.
//
// Counters: particles/s, pairs/s, pairs_per_particle, nl_bytes
// (NeighborList::bytes(), the CSR kept afterwards) and peak_heap_bytes (the
// most extra heap the search needed at any moment, result included).
//
// Run: build/<dir>/benchmarks/bench_neighbors --benchmark_filter=Neighbors2D
#include <functional>
#include <string>

#include "support/bench_main.hpp"
#include "support/heap_meter.hpp"
#include "support/kdtree_neighbors.hpp"
#include "support/problems.hpp"

namespace sphv::bench {
namespace {

/// A search writes into its NeighborList argument; a fresh one each call
/// unless `refill`.
template <int D>
using Search = std::function<void(const ParticleSet<D>&, double, NeighborList&)>;

template <int D>
void run_search(benchmark::State& state, const Search<D>& search, bool is_reference, bool refill) {
  const auto n = state.range(0);
  const Problem<D>& p = problem<D>(n);
  NeighborList nl;
  const double peak = peak_extra_heap_bytes([&] { search(p.ps, p.h, nl); });
  if (!is_reference && (nl.offsets != p.nl.offsets || nl.indices != p.nl.indices)) {
    fail(state, "neighbour list differs from the cell list's");
    return;
  }
  NeighborList kept;
  for (auto _ : state) {
    if (refill) {
      search(p.ps, p.h, kept);
      benchmark::DoNotOptimize(kept.indices.data());
    } else {
      NeighborList r;
      search(p.ps, p.h, r);
      benchmark::DoNotOptimize(r.indices.data());
    }
    benchmark::ClobberMemory();
  }
  const auto pairs = static_cast<double>(nl.pairs());
  state.SetComplexityN(n);
  state.counters["particles/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs_per_particle"] = pairs / static_cast<double>(n);
  state.counters["nl_bytes"] = static_cast<double>(nl.bytes());
  state.counters["peak_heap_bytes"] = peak;
}

template <int D>
void register_dimension(const Config& cfg, const std::vector<std::int64_t>& sizes,
                        const std::vector<std::int64_t>& brute_sizes, std::int64_t smoke) {
  const std::string stage = "Neighbors" + std::to_string(D) + "D/";
  struct Variant {
    const char* name;
    Search<D> search;
    bool reference;
    bool refill;
    const std::vector<std::int64_t>* sizes;
  };
  const Search<D> cell_list = [](const ParticleSet<D>& ps, double h, NeighborList& out) {
    find_neighbors(ps, h, out);
  };
  const Variant variants[] = {
      {"CellList", cell_list, true, false, &sizes},
      {"CellListRefill", cell_list, false, true, &sizes},
      {"KdTree",
       [](const ParticleSet<D>& ps, double h, NeighborList& out) { out = find_neighbors_kdtree(ps, h); },
       false, false, &sizes},
      {"BruteForce",
       [](const ParticleSet<D>& ps, double h, NeighborList& out) {
         out = find_neighbors_brute_force(ps, h);
       },
       false, false, &brute_sizes},
  };
  for (const auto& v : variants) {
    auto* b = benchmark::RegisterBenchmark(
        family_name(cfg, stage + v.name).c_str(),
        [search = v.search, ref = v.reference, refill = v.refill](benchmark::State& s) {
          run_search<D>(s, search, ref, refill);
        });
    configure(b, cfg, *v.sizes, {smoke});
  }
}

}  // namespace

void register_benchmarks(const Config& cfg) {
  // Sizes are whole powers (lattice sides 32, 100, 316, 1000 and 10, 22, 47,
  // 63); brute force stops where one search takes about a second.
  register_dimension<2>(cfg, {1024, 10000, 99856, 1000000}, {1024, 10000}, 256);
  register_dimension<3>(cfg, {1000, 10648, 103823, 250047}, {1000, 10648}, 512);
}

}  // namespace sphv::bench
