// Expressions in file syntax (model/expression_text.hpp): the printed text reads back to the same
// value (GiNaC's own parser, independent of the printer), the angle identities keep the value, and
// the texts people read have the expected form.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "loopdyn/model/expression_text.hpp"

namespace {

using GiNaC::ex;

struct Symbols {
  GiNaC::symbol x{"x"}, y{"y"}, AB{"AB"}, BC{"BC"}, phi{"phi78"};
  std::vector<GiNaC::symbol> all() const { return {x, y, AB, BC, phi}; }
};

/// e at random positive values of the symbols (lengths and angles of a robot's size).
double value(const ex& e, const Symbols& s, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.2, 2.0);
  GiNaC::lst subs;
  for (const GiNaC::symbol& v : s.all()) subs.append(v == u(rng));
  const ex n = GiNaC::evalf(e.subs(subs));
  return GiNaC::ex_to<GiNaC::numeric>(n).to_double();
}

/// file_syntax(e) read back by GiNaC's parser with pi as Pi.
ex read_back(const std::string& text, const Symbols& s) {
  GiNaC::symtab table;
  for (const GiNaC::symbol& v : s.all()) table[v.get_name()] = v;
  table["pi"] = GiNaC::Pi;
  GiNaC::parser p(table, true);
  return p(text);
}

std::vector<ex> samples(const Symbols& s) {
  const ex x = s.x, y = s.y, AB = s.AB, BC = s.BC, phi = s.phi, Pi = GiNaC::Pi;
  return {Pi / 2,
          -Pi / 2,
          3 * Pi / 4,
          Pi / 2 - phi,
          x / BC,
          -x / (AB * BC),
          GiNaC::sqrt(AB * AB + BC * BC),
          1 / GiNaC::sqrt(x),
          GiNaC::pow(x + y, 3),
          GiNaC::pow(AB, -2) * y,
          GiNaC::numeric(2, 3) * x - GiNaC::numeric(1, 7),
          GiNaC::pow(x, y),
          GiNaC::pow(-x, 2),
          GiNaC::sin(-x) * GiNaC::cos(Pi / 2 + phi - y),
          GiNaC::cos(-phi) + GiNaC::tan(-x + Pi),
          GiNaC::atan2(-y, x) - GiNaC::sin(Pi + x) * GiNaC::cos(3 * Pi / 2 - y),
          GiNaC::cos(x + Pi / 3) + GiNaC::sin(-x - y),
          (AB * AB - BC * BC) * GiNaC::pow(BC, -1) * GiNaC::cos(phi) + 0.5586 * x,
          -GiNaC::pow(GiNaC::sin(x), 2) - GiNaC::pow(GiNaC::cos(x), 2) - 1};
}

TEST(ExpressionText, ReadsBackToTheSameValue) {
  Symbols s;
  for (const ex& e : samples(s)) {
    const std::string text = loopdyn::file_syntax(e);
    const ex back = read_back(text, s);
    for (int k = 0; k < 5; ++k) {
      std::mt19937 r1(k), r2(k);
      const double a = value(e, s, r1), b = value(back, s, r2);
      EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(a))) << text;
    }
    EXPECT_EQ(text.find("Pi"), std::string::npos) << text;
    EXPECT_EQ(text.find("^(-"), std::string::npos) << text;
  }
}

TEST(ExpressionText, AngleIdentitiesKeepTheValue) {
  Symbols s;
  for (const ex& e : samples(s))
    for (const ex& t : {loopdyn::simplify_angles(e), loopdyn::readable(e)})
      for (int k = 0; k < 5; ++k) {
        std::mt19937 r1(k), r2(k);
        const double a = value(e, s, r1), b = value(t, s, r2);
        EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(a)))
            << loopdyn::file_syntax(e) << " -> " << loopdyn::file_syntax(t);
      }
}

TEST(ExpressionText, TextsAsFilesWriteThem) {
  Symbols s;
  const ex x = s.x, y = s.y, BC = s.BC, phi = s.phi, Pi = GiNaC::Pi;
  using loopdyn::file_syntax;
  using loopdyn::simplify_angles;
  EXPECT_EQ(file_syntax(Pi / 2), "pi/2");
  EXPECT_EQ(file_syntax(-Pi / 2), "-pi/2");
  EXPECT_EQ(file_syntax(3 * Pi / 4), "3*pi/4");
  EXPECT_EQ(file_syntax(Pi / 2 - phi), "pi/2 - phi78");
  EXPECT_EQ(file_syntax(x / BC), "x/BC");
  EXPECT_EQ(file_syntax(GiNaC::sqrt(x)), "sqrt(x)");
  EXPECT_EQ(file_syntax(1 / GiNaC::sqrt(x)), "1/sqrt(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::sin(-x))), "-sin(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::cos(-x))), "cos(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::cos(Pi - x))), "-cos(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::cos(Pi / 2 + x))), "-sin(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::sin(Pi / 2 + x))), "cos(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::sin(x + 2 * Pi))), "sin(x)");
  EXPECT_EQ(file_syntax(simplify_angles(GiNaC::tan(x - Pi))), "tan(x)");
  const std::string both = file_syntax(simplify_angles(GiNaC::sin(-y - x)));
  EXPECT_TRUE(both == "-sin(x + y)" || both == "-sin(y + x)") << both;
  // not a multiple of pi/2: left as it is
  const std::string third = file_syntax(simplify_angles(GiNaC::sin(x + Pi / 3)));
  EXPECT_TRUE(third == "sin(x + pi/3)" || third == "sin(pi/3 + x)") << third;
}

}  // namespace
