# Sourced by the shell tests that judge commands (tests/deploy):
#   check WHAT CMD [ARGS...]   runs CMD; prints "ok: WHAT" or "FAIL: WHAT" and counts failures in
#                              $fails (the test ends with [ "$fails" -eq 0 ]).
# (tests/lib/range_check.sh's check judges a number against a range instead.)
fails=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
