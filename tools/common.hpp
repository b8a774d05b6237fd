#pragma once
// Shared by the tools: parsing of "a,b,c" triples, error reporting, progress on a terminal.
#include <bsolid/types.hpp>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace bsolid::tools {

/// Parses "a,b,c" into three positive integers; throws std::invalid_argument naming `what`.
std::array<int, 3> parse_triple(const std::string& text, const std::string& what);

/// Parses "X,Y,Z" into a non-zero direction for `what` (--line-of-action, --axis); throws
/// std::invalid_argument.
bsolid::Vector parse_direction(const std::string& text,
                               const std::string& what = "--line-of-action");

/// Checks for CLI11's Option::check: "" when `text` is a finite number > 0 (>= 0), else what is
/// wrong (CLI11's own PositiveNumber accepts NaN and prints the whole double range).
std::string check_positive(const std::string& text);
std::string check_non_negative(const std::string& text);
/// For a path option: "" names no file, so it is a usage error (an empty --save-contours or --csv
/// was taken for "not given", and nothing said so).
inline std::string check_path(const std::string& text) {
  return text.empty() ? "an empty path names no file" : "";
}
/// A check like check_positive with an upper bound: physical quantities (a density of 1e308
/// g/cm^3) that would overflow the measures downstream are refused, naming the range.
std::function<std::string(const std::string&)> check_positive_at_most(double most);
/// For a seed read as an unsigned integer: CLI11 would read "-1" as 2^64 - 1.
std::string check_whole_non_negative(const std::string& text);

/// Parses "a,b,..." into exactly `n` finite numbers; throws std::invalid_argument naming `what`
/// and `form` (e.g. "W,H").
std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& what,
                                  const std::string& form);

/// Parses "--size W,H" into whole pixel counts in 16..8192; throws std::invalid_argument.
std::array<int, 2> parse_size(const std::string& text);

/// "A,B,C" as names (empty parts skipped), e.g. --bodies tibia_r,calcn_r.
std::vector<std::string> split_names(const std::string& text);

/// `items` joined by `separator` (for --help lists: join(io::output_extensions(), " ")).
std::string join(const std::vector<std::string>& items, const std::string& separator);

/// Exit codes, one rule for every tool (README.md "Exit codes and limits"), decided here:
/// parse_command_line and run_tool map what went wrong to its code, and a tool only throws.
///  - kExitUsage (2): the command line is at fault: an unknown or misused flag, a missing argument,
///    a malformed or out-of-range value, flags that clash or need another, a flag that does not
///    apply to this input. CLI11's errors, std::invalid_argument (which the parsers here and the
///    tools' own checks throw) and bsolid::OptionError (the library's word for an option that does
///    not apply to the input).
///  - kExitData (1): the data is at fault or the run failed: any other exception (bad input, a
///    limit passed, out of memory, a failed write).
///  - kExitPartial (3): some of the work was refused and the rest written (bsfit --labels); a
///    tool returns it itself.
inline constexpr int kExitData = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitPartial = 3;

/// One line for --help footers: the rule above in words.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success, 1 bad data or a failed run, 2 usage error (a flag misused, malformed "
    "or not applying to this input)";

/// Parses the command line with CLI11. Returns nothing when the tool should run; 0 after --help
/// or --version; kExitUsage after printing "TOOL: usage error: ..." on stderr.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* tool);

/// Runs body() and returns its code; on an exception prints "TOOL: usage error: ... (see TOOL
/// --help)" and returns kExitUsage, or "TOOL: error: ..." and kExitData, by the rule above.
int run_tool(const char* tool, const std::function<int()>& body);

/// True when stderr is a terminal (progress lines go there only then).
bool stderr_is_terminal();

/// A one-line progress message on stderr, overwritten by the next; only on a terminal, and not
/// after -q (--quiet, which parse_command_line notes for every tool that has it).
void progress(const std::string& message);
void progress_done();

}  // namespace bsolid::tools
