#pragma once
// How every `afford` subcommand turns its errors into exit codes: bad arguments (invalid_argument)
// exit 64, unusable inputs (the given error types: a bad model, map, file) exit 78, an output that
// cannot be written (files::FileError: a device, a link, a full disk) exits 73, memory exhausted
// exits 1 saying so, each with the command and the message on stderr. Anything else propagates to
// main (exit 1).
#include <cstdio>
#include <exception>
#include <functional>
#include <new>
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
  } catch (const std::bad_alloc&) {
    // An input that asks for more memory than there is (a header's sizes): say so, not the type.
    std::fprintf(stderr, "%s: out of memory: the input asks for more than this machine can hold\n",
                 command);
    return kExitFailure;
  } catch (const std::exception& e) {
    if (!(... || (dynamic_cast<const InputErrors*>(&e) != nullptr))) throw;
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitConfig;
  }
}

}  // namespace afford::cli
