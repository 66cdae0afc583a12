#pragma once
// Shared pieces of the command line: exit codes (DESIGN.md), error mapping, output helpers.

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "world/scenario.hpp"

namespace morphnav::cli {

enum ExitCode : int {
  kExitOk = 0,           ///< done
  kExitFailed = 1,       ///< the mission or query failed (goal not reached, no path)
  kExitBadInput = 2,     ///< usage, config, scenario, file
  kExitRuntimeFault = 3  ///< link lost, internal error
};

/// Bad user input that is not a config file (e.g. a malformed --from argument).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs a subcommand body and maps exceptions to exit codes with a message on stderr:
/// core::ConfigError / InputError -> 2, anything else -> 3.
int runGuarded(const std::function<int()>& body);

/// Prints a JSON document on stdout (one line per document).
void printJson(const nlohmann::json& doc);

/// A small fixed-width table for people.
class Table {
 public:
  explicit Table(std::vector<std::string> header);
  void row(std::vector<std::string> cells);
  void print(std::ostream& os) const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// Parses "x,y" or "x,y,z" (exactly `n` finite numbers) for option `option`; throws InputError.
std::vector<double> parseNumbers(const std::string& text, std::size_t n, const std::string& option);

/// Loads a scenario given as a builtin name or a path; every input problem becomes a
/// core::ConfigError or InputError (exit code 2).
world::Scenario loadScenarioArg(const std::string& name_or_path);

/// A CLI11 check for seeds and counts: decimal digits only, as the YAML files read them (no sign,
/// no hexadecimal, no exponent), within 64 bits.
CLI::Validator decimalUnsigned();

/// Fixed-point formatting helper ("%.{digits}f").
std::string fmt(double v, int digits = 2);

}  // namespace morphnav::cli
