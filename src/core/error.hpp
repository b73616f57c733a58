// The project's exception types. Every failure a user can cause raises one of these with a
// message that names the file (where there is one), the problem and what to do about it.
#pragma once
#include <stdexcept>
#include <string>

namespace rvmedial {

// Base of all rvmedial errors; `what()` is meant for the user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input (a file, or the data in it) cannot be used: missing, unreadable, empty label...
class InputError : public Error {
 public:
  using Error::Error;
};

// A parameter or command-line value is out of range or inconsistent.
class ParameterError : public Error {
 public:
  using Error::Error;
};

// An output could not be written.
class OutputError : public Error {
 public:
  using Error::Error;
};

// A promise of ours broke (e.g. a piece that cannot be made a disk): a bug to report, exit
// code 70, never a silent result.
class InternalError : public Error {
 public:
  using Error::Error;
};

// The caller stopped the computation (Ctrl-C in Python, a progress callback that raised): it
// ends the whole call, not one phase; the files written so far stay (each one whole).
class Cancelled : public Error {
 public:
  using Error::Error;
};

// Re-raises `e` with `context` (usually the input file) in front of its message, keeping
// its type, so that stage errors, which do not know file names, still name the file.
[[noreturn]] inline void rethrow_with_context(const Error& e, const std::string& context) {
  const std::string msg = context + ": " + e.what();
  if (dynamic_cast<const InputError*>(&e)) throw InputError(msg);
  if (dynamic_cast<const ParameterError*>(&e)) throw ParameterError(msg);
  if (dynamic_cast<const OutputError*>(&e)) throw OutputError(msg);
  if (dynamic_cast<const InternalError*>(&e)) throw InternalError(msg);
  if (dynamic_cast<const Cancelled*>(&e)) throw Cancelled(msg);
  throw Error(msg);
}

}  // namespace rvmedial
