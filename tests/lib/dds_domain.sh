# Sourced by the DDS shell tests: take a fixed DDS domain of the test's own range.
#
#   dds_domain_take FIRST LAST    sets $domain to the first domain of FIRST..LAST whose lock
#                                 (/tmp/orcamesh-dds-domain-D.lock, flock) is free, and holds
#                                 that lock until the test's shell exits; fails the test when
#                                 every one is held.
# A fixed domain keeps every run reproducible; a concurrent run of the same test (another build
# dir, another user) takes the next free one instead of talking to it. The lock is opened
# read-only, so another user's lock file works too.
dds_domain_take() {
  local first=$1 last=$2 d lock
  domain=""
  for d in $(seq "$first" "$last"); do
    lock="/tmp/orcamesh-dds-domain-$d.lock"
    [[ -e $lock ]] || { : >"$lock"; chmod a+r "$lock"; } 2>/dev/null || true
    { exec {dds_domain_fd}<"$lock"; } 2>/dev/null || continue
    if flock -n "$dds_domain_fd"; then domain=$d; break; fi
    exec {dds_domain_fd}<&-
  done
  [[ -n $domain ]] || { echo "FAIL no free DDS domain in $first..$last (locks in /tmp/orcamesh-dds-domain-*.lock)"; exit 1; }
  echo "DDS domain $domain"
}
