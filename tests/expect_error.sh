#!/bin/sh
# expect_error.sh REGEX COMMAND...: passes when COMMAND exits with status 1 (not a
# crash or signal) and prints exactly one line on stderr, which matches REGEX.
regex=$1
shift
err=$(mktemp)
"$@" >/dev/null 2>"$err"
status=$?
lines=$(wc -l <"$err")
msg=$(cat "$err")
rm -f "$err"
if [ "$status" -ne 1 ]; then
  echo "expected exit status 1, got $status; stderr: $msg"
  exit 1
fi
if [ "$lines" -ne 1 ]; then
  echo "expected one line on stderr, got $lines: $msg"
  exit 1
fi
if ! printf '%s\n' "$msg" | grep -Eq -- "$regex"; then
  echo "stderr does not match '$regex': $msg"
  exit 1
fi
echo "ok: $msg"
