#!/bin/sh
# Make sure cmocka's header and library are present; install Debian's libcmocka-dev if not.
cc_=${CC:-cc}
if printf '#include <stdarg.h>\n#include <stddef.h>\n#include <stdint.h>\n#include <setjmp.h>\n#include <cmocka.h>\nint main(void){return 0;}\n' \
   | $cc_ -x c - -o /dev/null -lcmocka >/dev/null 2>&1; then
  exit 0
fi
echo "cmocka not found: installing libcmocka-dev" >&2
SUDO=
[ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1 && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get install -y libcmocka-dev >/dev/null 2>&1 || { $SUDO apt-get update >/dev/null 2>&1 && $SUDO apt-get install -y libcmocka-dev >/dev/null; } || {
  echo "could not install libcmocka-dev; install cmocka (https://cmocka.org) and retry" >&2; exit 1; }
