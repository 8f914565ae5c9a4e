#!/usr/bin/env bash
# Runs shellcheck over the maintainer scripts (POSIX sh: dpkg runs them with /bin/sh) and the
# deployment scripts (bash).   check-shellcheck.sh SOURCE_DIR
set -uo pipefail
src=${1:?source dir}
command -v shellcheck >/dev/null || { echo "SKIP: shellcheck not installed"; exit 77; }
shellcheck -s sh "$src"/packaging/postinst "$src"/packaging/prerm "$src"/packaging/postrm || exit 1
shellcheck "$src"/tests/deploy/*.sh "$src"/scripts/cross-build || exit 1
echo "check-shellcheck: clean"
