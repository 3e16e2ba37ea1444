#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/packages.txt that are not installed yet.
# Idempotent and silent when everything is present, so `make` can call it every time.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list="${DFSR_PACKAGES_FILE:-$here/packages.txt}"

if [[ ! -r "$list" ]]; then
  echo "install-deps: cannot read package list $list" >&2
  exit 1
fi

missing=()
while IFS= read -r line || [[ -n "$line" ]]; do
  pkg="${line%%#*}"                 # strip comments
  pkg="${pkg//[[:space:]]/}"        # and whitespace
  [[ -z "$pkg" ]] && continue
  # npm: a machine whose Node.js comes from elsewhere (e.g. NodeSource's nodejs, which bundles
  # npm and conflicts with Debian's npm package) already has it; Debian's npm only otherwise.
  if [[ "$pkg" == npm ]] && command -v npm >/dev/null 2>&1; then continue; fi
  # dpkg-query fails for never-seen packages; "deinstall ok config-files" also counts as missing.
  status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$pkg")
  fi
done <"$list"

((${#missing[@]} == 0)) && exit 0

if ((EUID == 0)); then
  run=()
elif command -v sudo >/dev/null 2>&1; then
  run=(sudo)
else
  echo "install-deps: missing Debian packages: ${missing[*]}" >&2
  echo "install-deps: not root and no sudo; as root, run:" >&2
  echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${run[@]}" apt-get update -qq
"${run[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
