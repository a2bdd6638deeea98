// Bad options, said as the CLI's own errors are: "--zoom '0': give a number in 0.01..1000", the
// option, the value as given, what it may be, once. (CLI11's Range and PositiveNumber print
// their bounds with every digit, DBL_MAX's 309 of them.)
#pragma once

#include <CLI/CLI.hpp>

namespace isocast::cli {

// Range checks: a failure throws InputError out of the parse; bounds as number_text() prints.
CLI::Option* number_in(CLI::Option* option, double lo, double hi);  // lo..hi
CLI::Option* integer_in(CLI::Option* option, double lo, double hi);
CLI::Option* positive_number(CLI::Option* option);  // > 0
CLI::Option* positive_integer(CLI::Option* option);
CLI::Option* non_negative_integer(CLI::Option* option);

// The message for one of CLI11's own parse errors, in the same form: an unknown option names
// itself and the subcommand's help; a value outside a CLI::IsMember set is quoted and the
// choices follow; one that does not convert says what was expected.
std::string parse_error_text(const CLI::App& app, const CLI::ParseError& error);

}  // namespace isocast::cli
