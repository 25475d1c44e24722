#!/usr/bin/env bash
# analyze/ never includes simulate/ headers and simulate/ never analyze/'s; formats/ includes neither;
# core/ includes nothing of granfd's but its own.
set -u
root="${1:?source dir}"
status=0
check() {  # dir, forbidden include prefix
  [ -d "$root/$1" ] || return 0
  if grep -rEn "#include[[:space:]]*[<\"]granfd/($2)/" "$root/$1"; then
    echo "dependency rule broken: $1/ includes granfd/$2 headers" >&2
    status=1
  fi
}
check analyze simulate
check simulate analyze
check formats "simulate|analyze"
check core "formats|simulate|analyze"
exit $status
