#pragma once
// The main of every bench program that reads files or flags: the benchmark's body, with an
// exception it lets out (a mission file that does not open, a value a model refuses) reported on
// one line that names the program, and exit code 2, instead of std::terminate's abort.

#include <cstdio>
#include <exception>

namespace riskplan::bench {

/// Runs body() and returns its exit code; an exception becomes "<program>: <what>" on stderr and
/// exit code 2.
template <class Body>
int guarded_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
}

}  // namespace riskplan::bench
