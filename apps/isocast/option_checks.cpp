#include "option_checks.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <regex>
#include <vector>

#include "isocast/error.h"

namespace isocast::cli {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

// Accepts a value in [lo, hi] (above lo when `above`), an integer when `integer`. `wanted`
// finishes "give ..." in the message; `shown` is the help's text after the type.
CLI::Option* check(CLI::Option* option, bool integer, double lo, double hi, bool above,
                   const std::string& wanted, const std::string& shown) {
  const std::string name = option->get_name();
  return option->check(CLI::Validator(
      [=](std::string& text) {
        // Read as CLI11 then converts it, so that what passes here converts.
        double v = 0;
        bool read = false;
        if (integer) {
          std::int64_t i = 0;
          read = CLI::detail::lexical_cast(text, i);
          v = double(i);
        } else {
          read = CLI::detail::lexical_cast(text, v) && std::isfinite(v);
        }
        const bool ok = read && (above ? v > lo : v >= lo) && v <= hi;
        if (!ok) throw InputError(name + " '" + text + "': give " + wanted);
        return std::string();
      },
      shown));
}

std::string range_text(double lo, double hi) {
  return number_text(lo) + ".." + number_text(hi);
}

// "a, b or c".
std::string alternatives(const std::string& comma_separated) {
  std::string out = comma_separated;
  for (std::size_t p = 0; (p = out.find(',', p)) != std::string::npos; p += 2)
    out.replace(p, 1, ", ");
  const std::size_t last = out.rfind(", ");
  return last == std::string::npos ? out : out.replace(last, 2, " or ");
}

// What an option of CLI11's type name ("INT", "FLOAT", "TEXT") takes.
std::string expected(const CLI::App& app, const std::string& option) {
  for (const CLI::App* a : app.get_subcommands())
    if (const CLI::Option* o = a->get_option_no_throw(option)) {
      const std::string type = o->get_type_name();
      return type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0 ? "an integer" : "a number";
    }
  return "a value";
}

}  // namespace

CLI::Option* number_in(CLI::Option* option, double lo, double hi) {
  return check(option, false, lo, hi, false, "a number in " + range_text(lo, hi),
               range_text(lo, hi));
}

CLI::Option* integer_in(CLI::Option* option, double lo, double hi) {
  return check(option, true, lo, hi, false, "an integer in " + range_text(lo, hi),
               range_text(lo, hi));
}

CLI::Option* positive_number(CLI::Option* option) {
  return check(option, false, 0, kNone, true, "a positive number", "POSITIVE");
}

CLI::Option* positive_integer(CLI::Option* option) {
  return check(option, true, 0, kNone, true, "a positive integer", "POSITIVE");
}

CLI::Option* non_negative_integer(CLI::Option* option) {
  return check(option, true, 0, kNone, false, "an integer of 0 or more", "NONNEGATIVE");
}

std::string parse_error_text(const CLI::App& app, const CLI::ParseError& error) {
  const std::string text = error.what();
  std::smatch m;
  // CLI11 2.1's texts.
  static const std::regex not_in(R"(^(\S+): (.*) not in \{(.*)\}$)"),
      not_converted(R"(^Could not convert: (\S+) = (.*)$)"),
      missing(R"(^(\S+): \d+ required \S+ missing$)"),
      repeated(R"(^(\S+): At Most 1 required but received \d+$)");
  if (std::regex_match(text, m, not_in))
    return m[1].str() + " '" + m[2].str() + "': give " + alternatives(m[3].str());
  if (std::regex_match(text, m, not_converted))
    return m[1].str() + " '" + m[2].str() + "': give " + expected(app, m[1].str());
  if (std::regex_match(text, m, missing)) return m[1].str() + " needs a value";
  if (std::regex_match(text, m, repeated)) return m[1].str() + " is given more than once";
  if (!dynamic_cast<const CLI::ExtrasError*>(&error)) return text;
  const std::vector<std::string> extra = app.remaining(true);
  const std::vector<CLI::App*> sub = app.get_subcommands();
  const std::string help =
      "isocast " + (sub.empty() ? std::string() : sub.front()->get_name() + " ") + "--help";
  if (extra.empty()) return text + "; see " + help;
  const std::string& first = extra.front();
  return (first.rfind('-', 0) == 0 ? "unknown option " + first
                                   : "unexpected argument '" + first + "'") +
         "; " + help + " lists the options";
}

}  // namespace isocast::cli
