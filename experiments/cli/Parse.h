// Small parsing helpers shared by the btit subcommands. Every failure throws InputError that
// names the option and the offending value.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "experiments/cli/Commands.h"

namespace btit::cli {

/// The value following args[k] (advancing k); throws when the option has no value.
const std::string& requireValue(const Args& args, std::size_t& k, const std::string& option);
/// A finite double; throws naming the option and the text.
double parseDouble(const std::string& text, const std::string& option);
/// A long integer in [lowest, highest]; throws naming the option and the text.
long parseInteger(const std::string& text, const std::string& option, long lowest, long highest);
/// Comma-separated finite doubles, exactly `expected` of them (any number when expected < 0).
Eigen::VectorXd parseVector(const std::string& text, const std::string& option, int expected);
/// Shortest text that reads back as exactly the same double (full precision), JSON-safe.
std::string formatDouble(double value);

}  // namespace btit::cli
