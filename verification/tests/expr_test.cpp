// Tests of the field-expression library (verification/expr): the parser's
// grammar and errors, the printer's round trip, and the symbolic
// derivatives against hand-derived formulas and finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "expr/field.hpp"

namespace {

using sphv::expr::Expression;
using sphv::expr::ParseError;
using sphv::expr::ScalarField;
using sphv::expr::VectorField;
using std::numbers::pi;

double ev(const char* s, double x = 0.3, double y = -0.7, double z = 1.1) {
  return Expression::parse(s, 3).eval(x, y, z);
}

TEST(ExprParse, ArithmeticAndPrecedence) {
  EXPECT_EQ(ev("2+3*4"), 14.0);
  EXPECT_EQ(ev("(2+3)*4"), 20.0);
  EXPECT_EQ(ev("10-4-3"), 3.0);      // left-associative
  EXPECT_EQ(ev("24/4/3"), 2.0);
  EXPECT_EQ(ev("-2^2"), -4.0);       // unary minus binds looser than ^
  EXPECT_EQ(ev("2^3^2"), 512.0);     // ^ is right-associative
  EXPECT_EQ(ev("2^-1"), 0.5);
  EXPECT_EQ(ev("2**3"), 8.0);
  EXPECT_EQ(ev("--3"), 3.0);
  EXPECT_EQ(ev("+3"), 3.0);
  EXPECT_EQ(ev("1e-3"), 1e-3);
  EXPECT_EQ(ev(".5"), 0.5);
  EXPECT_EQ(ev("2.5E+2"), 250.0);
  EXPECT_EQ(ev("pow(2, 10)"), 1024.0);
  EXPECT_DOUBLE_EQ(ev("pi"), pi);
  EXPECT_DOUBLE_EQ(ev("e"), std::numbers::e);
}

TEST(ExprParse, VariablesAndFunctions) {
  const double x = 0.3, y = -0.7, z = 1.1;
  EXPECT_EQ(ev("x"), x);
  EXPECT_EQ(ev("y"), y);
  EXPECT_EQ(ev("z"), z);
  EXPECT_DOUBLE_EQ(ev("sin(pi*x)*exp(y)"), std::sin(pi * x) * std::exp(y));
  EXPECT_DOUBLE_EQ(ev("cos(x)+tan(y)"), std::cos(x) + std::tan(y));
  EXPECT_DOUBLE_EQ(ev("log(z)+sqrt(z)+abs(y)"), std::log(z) + std::sqrt(z) + std::abs(y));
  EXPECT_DOUBLE_EQ(ev("sinh(x)+cosh(y)+tanh(z)"), std::sinh(x) + std::cosh(y) + std::tanh(z));
  EXPECT_DOUBLE_EQ(ev("asin(x)+acos(y)+atan(z)"), std::asin(x) + std::acos(y) + std::atan(z));
  EXPECT_DOUBLE_EQ(ev("x^y*z"), std::pow(x, y) * z);
  const Expression f = Expression::parse("x*x + 2*y", 2);
  EXPECT_EQ(f(sphv::Vec<2>(3.0, 4.0)), 17.0);
  EXPECT_EQ(f.dim(), 2);
}

// Each malformed expression throws ParseError at the right character.
struct BadExpr {
  const char* text;
  std::size_t position;
  const char* message_part;
};

TEST(ExprParse, MalformedExpressionsNameTheProblemAndPosition) {
  const std::vector<BadExpr> cases = {
      {"", 0, "empty"},
      {"   ", 0, "empty"},
      {"1+", 2, "ends"},
      {"(1+x", 4, "missing ')'"},
      {"foo(x)", 0, "unknown function"},
      {"q + 1", 0, "unknown name 'q'"},
      {"sin x", 0, "needs '('"},
      {"x y", 2, "unexpected 'y'"},
      {"2e", 0, "exponent"},
      {"pow(x)", 5, "two arguments"},
      {"sin(x, y)", 5, "one argument"},
      {"1 $ 2", 2, "unexpected '$'"},
      {"z + 1", 0, "not allowed in 2D"},
      {"x*)", 2, "unexpected ')'"},
  };
  for (const auto& c : cases) {
    try {
      Expression::parse(c.text, 2);
      ADD_FAILURE() << "'" << c.text << "' was accepted";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.position, c.position) << c.text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
          << c.text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("character"), std::string::npos) << e.what();
    }
  }
}

TEST(ExprParse, DeepNestingIsRefusedNotACrash) {
  std::string deep(5000, '(');
  deep += "x" + std::string(5000, ')');
  EXPECT_THROW(Expression::parse(deep, 2), ParseError);
  std::string ok(100, '(');
  ok += "x" + std::string(100, ')');
  EXPECT_EQ(Expression::parse(ok, 2).eval(0.25, 0.0), 0.25);
}

// str() is parseable and gives the same function (checked at sample points).
TEST(ExprPrint, RoundTripKeepsTheValue) {
  const char* texts[] = {"-(x+y)*2",      "x-(y-z)",      "x/(y*z)",     "(-x)^2",
                         "-x^2",          "2^3^2",        "(2^3)^2",     "x^(-1)",
                         "sin(pi*x)*exp(y)", "1/(1+x^2)", "x - -y",      "pow(x+1, y*z)",
                         "1e-3*x + 2.5",  "e^x"};
  const double pts[][3] = {{0.3, -0.7, 1.1}, {1.7, 0.2, -0.4}, {-2.1, 1.3, 0.6}};
  for (const char* t : texts) {
    const Expression a = Expression::parse(t, 3);
    const Expression b = Expression::parse(a.str(), 3);
    EXPECT_EQ(b.str(), a.str()) << t;
    for (const auto& p : pts) {
      const double va = a.eval(p[0], p[1], p[2]), vb = b.eval(p[0], p[1], p[2]);
      if (std::isnan(va)) EXPECT_TRUE(std::isnan(vb)) << t;
      else EXPECT_DOUBLE_EQ(va, vb) << t << " printed as " << a.str();
    }
  }
  EXPECT_EQ(Expression::parse("(x+y)*z", 3).str(), "(x + y)*z");
  EXPECT_EQ(Expression::parse("x-(y-z)", 3).str(), "x - (y - z)");
  EXPECT_EQ(Expression::parse("(-x)^2", 3).str(), "(-x)^2");
}

// Derivatives against formulas derived by hand.
TEST(ExprDerivative, MatchesHandDerivedFormulas) {
  const ScalarField f("sin(pi*x)*exp(y)", 2);
  const double pts[][2] = {{0.3, -0.7}, {0.81, 0.45}, {-1.2, 2.0}};
  for (const auto& p : pts) {
    const sphv::Vec<2> v(p[0], p[1]);
    const double x = p[0], y = p[1];
    EXPECT_NEAR(f.gradient(v)[0], pi * std::cos(pi * x) * std::exp(y), 1e-14);
    EXPECT_NEAR(f.gradient(v)[1], std::sin(pi * x) * std::exp(y), 1e-14);
    EXPECT_NEAR(f.laplacian(v), (1.0 - pi * pi) * std::sin(pi * x) * std::exp(y), 1e-13);
  }
  const ScalarField q("x^2 + y^2", 2);
  EXPECT_EQ(q.laplacian(sphv::Vec<2>(0.37, 0.91)), 4.0);
  EXPECT_TRUE(q.laplacian_expr().is_constant());
  EXPECT_EQ(q.gradient(sphv::Vec<2>(0.5, -2.0)), sphv::Vec<2>(1.0, -4.0));
  const ScalarField c("3.5", 3);
  EXPECT_EQ(c.gradient(sphv::Vec<3>(1, 2, 3)), sphv::Vec<3>::Zero());
  EXPECT_EQ(c.laplacian(sphv::Vec<3>(1, 2, 3)), 0.0);
  // Decimals are exact rationals in GiNaC: d/dx (0.1 x^2) = 0.2 x, not 0.2000000000000000111 x.
  EXPECT_EQ(Expression::parse("0.1*x^2", 2).derivative(0).eval(1.0, 0.0), 0.2);
}

// Every function's derivative against a central difference (step 1e-5,
// truncation ~ f''' h^2 ~ 1e-10, rounding ~ 1e-16 / 1e-5 = 1e-11).
TEST(ExprDerivative, EveryFunctionMatchesFiniteDifferences) {
  constexpr double kStep = 1e-5, kTol = 1e-8;
  const char* texts[] = {"sin(2*x)*y",     "cos(x*y)",       "tan(x/2)",      "exp(-x*y)",
                         "log(1+x^2+y^2)", "sqrt(2+x+y)",    "abs(x-3)*y",    "sinh(x)*cosh(y)",
                         "tanh(x+y)",      "asin(x/3)",      "acos(y/3)",     "atan(x*y)",
                         "x^y",            "pow(y+2, x)",    "1/(1+x^2)",     "e^(x*y)",
                         "(x^2+y^2)^1.5",  "-x^3/6 + 0.25*y^4"};
  for (const char* t : texts) {
    const Expression f = Expression::parse(t, 2);
    for (int axis = 0; axis < 2; ++axis) {
      const Expression df = f.derivative(axis);
      for (const auto& p : {sphv::Vec<2>(0.7, 1.3), sphv::Vec<2>(1.1, 0.4)}) {
        sphv::Vec<2> a = p, b = p;
        a[axis] += kStep;
        b[axis] -= kStep;
        const double fd = (f(a) - f(b)) / (2 * kStep);
        EXPECT_NEAR(df(p), fd, kTol * std::max(1.0, std::abs(fd)))
            << "d/d" << "xy"[axis] << " " << t << " = " << df.str();
      }
    }
  }
}

TEST(ExprDerivative, DerivativeTextIsParseable) {
  const Expression f = Expression::parse("atan(x*y) + sqrt(x) + log(y)/x", 2);
  const Expression d = f.derivative(0);
  const Expression again = Expression::parse(d.str(), 2);
  EXPECT_DOUBLE_EQ(again.eval(0.6, 1.7), d.eval(0.6, 1.7));
}

TEST(ExprVectorField, DivergenceAndComponents) {
  const VectorField w = VectorField::from_list("x*y; sin(y); z^2", 3);
  EXPECT_EQ(w.dim(), 3);
  const sphv::Vec<3> p(0.3, 0.5, 0.7);
  EXPECT_NEAR(w.divergence(p), 0.5 + std::cos(0.5) + 1.4, 1e-15);
  EXPECT_EQ(w.value(p), sphv::Vec<3>(0.3 * 0.5, std::sin(0.5), 0.7 * 0.7));
  const VectorField r = VectorField::from_list("-y;x", 2);  // a rotation: divergence-free
  EXPECT_EQ(r.divergence(sphv::Vec<2>(0.1, 0.2)), 0.0);
  EXPECT_THROW(VectorField::from_list("x;y", 3), ParseError);
  EXPECT_THROW(VectorField::from_list("x;y;1", 2), ParseError);
  EXPECT_THROW(VectorField::from_list("x;", 2), ParseError);  // empty component
}

TEST(ExprScalarField, ThreeDimensionalLaplacian) {
  const ScalarField f("x*y*z + x^2*z^2", 3);
  const sphv::Vec<3> p(0.4, -1.2, 0.9);
  EXPECT_NEAR(f.gradient(p)[2], 0.4 * -1.2 + 2 * 0.16 * 0.9, 1e-15);
  EXPECT_NEAR(f.laplacian(p), 2 * 0.81 + 2 * 0.16, 1e-15);
  EXPECT_THROW(f.f().derivative(3), std::invalid_argument);
}

}  // namespace
