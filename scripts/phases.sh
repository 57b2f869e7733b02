# Sourced by the README's scripts: `phase NAME COMMAND...` runs a phase and notes how long it took;
# `phases_report` prints them all at the end.
phase_lines=()
phase() {
  local name=$1 start=$SECONDS rc=0
  shift
  echo "== $name: $*"
  "$@" || rc=$?
  phase_lines+=("$(printf '%-8s %4d s%s' "$name" $((SECONDS - start)) "$([ $rc -eq 0 ] || echo " (exit $rc)")")")
  echo "== $name: $((SECONDS - start)) s"
  return $rc
}
phases_report() {
  echo "== time per phase:"
  printf '   %s\n' "${phase_lines[@]}"
}
