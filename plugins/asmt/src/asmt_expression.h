// The expressions of an .asmt file's motions and limits ("2.0d*pi*time",
// "30.0*pi/180.0"). Private to the plugin.
#ifndef CONSTRAINT_ASMT_SRC_ASMT_EXPRESSION_H_
#define CONSTRAINT_ASMT_SRC_ASMT_EXPRESSION_H_

#include <optional>
#include <string>
#include <string_view>

namespace constraint::asmt_internal {

// The value of `text` at `time`: + − * / ^ (or **), parentheses, pi, time, and sin, cos,
// tan, asin, acos, atan (also arcsin…), sqrt, exp, ln (log), log10, abs, atan2, pow.
// Numbers may carry Smalltalk's "d" (double) suffix or exponent letter. Nothing, with
// `*why` set, for an expression it cannot evaluate or whose value is not finite.
std::optional<double> EvaluateExpression(std::string_view text, double time, std::string* why);

}  // namespace constraint::asmt_internal

#endif  // CONSTRAINT_ASMT_SRC_ASMT_EXPRESSION_H_
