#pragma once
// The error types of granfd. Every message is one line: where (file, dataset or key), what was
// wrong, and the value received, e.g.
//   scene.toml: [restitution] AB = 1.3 is outside [0, 1]
//   run.h5: /particles/all/position/value is missing
// `main` maps each type to a process exit code (ExitCode).
#include <cstdio>
#include <stdexcept>
#include <string>

namespace granfd {

/// Process exit codes of the `granfd` command line.
enum class ExitCode : int {
  ok = 0,
  bad_usage = 2,   ///< bad command-line option or parameter (InputError)
  bad_file = 3,    ///< bad or unsupported input file (FormatError)
  failed_run = 4,  ///< a run or analysis that failed on valid input (StateError)
};

/// Base of all granfd errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  [[nodiscard]] virtual ExitCode exit_code() const noexcept { return ExitCode::failed_run; }
};

/// A bad parameter: a scene key, a command-line option, an argument out of range.
class InputError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::bad_usage; }
};

/// A bad, truncated or unsupported file, or a dataset in it that breaks the file contract.
class FormatError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::bad_file; }
};

/// A run that cannot go on: an inconsistent state reached from valid input.
class StateError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::failed_run; }
};

/// Writing to the disk failed (disk full, file size limit, I/O error); the message carries the
/// system's reason. A StateError (exit 4), and its own type so that the trajectory writer can
/// abandon its file on it alone.
class WriteError : public StateError {
 public:
  using StateError::StateError;
};

/// How messages name an option: as the front end in use spells it. The library's own spelling is
/// the member name (ReaderOptions::dt: "option dt"); granfd's command line sets command_line
/// ("--dt"), a Python binding keyword ("dt=").
enum class OptionSpelling { library, command_line, keyword };
inline OptionSpelling& option_spelling() {
  static OptionSpelling spelling = OptionSpelling::library;
  return spelling;
}
/// `name` as the command line spells it after "--" ("max-lag", "species-map").
[[nodiscard]] inline std::string option_name(const std::string& name) {
  std::string member = name;
  for (char& c : member)
    if (c == '-') c = '_';
  switch (option_spelling()) {
    case OptionSpelling::command_line:
      return "--" + name;
    case OptionSpelling::keyword:
      return member + "=";
    case OptionSpelling::library:
      break;
  }
  return "option " + member;
}

/// A message as one line: control characters (a newline in a file, group or species name)
/// written as escapes (\n, \t, \x1b), so that no name can split a message or forge a line.
[[nodiscard]] inline std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4U];
      out += hex[u & 15U];
    }
  }
  return out;
}

/// A number as a message shows it: shortest round-trip-ish form (%.10g), "nan", "inf".
[[nodiscard]] inline std::string number_text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

/// A number to 3 significant digits, for warnings and verdicts ("0.375", "1.2e+03").
[[nodiscard]] inline std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

}  // namespace granfd
