#pragma once
// Process exit codes of every afford executable, after BSD sysexits.h so that scripts and the
// scenario launcher can tell what went wrong (documented in docs/runtime.md).
namespace afford {
inline constexpr int kExitOk = 0;       ///< finished, or stopped by SIGINT/SIGTERM cleanly
inline constexpr int kExitFailure = 1;  ///< the component reported a runtime error
inline constexpr int kExitUsage = 64;   ///< bad command line (EX_USAGE)
inline constexpr int kExitUnavailable =
    69;  ///< DDS could not start, or a needed peer is absent (EX_UNAVAILABLE)
inline constexpr int kExitSoftware = 70;  ///< internal error: an unexpected exception (EX_SOFTWARE)
inline constexpr int kExitCantCreate = 73;  ///< an output file cannot be written (EX_CANTCREAT)
inline constexpr int kExitConfig = 78;      ///< bad parameters or configuration file (EX_CONFIG)
}  // namespace afford
