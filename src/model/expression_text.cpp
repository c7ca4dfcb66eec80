#include "loopdyn/model/expression_text.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

namespace loopdyn {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

namespace {

/// A negative number, a product with a negative coefficient, or a sum of such terms only.
bool leading_negative(const ex& e) {
  if (is_a<numeric>(e)) return ex_to<numeric>(e).is_real() && ex_to<numeric>(e) < 0;
  if (is_a<GiNaC::mul>(e)) {
    for (size_t i = 0; i < e.nops(); ++i)
      if (is_a<numeric>(e.op(i))) return ex_to<numeric>(e.op(i)).is_real() && ex_to<numeric>(e.op(i)) < 0;
    return false;
  }
  if (is_a<GiNaC::add>(e)) {
    for (size_t i = 0; i < e.nops(); ++i)
      if (!leading_negative(e.op(i))) return false;
    return true;
  }
  return false;
}

enum class Trig { Sin, Cos, Tan };

/// f(r) with the parity of f applied when r leads with a minus sign.
ex with_parity(Trig f, const ex& r) {
  const bool neg = leading_negative(r);
  const ex a = neg ? ex(-r) : r;
  switch (f) {
    case Trig::Sin: return neg ? ex(-GiNaC::sin(a)) : GiNaC::sin(a);
    case Trig::Cos: return GiNaC::cos(a);
    default: return neg ? ex(-GiNaC::tan(a)) : GiNaC::tan(a);
  }
}

struct AngleMap : GiNaC::map_function {
  ex operator()(const ex& e) override {
    const ex x = e.map(*this);
    Trig f;
    if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(x)) f = Trig::Sin;
    else if (GiNaC::is_the_function<GiNaC::cos_SERIAL>(x)) f = Trig::Cos;
    else if (GiNaC::is_the_function<GiNaC::tan_SERIAL>(x)) f = Trig::Tan;
    else return x;
    const ex arg = x.op(0);
    const ex expanded = arg.expand();
    const ex k = expanded.coeff(GiNaC::Pi, 1);
    long quarter = 0;  // arg = r + quarter * pi/2
    ex r = arg;
    if (is_a<numeric>(k) && ex_to<numeric>(k).is_rational() && !k.is_zero() &&
        (expanded.coeff(GiNaC::Pi, 0) + k * GiNaC::Pi - expanded).expand().is_zero()) {
      const numeric twice = ex_to<numeric>(k) * 2;
      if (twice.is_integer()) {
        quarter = ((twice.to_long() % 4) + 4) % 4;
        r = expanded.coeff(GiNaC::Pi, 0);
      }
    }
    if (f == Trig::Tan) {
      if (quarter % 2 == 1) return x;  // tan(r + pi/2) = -1/tan(r): left as it is
      return with_parity(Trig::Tan, r);
    }
    // sin(r + q pi/2) and cos(r + q pi/2) by quarter turns
    static const Trig kSinBy[4] = {Trig::Sin, Trig::Cos, Trig::Sin, Trig::Cos};
    static const int kSinSign[4] = {1, 1, -1, -1};
    static const Trig kCosBy[4] = {Trig::Cos, Trig::Sin, Trig::Cos, Trig::Sin};
    static const int kCosSign[4] = {1, -1, -1, 1};
    const Trig g = f == Trig::Sin ? kSinBy[quarter] : kCosBy[quarter];
    const int sign = f == Trig::Sin ? kSinSign[quarter] : kCosSign[quarter];
    return sign * with_parity(g, r);
  }
};

std::string default_text(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

std::string text_of(const ex& e);

bool needs_parentheses_as_factor(const ex& e) {
  if (is_a<GiNaC::add>(e)) return true;
  if (is_a<numeric>(e)) return leading_negative(e) || !ex_to<numeric>(e).is_integer();
  return false;
}

std::string factor_text(const ex& e) {
  const std::string s = text_of(e);
  return needs_parentheses_as_factor(e) || is_a<GiNaC::mul>(e) ? "(" + s + ")" : s;
}

/// b^p for p != 1 (p = 1/2: sqrt).
std::string power_text(const ex& base, const ex& p) {
  if (p.is_equal(GiNaC::numeric(1, 2))) return "sqrt(" + text_of(base) + ")";
  if (p.is_equal(1)) return factor_text(base);
  std::string b = text_of(base);
  if (is_a<GiNaC::add>(base) || is_a<GiNaC::mul>(base) || is_a<GiNaC::power>(base) ||
      (is_a<numeric>(base) && (leading_negative(base) || !ex_to<numeric>(base).is_integer())))
    b = "(" + b + ")";
  std::string x = text_of(p);
  if (!(is_a<GiNaC::symbol>(p) || (is_a<numeric>(p) && ex_to<numeric>(p).is_pos_integer()))) x = "(" + x + ")";
  return b + "^" + x;
}

/// A product (or a lone power) as numerator/denominator; `e` is not negative (the caller took the sign).
std::string product_text(const ex& e) {
  std::vector<ex> factors;
  if (is_a<GiNaC::mul>(e))
    for (size_t i = 0; i < e.nops(); ++i) factors.push_back(e.op(i));
  else factors.push_back(e);
  numeric c = 1;
  std::vector<std::string> num, den;
  for (const ex& f : factors) {
    if (is_a<numeric>(f)) {
      c *= ex_to<numeric>(f);
    } else if (is_a<GiNaC::power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_real() &&
               ex_to<numeric>(f.op(1)) < 0) {
      den.push_back(power_text(f.op(0), -f.op(1)));
    } else if (is_a<GiNaC::power>(f)) {
      num.push_back(power_text(f.op(0), f.op(1)));
    } else {
      num.push_back(factor_text(f));
    }
  }
  std::sort(num.begin(), num.end());  // an order of its own (see the sums in text_of)
  std::sort(den.begin(), den.end());
  std::string lead;
  if (c.is_rational()) {
    if (!c.numer().is_equal(1) || num.empty()) lead = default_text(c.numer());
    if (!c.denom().is_equal(1)) den.insert(den.begin(), default_text(c.denom()));
  } else if (!c.is_equal(1) || num.empty()) {
    lead = default_text(c);
  }
  if (!lead.empty()) num.insert(num.begin(), lead);
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : "*") + x;
    return s;
  };
  std::string s = join(num);
  if (!den.empty()) s += "/" + (den.size() > 1 ? "(" + join(den) + ")" : den[0]);
  return s;
}

std::string text_of(const ex& e) {
  if (is_a<numeric>(e)) {
    const numeric& n = ex_to<numeric>(e);
    if (n.is_real() && n < 0) return "-" + text_of(-e);
    if (n.is_rational() && !n.is_integer()) return default_text(n.numer()) + "/" + default_text(n.denom());
    return default_text(e);
  }
  if (is_a<GiNaC::constant>(e)) return e.is_equal(GiNaC::Pi) ? "pi" : default_text(e);
  if (is_a<GiNaC::symbol>(e)) return ex_to<GiNaC::symbol>(e).get_name();
  if (is_a<GiNaC::add>(e)) {
    // GiNaC's order of terms and factors compares type_info objects, which differ from run to run
    // (address-space randomisation): the text orders them itself, by their text, a positive term
    // first ("pi/2 - x", not "-x + pi/2"), so that the same expression always prints the same.
    std::vector<std::pair<bool, std::string>> terms;  // (negative, text without the sign)
    for (size_t i = 0; i < e.nops(); ++i) {
      const bool neg = leading_negative(e.op(i));
      terms.emplace_back(neg, text_of(neg ? ex(-e.op(i)) : e.op(i)));
    }
    std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    std::stable_partition(terms.begin(), terms.end(), [](const auto& t) { return !t.first; });
    std::string s;
    for (const auto& [neg, body] : terms) s += s.empty() ? (neg ? "-" : "") + body : (neg ? " - " : " + ") + body;
    return s;
  }
  if (is_a<GiNaC::mul>(e) || is_a<GiNaC::power>(e)) {
    if (leading_negative(e)) return "-" + product_text(-e);
    return product_text(e);
  }
  if (is_a<GiNaC::function>(e)) {
    std::string s = ex_to<GiNaC::function>(e).get_name() + "(";
    for (size_t i = 0; i < e.nops(); ++i) s += (i ? ", " : "") + text_of(e.op(i));
    return s + ")";
  }
  return default_text(e);
}

}  // namespace

ex simplify_angles(const ex& e) {
  AngleMap m;
  return m(e);
}

ex readable(const ex& e) {
  // expanded: a sum of monomials is one form whatever order GiNaC keeps internally (factored forms,
  // collect_common_factors and normal, depend on it and would print differently from run to run)
  return simplify_angles(simplify_angles(e).expand());
}

std::string file_syntax(const ex& e) { return text_of(e); }

}  // namespace loopdyn
