# Sourced by shell tests: test_data FILE prints $AFFORD_TEST_DATA/FILE (the real third-party test
# data, tests/data/manifest.tsv), or prints the one skip line scripts/test.sh counts and fails.
#   if cloud=$(test_data pointclouds/office1.pcd); then ...; fi
test_data() {
  local why
  if [ -z "${AFFORD_TEST_DATA:-}" ]; then why="AFFORD_TEST_DATA is not set"
  elif [ ! -f "$AFFORD_TEST_DATA/$1" ]; then why="$AFFORD_TEST_DATA/$1 is missing"
  else echo "$AFFORD_TEST_DATA/$1"; return 0; fi
  echo "SKIPPED (no test data): $(basename "$0") needs $1: $why; get it with: bash scripts/fetch-test-data.sh" >&2
  return 1
}
