// SPH operators (docs/method.md §3) at every particle, h/dx = 2, in 2D (N up to
// 10^6) and 3D (N up to 2.5 10^5), against the machine's memory bandwidth
// measured in the same binary:
//
//   Density2D/summation/N          summed_density
//   DensityGradient2D/summation/N  density_gradient (sum_j m_j gradW_ij)
//   Gradient2D/<formula>/N         every gradient formula of the registry
//   Laplacian2D/<formula>/N        every Laplacian formula   (formulas.hpp),
//   Divergence2D/<formula>/N       every divergence formula  by its name
//   GradientKept2D/<formula>/N     a linear formula on a SetupCache kept from
//   LaplacianKept2D/<formula>/N    an earlier call (operators.hpp): a further
//   DivergenceKept2D/<formula>/N   field on the same particles, a sparse product
//   VectorLaplacian2D/<formula>/N  vector_laplacian, D components, one set-up
//   RowGather2D/gradient/N         a yardstick, not a formula: the basic
//                                  gradient's loop with x_j in place of gradW_ij
//   ...3D/...                      the same in 3D
//   Stream/triad/<elements>        a[i] = b[i] + s c[i], OpenMP (McCalpin's STREAM)
//
// Bytes moved (counter "bytes/s", and "bytes_per_call"): the compulsory
// traffic of one call, each array streamed once per pass over the particles:
//   per particle and pass:  CSR offset (8 B)
//   per pair and pass:      neighbour index (4 B), and for a kept set-up
//                           its stored coefficient (8 B per value)
//   per particle:           every per-particle array the formula reads
//                           (position 8D, mass 8, density 8, field 8 or 8D)
//                           and the result it writes (8 or 8D), each once.
// Writes are counted once, as STREAM counts them (no write-allocate). This
// is the least traffic any implementation needs, so bytes / STREAM rate is a
// true lower bound on the time: "within 3x of the bandwidth bound" means
// bytes/s >= STREAM/3. The brief's per-pair gather model (index + position +
// mass + density + field for every pair: 4 + 8 (D + 2 + field) B) assumes no
// reuse of a neighbour's data by the next rows; it is reported as
// "pair_model_bytes/s" and exceeds the real traffic ~10x, since neighbouring
// rows share almost all their neighbours.
//
// A kept variant's peak_heap_bytes is its first call's, which fills the cache.
//
// Run: build/<dir>/benchmarks/bench_operators --benchmark_filter='Gradient2D/'
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sphv/formulas/evaluate.hpp"
#include "support/bench_main.hpp"
#include "support/heap_meter.hpp"
#include "support/problems.hpp"

namespace sphv::bench {
namespace {

/// Traffic of one call in 8-byte values per particle and passes (see top).
struct Traffic {
  double doubles_per_particle;  ///< per-particle arrays read and written, all passes
  int passes;                   ///< loops over the CSR
  double pair_model_doubles;    ///< per-pair gathered values of the brief's model, all passes
  double coefficient_doubles = 0;  ///< per pair and pass: a kept coefficient's values
};

constexpr double kOffsetBytes = sizeof(std::uint64_t);
constexpr double kIndexBytes = sizeof(Index);
constexpr double kValueBytes = sizeof(double);

double compulsory_bytes(const Traffic& t, double n, double pairs) {
  return n * (t.passes * kOffsetBytes + t.doubles_per_particle * kValueBytes) +
         pairs * t.passes * (kIndexBytes + t.coefficient_doubles * kValueBytes);
}
double pair_model_bytes(const Traffic& t, double pairs) {
  return pairs * (t.passes * (kIndexBytes + t.coefficient_doubles * kValueBytes) +
                  t.pair_model_doubles * kValueBytes);
}

/// The smooth fields the operators act on (their values do not change the
/// work, only keep the arithmetic honest: no zeros, no NaNs).
template <int D>
struct Fields {
  std::vector<double> f;
  std::vector<Vec<D>> w;
};

template <int D>
const Fields<D>& fields(std::int64_t n) {
  static std::map<std::int64_t, std::unique_ptr<Fields<D>>> cache;
  auto& p = cache[n];
  if (!p) {
    const auto& ps = problem<D>(n).ps;
    p = std::make_unique<Fields<D>>();
    constexpr double k = 2.0 * std::numbers::pi;
    for (const auto& x : ps.x) {
      p->f.push_back(1.0 + std::sin(k * x[0]) * std::cos(k * x[1]));
      Vec<D> w;
      for (int c = 0; c < D; ++c) w[c] = std::cos(k * x[(c + 1) % D]);
      p->w.push_back(w);
    }
  }
  return *p;
}

/// Op is called as op(d, fields, cache): `cache` is a SetupCache of d that
/// lives as long as the benchmark, so a kept variant's first call (the
/// warm-up, not timed) fills it and the timed calls reuse it.
template <int D, class Op>
void run_operator(benchmark::State& state, const Traffic& traffic, Op&& op) {
  const auto n = state.range(0);
  const Problem<D>& p = problem<D>(n);
  const Discretization<D> d(p.ps, p.nl, p.W);
  SetupCache<D> cache(d);
  const Fields<D>& fl = fields<D>(n);
  const double peak = peak_extra_heap_bytes([&] { benchmark::DoNotOptimize(op(d, fl, cache)); });
  for (auto _ : state) {
    auto out = op(d, fl, cache);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  const auto pairs = static_cast<double>(p.nl.pairs());
  const auto nd = static_cast<double>(n);
  using benchmark::Counter;
  state.SetComplexityN(n);
  state.counters["particles/s"] = Counter(nd, Counter::kIsIterationInvariantRate);
  state.counters["pairs/s"] = Counter(pairs, Counter::kIsIterationInvariantRate);
  state.counters["pairs"] = pairs;
  state.counters["bytes_per_call"] = compulsory_bytes(traffic, nd, pairs);
  state.counters["bytes/s"] =
      Counter(compulsory_bytes(traffic, nd, pairs), Counter::kIsIterationInvariantRate);
  state.counters["pair_model_bytes/s"] =
      Counter(pair_model_bytes(traffic, pairs), Counter::kIsIterationInvariantRate);
  state.counters["peak_heap_bytes"] = peak;
}

// The basic gradient's loop with x_j in place of gradW_ij: per pair the same
// gathers (index, x_j, V_j, f_j) and the same chain of D adds per row in
// neighbour order (formulas/evaluate.hpp), and no kernel value, no r^2. What
// the row-by-row loop costs before its arithmetic: the floor that any
// formula evaluated that way sits on (README, Performance).
template <int D>
std::vector<Vec<D>> row_gather(const Discretization<D>& d, std::span<const double> f) {
  const std::size_t n = d.ps.size();
  std::vector<Vec<D>> out(n);
  const Vec<D>* x = d.ps.x.data();
  const double* V = d.volumes().data();
  const std::uint64_t* offsets = d.nl.offsets.data();
  const Index* indices = d.nl.indices.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> sum = Vec<D>::Zero();
    for (std::uint64_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const Index j = indices[k];
      sum += (V[j] * f[j]) * x[j];
    }
    out[i] = sum;
  }
  return out;
}

// STREAM triad (McCalpin 1995): a = b + s c over arrays far larger than the
// caches, first touched by the threads that use them. 24 bytes per element
// per iteration, STREAM's own count.
void stream_triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  // Uninitialised storage, touched first in parallel (std::vector would
  // zero it on one thread and put every page on that thread's side).
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double s = 3.0;
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::ClobberMemory();
  }
  if (a[n / 2] != 1.0 + s * 2.0) fail(state, "triad produced a wrong value");
  constexpr double kTriadBytesPerElement = 3 * sizeof(double);
  state.counters["bytes/s"] = benchmark::Counter(kTriadBytesPerElement * static_cast<double>(n),
                                                 benchmark::Counter::kIsIterationInvariantRate);
  state.counters["array_bytes"] = static_cast<double>(n * sizeof(double));
  state.counters["threads"] = omp_get_max_threads();
}

template <int D, class Op>
void add(const Config& cfg, const std::string& stage, const std::string& variant, const Traffic& t,
         const std::vector<std::int64_t>& sizes, std::int64_t smoke, Op op) {
  const std::string name = stage + std::to_string(D) + "D/" + variant;
  auto* b = benchmark::RegisterBenchmark(
      family_name(cfg, name).c_str(), [t, op](benchmark::State& s) { run_operator<D>(s, t, op); });
  configure(b, cfg, sizes, {smoke});
}

template <int D>
void register_dimension(const Config& cfg, const std::vector<std::int64_t>& sizes,
                        std::int64_t smoke) {
  // Values per particle: position D, mass 1, density 1, field 1 (scalar) or
  // D (vector), result 1 or D; see the traffic model at the top. Every
  // formula of an operator moves the same arrays in one pass over the rows
  // (a setup such as grad rho_i is summed within the row, formulas/evaluate.hpp).
  const Traffic density{D + 1 + 1, 1, D + 1};
  const Traffic density_grad{D + 1 + D, 1, D + 1};
  const Traffic grad{D + 1 + 1 + 1 + D, 1, D + 1 + 1 + 1};
  const Traffic lap{D + 1 + 1 + 1 + 1, 1, D + 1 + 1 + 1};
  const Traffic div{D + 1 + 1 + D + 1, 1, D + 1 + 1 + D};
  using Disc = Discretization<D>;
  using F = Fields<D>;
  using Cache = SetupCache<D>;

  add<D>(cfg, "Density", "summation", density, sizes, smoke,
         [](const Disc& d, const F&, Cache&) { return summed_density(d.ps, d.nl, d.W); });
  add<D>(cfg, "DensityGradient", "summation", density_grad, sizes, smoke,
         [](const Disc& d, const F&, Cache&) { return density_gradient(d); });
  for (auto f : kAllGradients)
    add<D>(cfg, "Gradient", std::string(formula_name(f)), grad, sizes, smoke,
           [f](const Disc& d, const F& fl, Cache&) { return gradient(f, d, fl.f); });
  for (auto f : kAllLaplacians)
    add<D>(cfg, "Laplacian", std::string(formula_name(f)), lap, sizes, smoke,
           [f](const Disc& d, const F& fl, Cache&) { return laplacian(f, d, fl.f); });
  for (auto f : kAllDivergences)
    add<D>(cfg, "Divergence", std::string(formula_name(f)), div, sizes, smoke,
           [f](const Disc& d, const F& fl, Cache&) {
             return divergence(f, d, std::span<const Vec<D>>(fl.w));
           });

  // The least traffic of a vector Laplacian: one pass reading positions,
  // masses, densities and the D components, writing D results (sphv makes D
  // passes, the bound does not).
  const Traffic vector_lap{D + 1 + 1 + D + D, 1, D + 1 + 1 + D};
  for (auto f : kAllLaplacians)
    add<D>(cfg, "VectorLaplacian", std::string(formula_name(f)), vector_lap, sizes, smoke,
           [f](const Disc& d, const F& fl, Cache&) {
             return vector_laplacian(f, d, std::span<const Vec<D>>(fl.w));
           });

  // The gradient's arrays and traffic: its bound, so that its ratio is the
  // floor of the gradients' ratios.
  add<D>(cfg, "RowGather", "gradient", grad, sizes, smoke,
         [](const Disc& d, const F& fl, Cache&) { return row_gather(d, std::span<const double>(fl.f)); });

  // A linear formula on a kept set-up reads its stored coefficient per pair
  // and neither positions, masses nor densities: offset, index and
  // coefficient, the field and the result. A coefficient is what the formula
  // stores per pair (formulas/evaluate.hpp: LinearRows), e.g. 1 + D values
  // for the difference Laplacian's two sums. The set-up's one value per
  // particle that the finish reads (whether B_i or L_i is defined) is left
  // out, as the bound's least traffic.
  const auto kept = [](auto f, double field, double result) {
    const double coefficient = RegistryOf<decltype(f)>::type::template visit<D>(f, []<class Fm>() {
      if constexpr (formula::kLinear<Fm, formula::ProbePair<D>>)
        return static_cast<double>(sizeof(typename formula::LinearRows<Fm, D>::Coefficient)) / kValueBytes;
      else
        return 0.0;
    });
    return Traffic{field + result, 1, field + coefficient, coefficient};
  };
  for (auto f : kAllGradients)
    if (has_pair_weights(f))
      add<D>(cfg, "GradientKept", std::string(formula_name(f)), kept(f, 1, D), sizes, smoke,
             [f](const Disc&, const F& fl, Cache& c) { return gradient(f, c, fl.f); });
  for (auto f : kAllLaplacians)
    if (has_pair_weights(f))
      add<D>(cfg, "LaplacianKept", std::string(formula_name(f)), kept(f, 1, 1), sizes, smoke,
             [f](const Disc&, const F& fl, Cache& c) { return laplacian(f, c, fl.f); });
  for (auto f : kAllDivergences)
    if (has_pair_weights(f))
      add<D>(cfg, "DivergenceKept", std::string(formula_name(f)), kept(f, D, 1), sizes, smoke,
             [f](const Disc&, const F& fl, Cache& c) {
               return divergence(f, c, std::span<const Vec<D>>(fl.w));
             });
}

}  // namespace

void register_benchmarks(const Config& cfg) {
  register_dimension<2>(cfg, {1024, 10000, 99856, 1000000}, 256);
  register_dimension<3>(cfg, {1000, 10648, 103823, 250047}, 512);

  // 16 MiB, 128 MiB and 1 GiB per array: the smallest fits the caches, the
  // largest (3 GiB in all) is far beyond the 504 MiB L3 this VM reports and
  // is the DRAM limit the operators are compared with.
  auto* b = benchmark::RegisterBenchmark(cfg.complexity ? "Scaling/Stream/triad" : "Stream/triad",
                                         stream_triad);
  if (cfg.smoke) {
    b->Arg(1 << 16);
  } else {
    b->Arg(1 << 21)->Arg(1 << 24)->Arg(1 << 27);
  }
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace sphv::bench
