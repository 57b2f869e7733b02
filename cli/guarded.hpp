#pragma once
// How every `afford` subcommand turns its errors into exit codes: bad arguments (invalid_argument)
// exit 64, unusable inputs (the given error types: a bad model, map, file) exit 78, an output that
// cannot be written (files::FileError: a device, a link, a full disk) exits 73, each with the
// command and the message on stderr. Anything else propagates to main (exit 1).
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>

#include <afford/core/exit_codes.hpp>
#include <afford/core/files.hpp>

namespace afford::cli {

template <class... InputErrors>
int guarded(const char* command, const std::function<int()>& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitUsage;
  } catch (const files::FileError& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitCantCreate;
  } catch (const std::exception& e) {
    if (!(... || (dynamic_cast<const InputErrors*>(&e) != nullptr))) throw;
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitConfig;
  }
}

}  // namespace afford::cli
