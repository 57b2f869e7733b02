#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (ctest:
# format_check). Fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
# Formatting differs between clang-format releases: the check runs with Debian 12's (14) and skips
# (exit 77) with others, or outside a git checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
readonly kSkip=77 kVersion=14
if ! command -v clang-format > /dev/null; then
  echo "check-format: no clang-format here (scripts/install-deps.sh installs it): skipped" >&2
  exit $kSkip
fi
version=$(clang-format --version | sed -n 's/.*version \([0-9]*\)\..*/\1/p')
if [ "$version" != "$kVersion" ]; then
  echo "check-format: clang-format $version formats differently from $kVersion (Debian 12): skipped" >&2
  exit $kSkip
fi
if ! files=$(git ls-files '*.cpp' '*.hpp' '*.h' 2> /dev/null); then
  echo "check-format: not a git checkout: skipped" >&2
  exit $kSkip
fi
# shellcheck disable=SC2086 # one file name per word; no file name here has blanks
if ! clang-format --dry-run -Werror $files; then
  echo "check-format: the files above are not formatted; run: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i" >&2
  exit 1
fi
echo "check-format: $(wc -w <<< "$files") files formatted"
