// Shared by the fuzz targets: a finding is reported by aborting with a message,
// which libFuzzer records as a crash and saves the input for.
#pragma once

#include <cxxabi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <typeinfo>

namespace dca::fuzz {

inline std::string type_name(const std::type_info& t) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(abi::__cxa_demangle(t.name(), nullptr, nullptr, &status),
                                           std::free);
  return status == 0 && d ? d.get() : t.name();
}

[[noreturn]] inline void finding(const std::string& where, const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING in %s: %s\n", where.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Runs f; any exception other than the documented ones (which f catches) is a finding.
template <class F>
void expect_only_documented(const char* where, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    finding(where, "undocumented exception " + type_name(typeid(e)) + ": " + e.what());
  } catch (...) {
    finding(where, "an exception not derived from std::exception");
  }
}

}  // namespace dca::fuzz
