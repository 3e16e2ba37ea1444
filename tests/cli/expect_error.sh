#!/usr/bin/env bash
# Runs a command that must fail: non-zero exit, no crash (exit < 128), and stderr matching a
# regular expression. Usage: expect_error.sh REGEX COMMAND [ARGS...]
set -u
regex=$1
shift
err=$(mktemp)
"$@" >/dev/null 2>"$err"
code=$?
msg=$(cat "$err")
rm -f "$err"
if [[ $code -eq 0 ]]; then
  echo "expected failure, got exit 0: $*"
  exit 1
fi
if [[ $code -ge 128 ]]; then
  echo "crashed (exit $code): $*"
  echo "$msg"
  exit 1
fi
if ! grep -Eq -- "$regex" <<<"$msg"; then
  echo "stderr does not match /$regex/: $*"
  echo "$msg"
  exit 1
fi
echo "ok (exit $code): $msg"
