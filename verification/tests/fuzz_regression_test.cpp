// Regression tests from fuzzing (verification/fuzz): every input in the seed
// corpora, including each one that once crashed, hung or leaked, is replayed
// through the fuzzers' own property checks (fuzz/fuzz_targets.hpp), so the
// ordinary and the sanitizer (preset asan) test suites keep them fixed. The
// named tests pin what each fixed input must now do.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "expr/field.hpp"
#include "fuzz/fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;
using sphv::expr::ScalarField;

const fs::path kCorpus = fs::path(SPHV_SOURCE_DIR) / "verification" / "fuzz" / "corpus";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class Target>
void replay(const std::string& target, Target check) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kCorpus / target)) {
    const std::string bytes = slurp(e.path());
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    EXPECT_EQ(check(data, bytes.size()), "") << e.path();
    ++n;
  }
  EXPECT_GE(n, 10u) << "the seed corpus of " << target << " is missing";
}

TEST(FuzzCorpus, ParticleCsvInputsMeetTheFormatContract) {
  replay("particle_csv", sphv::fuzz::particle_csv);
}

TEST(FuzzCorpus, FieldExpressionInputsMeetTheParserContract) {
  replay("field_expression", sphv::fuzz::field_expression);
}

// corpus/field_expression/regress_timeout_huge_exact_power: "2^021e13*x" made
// GiNaC compute 2^(2.1e14) exactly (hours, gigabytes). Now the exact power is
// bounded (symbolic.cpp kMaxExactPowerBits) and the double result overflows,
// so the field is refused at once.
TEST(FuzzRegression, HugeExactPowerIsRefusedQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(ScalarField("2^021e13*x", 2), std::range_error);
  EXPECT_THROW(ScalarField("(2^60000)^2*x", 2), std::range_error);
  EXPECT_THROW(ScalarField("1e99999999999999999999*x", 2), std::range_error);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 5.0);  // was: no answer within the fuzzer's 10 s timeout
}

TEST(FuzzRegression, ZeroMantissaWithHugeExponentIsZero) {
  const ScalarField f("0e99999999999*x + y", 2);
  const sphv::Vec<2> p(0.3, 0.7);
  EXPECT_EQ(f.gradient(p)[0], 0.0);
  EXPECT_EQ(f.gradient(p)[1], 1.0);
}

// The bound leaves exact constants exact where they fit (2^10, 10^-3, 2^(1/2)).
TEST(FuzzRegression, ModerateConstantPowersStayExact) {
  const sphv::Vec<2> p(0.3, 0.7);
  EXPECT_EQ(ScalarField("2^10*x", 2).gradient(p)[0], 1024.0);
  EXPECT_EQ(ScalarField("1e-3*x", 2).gradient(p)[0], 1e-3);
  EXPECT_DOUBLE_EQ(ScalarField("2^(1/2)*x", 2).gradient(p)[0], std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(ScalarField("(1/2)^40*x", 2).gradient(p)[0], std::ldexp(1.0, -40));
}

// corpus/field_expression/regress_leak_zero_pow_zero ("0**00+04") and
// regress_division_by_zero: GiNaC's pow() threw for 0^0 and 1/0 and leaked
// the half-built object (LeakSanitizer). They are refused before GiNaC sees them.
TEST(FuzzRegression, UndefinedConstantPowersAreRefusedWithAMessage) {
  try {
    ScalarField("0**00+04", 2);
    FAIL() << "0^0 accepted";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("undefined"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ScalarField("1/0*x", 2), std::domain_error);
  EXPECT_THROW(ScalarField("x/(1-1)", 2), std::domain_error);
  EXPECT_THROW(ScalarField("x^(-1)*(x-x)^-2", 2), std::domain_error);
}

}  // namespace
