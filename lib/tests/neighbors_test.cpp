// Neighbour search (method.md §1: neighbours of i are all j with r < h, i
// included): the cell list against brute force on many kinds of sets, exact
// r = h pairs, row order, symmetry and thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"

namespace sphv {
namespace {

template <int D>
ParticleSet<D> from_points(const std::vector<Vec<D>>& pts) {
  ParticleSet<D> ps;
  for (const auto& p : pts) ps.add(p, 1.0);
  return ps;
}

template <int D>
ParticleSet<D> uniform_random(std::size_t n, double side, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Vec<D>> pts(n);
  for (auto& p : pts)
    for (int k = 0; k < D; ++k) p[k] = u(rng);
  return from_points(pts);
}

// Dense Gaussian blobs plus far outliers: cells range from crowded to empty,
// and the outliers stretch the grid so that it is stored sparsely.
template <int D>
ParticleSet<D> clustered(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.02);
  std::vector<Vec<D>> pts;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> c = Vec<D>::Constant(0.3 * static_cast<double>(i % 3));
    Vec<D> p;
    for (int k = 0; k < D; ++k) p[k] = c[k] + g(rng);
    pts.push_back(p);
  }
  pts.push_back(Vec<D>::Constant(1e5));
  pts.push_back(Vec<D>::Constant(-3e4));
  return from_points(pts);
}

::testing::AssertionResult same(const NeighborList& a, const NeighborList& b) {
  if (a.offsets != b.offsets) return ::testing::AssertionFailure() << "row lengths differ";
  if (a.indices != b.indices) return ::testing::AssertionFailure() << "indices differ";
  return ::testing::AssertionSuccess();
}

// Rows sorted strictly ascending, self included, and j in row i iff i in row j.
::testing::AssertionResult well_formed(const NeighborList& nl) {
  for (std::size_t i = 0; i < nl.size(); ++i) {
    auto row = nl.row(i);
    bool self = false;
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0 && !(row[k - 1] < row[k])) return ::testing::AssertionFailure() << "row " << i << " not sorted";
      self |= row[k] == i;
      auto back = nl.row(row[k]);
      if (!std::binary_search(back.begin(), back.end(), static_cast<Index>(i)))
        return ::testing::AssertionFailure() << i << " -> " << row[k] << " is not symmetric";
    }
    if (!self) return ::testing::AssertionFailure() << "row " << i << " lacks the particle itself";
  }
  return ::testing::AssertionSuccess();
}

template <int D>
void expect_matches_brute_force(const ParticleSet<D>& ps, double h) {
  const auto cell = find_neighbors(ps, h);
  const auto brute = find_neighbors_brute_force(ps, h);
  EXPECT_TRUE(same(cell, brute));
  EXPECT_TRUE(well_formed(cell));
  EXPECT_EQ(cell.size(), ps.size());
}

TEST(Neighbors, LatticeWithBandMatchesBruteForce) {
  const Kernel<2> W(KernelType::Poly6, 0.2);
  LayoutOptions o;
  o.dx = 0.05;
  o.band_width = 0.2;
  expect_matches_brute_force(make_layout<2>(Box<2>{}, o, W), 0.2);
  expect_matches_brute_force(make_layout<2>(Box<2>{}, o, W), 0.123);
}

TEST(Neighbors, HexagonalAndJitteredMatchBruteForce) {
  const Kernel<2> W(KernelType::Cubic, 0.11);
  LayoutOptions o;
  o.dx = 0.05;
  o.lattice = LatticeKind::Hexagonal;
  expect_matches_brute_force(make_layout<2>(Box<2>{}, o, W), 0.11);
  o.lattice = LatticeKind::Square;
  o.jitter = 0.3;
  expect_matches_brute_force(make_layout<2>(Box<2>{}, o, W), 0.11);
}

TEST(Neighbors, RandomSetsMatchBruteForce2D) {
  // 5000 particles: more than one block of rows (the blocks are concatenated).
  expect_matches_brute_force(uniform_random<2>(5000, 1.0, 1), 0.03);
  expect_matches_brute_force(uniform_random<2>(300, 1.0, 2), 0.5);  // huge radius
  expect_matches_brute_force(uniform_random<2>(300, 1.0, 3), 1e-3);  // mostly alone
}

TEST(Neighbors, RandomSetsMatchBruteForce3D) {
  expect_matches_brute_force(uniform_random<3>(3000, 1.0, 4), 0.08);
  const Kernel<3> W(KernelType::WendlandC2, 0.3);
  LayoutOptions o;
  o.dx = 0.1;
  o.band_width = 0.3;
  o.jitter = 0.2;
  expect_matches_brute_force(make_layout<3>(Box<3>{}, o, W), 0.3);
}

TEST(Neighbors, ClusteredSetsMatchBruteForce) {
  expect_matches_brute_force(clustered<2>(3000, 5), 0.01);
  expect_matches_brute_force(clustered<3>(2000, 6), 0.02);
}

TEST(Neighbors, PeriodicSetsMatchBruteForce) {
  for (int D3 = 0; D3 < 2; ++D3) {
    if (D3) {
      auto ps = uniform_random<3>(2000, 1.0, 7);
      ps.periodic.period = Vec<3>(1.0, 0.0, 1.0);  // periodic in x and z only
      ps.update_periodicity();
      expect_matches_brute_force(ps, 0.1);
      // Cells of h/2 across: 4 per period in y and z, fewer than the 5 rows
      // of cells a particle reaches, so neighbour rows repeat unless removed.
      ps.periodic.period = Vec<3>(1.0, 1.0, 1.0);
      ps.update_periodicity();
      expect_matches_brute_force(ps, 0.45);
    } else {
      auto ps = uniform_random<2>(2000, 1.0, 8);
      ps.periodic.period = Vec<2>(1.0, 1.0);
      ps.update_periodicity();
      expect_matches_brute_force(ps, 0.05);
      expect_matches_brute_force(ps, 0.45);  // fewer than three cells per direction
    }
  }
}

TEST(Neighbors, PeriodicPairAcrossTheBoundaryIsFound) {
  auto ps = from_points<2>({Vec<2>(0.01, 0.5), Vec<2>(0.99, 0.5), Vec<2>(0.5, 0.5)});
  ps.periodic.period = Vec<2>(1.0, 1.0);
  ps.update_periodicity();
  const auto nl = find_neighbors(ps, 0.05);
  ASSERT_EQ(nl.row(0).size(), 2u);
  EXPECT_EQ(nl.row(0)[1], 1u);
  EXPECT_EQ(nl.row(2).size(), 1u);
}

// Positions on a dyadic lattice (multiples of 1/4) with h = 1/2 = 2 dx: every
// distance 2 dx is exactly h in floating point and must be excluded (r < h).
// Interior rows then hold the offsets a^2 + b^2 (+ c^2) < 4 exactly: 9 in 2D
// ((0,0), 4 axis and 4 diagonal neighbours), 27 in 3D (1 + 6 + 12 + 8).
TEST(Neighbors, PairsAtExactlyHAreExcluded) {
  constexpr double kDx = 0.25, kH = 0.5;
  std::vector<Vec<2>> p2;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) p2.push_back(Vec<2>(i * kDx, j * kDx));
  const auto ps2 = from_points(p2);
  ASSERT_EQ((ps2.x[2] - ps2.x[0]).norm(), kH);  // the premise: exactly h
  const auto nl2 = find_neighbors(ps2, kH);
  EXPECT_TRUE(same(nl2, find_neighbors_brute_force(ps2, kH)));
  for (std::size_t i = 0; i < ps2.size(); ++i) {
    const auto& x = ps2.x[i];
    const bool interior = x[0] > 0 && x[1] > 0 && x[0] < 11 * kDx && x[1] < 11 * kDx;
    if (interior) {
      EXPECT_EQ(nl2.row(i).size(), 9u) << i;
    }
  }
  std::vector<Vec<3>> p3;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) p3.push_back(Vec<3>(i * kDx, j * kDx, k * kDx));
  const auto ps3 = from_points(p3);
  const auto nl3 = find_neighbors(ps3, kH);
  EXPECT_TRUE(same(nl3, find_neighbors_brute_force(ps3, kH)));
  const std::size_t centre = (2 * 6 + 2) * 6 + 2;
  EXPECT_EQ(nl3.row(centre).size(), 27u);
}

TEST(Neighbors, ThreeFourFiveTriangleIsExactlyOnTheEdge) {
  // |(3,4) - (0,0)| = 5 exactly: excluded at h = 5, included just above.
  const auto ps = from_points<2>({Vec<2>(0.0, 0.0), Vec<2>(3.0, 4.0)});
  EXPECT_EQ(find_neighbors(ps, 5.0).pairs(), 2u);
  EXPECT_EQ(find_neighbors(ps, std::nextafter(5.0, 6.0)).pairs(), 4u);
  EXPECT_EQ(find_neighbors_brute_force(ps, 5.0).pairs(), 2u);
}

TEST(Neighbors, DuplicatePositionsAreNeighbours) {
  const auto ps = from_points<3>({Vec<3>(1, 1, 1), Vec<3>(1, 1, 1), Vec<3>(5, 5, 5)});
  const auto nl = find_neighbors(ps, 0.1);
  EXPECT_EQ(nl.row(0).size(), 2u);
  EXPECT_EQ(nl.row(2).size(), 1u);
}

// Rows `rows` of nl against a direct O(N) scan each (an independent check of
// large sets, where the full brute force would take minutes).
template <int D>
::testing::AssertionResult rows_match_direct_scan(const ParticleSet<D>& ps, double h,
                                                  const NeighborList& nl,
                                                  const std::vector<std::size_t>& rows) {
  for (std::size_t i : rows) {
    std::vector<Index> expect;
    for (std::size_t j = 0; j < ps.size(); ++j)
      if (ps.displacement(i, j).squaredNorm() < h * h) expect.push_back(static_cast<Index>(j));
    const auto row = nl.row(i);
    if (!std::equal(row.begin(), row.end(), expect.begin(), expect.end()))
      return ::testing::AssertionFailure() << "row " << i << " differs from a direct scan";
  }
  return ::testing::AssertionSuccess();
}

template <class F>
auto with_threads(int threads, F&& f) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto r = f();
  omp_set_num_threads(saved);
  return r;
}

// 1, 2, 3 and 4 threads give byte-identical lists, equal to the brute force
// (small sets) or to direct scans of sampled rows (sets large enough that
// the binning, the prefix sum and both row passes split into several
// chunks: 70 000 particles is more than 4 chunks of every stage).
template <int D>
void expect_thread_independent(const ParticleSet<D>& ps, double h, bool full_brute_force) {
  const auto one = with_threads(1, [&] { return find_neighbors(ps, h); });
  for (int t = 2; t <= 4; ++t)
    EXPECT_TRUE(same(one, with_threads(t, [&] { return find_neighbors(ps, h); }))) << t << " threads";
  EXPECT_TRUE(well_formed(one));
  if (full_brute_force) {
    EXPECT_TRUE(same(one, find_neighbors_brute_force(ps, h)));
  } else {
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < ps.size(); i += ps.size() / 97 + 1) rows.push_back(i);
    rows.push_back(ps.size() - 1);
    EXPECT_TRUE(rows_match_direct_scan(ps, h, one, rows));
  }
}

TEST(Neighbors, ResultDoesNotDependOnThreadCountRandom) {
  expect_thread_independent(uniform_random<2>(70000, 1.0, 9), 0.006, false);
  expect_thread_independent(uniform_random<2>(9000, 1.0, 10), 0.02, true);
}

TEST(Neighbors, ResultDoesNotDependOnThreadCountLattice) {
  const Kernel<2> W(KernelType::Poly6, 0.008);
  LayoutOptions o;
  o.dx = 0.004;  // 250 x 250 = 62 500 particles plus the band
  o.band_width = 0.008;
  o.jitter = 0.1;
  expect_thread_independent(make_layout<2>(Box<2>{}, o, W), 0.008, false);
  o.dx = 0.02;
  o.jitter = 0.0;
  expect_thread_independent(make_layout<2>(Box<2>{}, o, W), 0.04, true);
}

TEST(Neighbors, ResultDoesNotDependOnThreadCountPeriodic) {
  auto big = uniform_random<2>(70000, 1.0, 11);
  big.periodic.period = Vec<2>(1.0, 1.0);
  big.update_periodicity();
  expect_thread_independent(big, 0.006, false);
  auto small = uniform_random<3>(5000, 1.0, 12);
  small.periodic.period = Vec<3>(1.0, 1.0, 0.0);
  small.update_periodicity();
  expect_thread_independent(small, 0.1, true);
}

TEST(Neighbors, ResultDoesNotDependOnThreadCount3D) {
  expect_thread_independent(uniform_random<3>(70000, 1.0, 13), 0.04, false);
  expect_thread_independent(uniform_random<3>(4000, 1.0, 14), 0.1, true);
  expect_thread_independent(clustered<3>(6000, 15), 0.02, true);  // sparse grid
}

TEST(Neighbors, LargeArraysAreHugePageAligned) {
  // HugePageAllocator's contract: at least kHugePageMinBytes, 2 MiB aligned
  // (so the kernel can back it with transparent huge pages).
  BulkVector<Index> big(kHugePageMinBytes / sizeof(Index));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::uintptr_t{2} << 20), 0u);
  BulkVector<std::uint64_t> small{0, 1, 2};
  small.assign(5, 7);
  EXPECT_EQ(small, (BulkVector<std::uint64_t>{7, 7, 7, 7, 7}));
}

TEST(Neighbors, RefillIsAFreshSearchByteForByte) {
  // One list refilled in place, after holding more pairs and fewer, more
  // particles and fewer, a periodic set, the empty set and a failed search:
  // each time the fresh search's list, which matches brute force.
  const auto big = uniform_random<2>(5000, 1.0, 7);
  const auto small = uniform_random<2>(300, 1.0, 8);
  auto periodic = uniform_random<2>(2000, 1.0, 9);
  periodic.periodic.period = Vec<2>(1.0, 1.0);
  periodic.update_periodicity();
  const ParticleSet<2> empty;
  const auto bad = from_points<2>({Vec<2>(0, 0), Vec<2>(INFINITY, 0)});
  struct Step {
    const ParticleSet<2>* ps;
    double h;
  };
  NeighborList kept;
  for (const Step& s : {Step{&big, 0.03}, Step{&big, 0.05}, Step{&small, 0.05}, Step{&big, 0.02},
                        Step{&periodic, 0.04}, Step{&empty, 0.1}, Step{&small, 0.1}}) {
    find_neighbors(*s.ps, s.h, kept);
    EXPECT_TRUE(same(kept, find_neighbors(*s.ps, s.h))) << s.ps->size() << " particles, h = " << s.h;
    if (s.ps->size() > 0) {
      EXPECT_TRUE(same(kept, find_neighbors_brute_force(*s.ps, s.h)));
    }
  }
  EXPECT_THROW(find_neighbors(bad, 0.1, kept), std::invalid_argument);
  find_neighbors(big, 0.03, kept);
  EXPECT_TRUE(same(kept, find_neighbors(big, 0.03)));
}

TEST(Neighbors, EmptySetAndBadInput) {
  const ParticleSet<2> empty;
  EXPECT_EQ(find_neighbors(empty, 0.1).size(), 0u);
  const auto ps = from_points<2>({Vec<2>(0, 0)});
  EXPECT_THROW(find_neighbors(ps, 0.0), std::invalid_argument);
  EXPECT_THROW(find_neighbors(ps, -1.0), std::invalid_argument);
  EXPECT_THROW(find_neighbors(ps, std::nan("")), std::invalid_argument);
  const auto bad = from_points<2>({Vec<2>(0, 0), Vec<2>(INFINITY, 0)});
  EXPECT_THROW(find_neighbors(bad, 0.1), std::invalid_argument);
  auto per = from_points<2>({Vec<2>(0.1, 0.1)});
  per.periodic.period = Vec<2>(0.15, 0.0);  // period below 2 radii: minimum image ambiguous
  per.update_periodicity();
  EXPECT_THROW(find_neighbors(per, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace sphv
