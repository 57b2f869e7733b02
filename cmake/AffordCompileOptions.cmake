# Warnings are errors on our own code only; generated code and third-party headers are not ours to fix.
function(afford_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  # GCC 12's -Wmaybe-uninitialized is wrong under -fsanitize=address (std::regex's automaton, in
  # libstdc++'s own headers); the sanitizer itself checks what the warning guesses at.
  if(AFFORD_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

# libFuzzer targets (tests/fuzz, scripts/fuzz-nightly.sh): clang only, with AddressSanitizer and
# UndefinedBehaviorSanitizer unless AFFORD_SANITIZE says otherwise.
option(AFFORD_FUZZ "Build the libFuzzer targets (clang: -DCMAKE_CXX_COMPILER=clang++-14)" OFF)
if(AFFORD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AFFORD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Sanitizers on every target (ours and the generated code; docs/testing.md "Sanitizers"):
# -DAFFORD_SANITIZE=address,undefined. A report aborts the process (no recovery), so a test whose
# process reports fails. Use a build folder of its own (build-asan): the flags change every object.
set(AFFORD_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(AFFORD_FUZZ AND NOT AFFORD_SANITIZE)
  set(AFFORD_SANITIZE address,undefined)
endif()
if(AFFORD_SANITIZE)
  add_compile_options(-fsanitize=${AFFORD_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${AFFORD_SANITIZE})
  # Under ASan, Eigen stops trusting glibc's 16-byte-aligned malloc and offsets its blocks by hand;
  # PCL (not instrumented, built the usual way) then frees such a block with free(): ASan reports
  # "free on address which was not malloc()-ed" in pcl::RangeImage. Keep the layout the libraries
  # were built with.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # Instrumented code runs several times slower (ASan+UBSan: 2-5x in the IK and perception tests):
  # time budgets that stand for an amount of compute (the IK's: ik::effective_budget_s) grow by
  # this factor, and the tests' waits by AFFORD_TEST_TIME_SCALE (tests/CMakeLists.txt).
  set(AFFORD_BUILD_SLOWDOWN 4)
  add_compile_definitions(AFFORD_BUILD_SLOWDOWN=${AFFORD_BUILD_SLOWDOWN})
else()
  set(AFFORD_BUILD_SLOWDOWN 1)
endif()
