// biomesh3d's options, named once: the table in options.cxx gives each option the commands that
// take it, whether it takes a value, the Core range of a numeric value (param_ranges.h: the
// range the parameter struct's validate(), the VTK filters and the XML domains use) and its help.
// The usage text, the options each command accepts and the range checks are read from it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "param_ranges.h"

namespace cli
{
/// A failure that ends the command: the message printed and the exit code (2: a usage error).
struct Failure
{
  std::string message;
  int code;
};

[[noreturn]] void fail(const std::string& msg, int code = 1);

/// The commands, as bits of OptionSpec::commands.
enum Command : unsigned
{
  Tet = 1u << 0,
  Surface = 1u << 1,
  Quality = 1u << 2,
  Improve = 1u << 3,
  Refine = 1u << 4,
  Export = 1u << 5,
  Hex = 1u << 6,
  Phantom = 1u << 7,
  AllCommands = (1u << 8) - 1
};

/// Whether an option takes a value: none (a switch), one, or one when the next argument is a
/// number (--remesh [EDGE]).
enum class Takes
{
  Nothing,
  Value,
  OptionalNumber
};

struct OptionSpec
{
  const char* name;
  unsigned commands; ///< Command bits
  Takes takes;
  const char* metavar; ///< the value as the usage shows it ("" for a switch)
  const char* help;
  /// The Core range checked_number() checks the value against (the parameter the option sets),
  /// and the range as the usage states it, with its unit; it contains core->text() (a test
  /// checks). Null when the command checks the value itself (against the right Core range).
  const biomesh::ParamRange* core = nullptr;
  const char* range = nullptr;
};

/// Every option, in the order the usage lists them.
const std::vector<OptionSpec>& option_table();

/// The table's entry for `name` (which must be in it).
const OptionSpec& option(const std::string& name);

/// The usage text, generated from the table.
std::string usage_text();

struct Args
{
  std::string command;
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;
  bool has(const std::string& k) const { return options.count(k) > 0; }
  std::string get(const std::string& k, const std::string& def = "") const
  {
    auto it = options.find(k);
    return it == options.end() || it->second.empty() ? def : it->second.back();
  }
};

/// The arguments of `argv[1]`'s command; fails (exit code 2) on an option the command does not
/// take or a missing value.
Args parse(int argc, char** argv);

double to_double(const std::string& s, const std::string& what);
int to_int(const std::string& s, const std::string& what);
std::vector<double> to_list(const std::string& s, const std::string& what);

/// A numeric option's value when given: "OPT must be RANGE, got V" (exit code 2) when the
/// table's Core range refuses it.
std::optional<double> checked_number(const Args& a, const std::string& opt);

/// Fails with "WHAT must be RANGE, got V" (exit code 2) unless `v` lies in Core's `range`.
void check_option(const std::string& what, const biomesh::ParamRange& range, double v);

/// The comma-separated values `s` of `opt`, each checked against the table's range of `opt`
/// (as checked_number() checks one value).
std::vector<double> checked_list(const std::string& s, const std::string& opt);

/// checked_list() of labels: each also a whole number.
std::vector<int> checked_labels(const std::string& s, const std::string& opt);
} // namespace cli
