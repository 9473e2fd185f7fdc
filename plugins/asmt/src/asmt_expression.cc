// The expressions of an .asmt file's motions and limits (asmt_expression.h): a recursive
// descent over the text, evaluated as it is read.
#include "asmt_expression.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace constraint::asmt_internal {
namespace {

constexpr double kPi = std::numbers::pi;

// Why an expression cannot be evaluated; caught in Evaluate.
class ExpressionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Expression {
 public:
  Expression(std::string_view text, double time) : s_(text), time_(time) {}

  /// The value, or nothing with why() set.
  std::optional<double> Evaluate() {
    try {
      const double v = Sum();
      Skip();
      if (i_ != s_.size()) return Error(fmt::format("unexpected '{}'", s_.substr(i_, 1)));
      if (!std::isfinite(v)) return Error("the value is not finite");
      return v;
    } catch (const ExpressionError& e) {
      why_ = e.what();
      return std::nullopt;
    }
  }
  const std::string& why() const { return why_; }

 private:
  std::optional<double> Error(std::string message) {
    why_ = std::move(message);
    return std::nullopt;
  }
  [[noreturn]] void Throw(const std::string& message) { throw ExpressionError(message); }
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Eat(char c) {
    Skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void Enter() {
    if (++depth_ > 100) Throw("nested too deep");
  }
  double Sum() {
    Enter();
    double v = Product();
    for (;;) {
      if (Eat('+'))
        v += Product();
      else if (Eat('-'))
        v -= Product();
      else
        break;
    }
    --depth_;
    return v;
  }
  double Product() {
    double v = Unary();
    for (;;) {
      Skip();
      if (i_ + 1 < s_.size() && s_[i_] == '*' && s_[i_ + 1] == '*') break;  // a power
      if (Eat('*'))
        v *= Unary();
      else if (Eat('/'))
        v /= Unary();
      else
        break;
    }
    return v;
  }
  double Unary() {
    Enter();
    double v;
    if (Eat('-'))
      v = -Unary();
    else if (Eat('+'))
      v = Unary();
    else
      v = Power();
    --depth_;
    return v;
  }
  double Power() {
    const double base = Primary();
    Skip();
    if (Eat('^')) return std::pow(base, Unary());
    if (i_ + 1 < s_.size() && s_[i_] == '*' && s_[i_ + 1] == '*') {
      i_ += 2;
      return std::pow(base, Unary());
    }
    return base;
  }
  double Primary() {
    Skip();
    if (i_ >= s_.size()) Throw("the expression ends too early");
    const char c = s_[i_];
    if (c == '(') {
      ++i_;
      const double v = Sum();
      if (!Eat(')')) Throw("missing ')'");
      return v;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t b = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
        ++i_;
      const std::string name(s_.substr(b, i_ - b));
      if (Eat('(')) {
        std::vector<double> args{Sum()};
        while (Eat(',')) args.push_back(Sum());
        if (!Eat(')')) Throw("missing ')'");
        return Call(name, args);
      }
      if (name == "pi") return kPi;
      if (name == "time") return time_;
      Throw(fmt::format("unknown name '{}'", name));
    }
    Throw(fmt::format("unexpected '{}'", s_.substr(i_, 1)));
  }
  double Number() {
    const size_t b = i_;
    auto digits = [&] {
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    };
    digits();
    if (i_ < s_.size() && s_[i_] == '.') ++i_, digits();
    std::string text(s_.substr(b, i_ - b));
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E' || s_[i_] == 'd' || s_[i_] == 'D')) {
      size_t j = i_ + 1;
      if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
      if (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) {
        text += 'e';
        text += s_.substr(i_ + 1, j - i_ - 1);
        i_ = j;
        const size_t e = i_;
        digits();
        text += s_.substr(e, i_ - e);
      } else if (s_[i_] == 'd' || s_[i_] == 'D') {
        ++i_;  // "2.0d": a double literal
      }
    }
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      Throw(fmt::format("bad number '{}'", text));
    }
    return v;
  }
  double Call(const std::string& f, const std::vector<double>& a) {
    auto one = [&](double (*fn)(double)) {
      if (a.size() != 1) Throw(fmt::format("{}: expected 1 argument", f));
      return fn(a[0]);
    };
    if (f == "sin") return one(std::sin);
    if (f == "cos") return one(std::cos);
    if (f == "tan") return one(std::tan);
    if (f == "asin" || f == "arcsin") return one(std::asin);
    if (f == "acos" || f == "arccos") return one(std::acos);
    if (f == "atan" || f == "arctan") return one(std::atan);
    if (f == "sqrt") return one(std::sqrt);
    if (f == "exp") return one(std::exp);
    if (f == "ln" || f == "log") return one(std::log);
    if (f == "log10") return one(std::log10);
    if (f == "abs") return one(std::fabs);
    if (f == "atan2" && a.size() == 2) return std::atan2(a[0], a[1]);
    if (f == "pow" && a.size() == 2) return std::pow(a[0], a[1]);
    Throw(fmt::format("unknown function '{}'", f));
  }

  std::string_view s_;
  double time_;
  size_t i_ = 0;
  int depth_ = 0;
  std::string why_;
};


}  // namespace

std::optional<double> EvaluateExpression(std::string_view text, double time, std::string* why) {
  Expression e(text, time);
  const std::optional<double> value = e.Evaluate();
  if (!value) *why = e.why();
  return value;
}

}  // namespace constraint::asmt_internal
