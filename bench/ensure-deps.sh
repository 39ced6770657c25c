#!/bin/sh
# Bench-only dependencies, from Debian: libgsl-dev (required: the GSL peer) and gnuplot-nox (optional: the
# picture). The library and its tests never need either. Usage: ensure-deps.sh CC
CC=${1:-cc}
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null 2>&1; then sudo "$@"; else return 1; fi; }
apt_install() { # apt-get install, refreshing the package lists once if the first attempt fails
    command -v apt-get >/dev/null 2>&1 || return 1
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y "$@" >/dev/null 2>&1 && return 0
    as_root apt-get update >/dev/null 2>&1 || true
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y "$@" >/dev/null 2>&1
}
have_gsl() { printf '#include <gsl/gsl_odeiv2.h>\nint main(void){return 0;}\n' | $CC -x c -o /dev/null - -lgsl -lgslcblas -lm >/dev/null 2>&1; }

if ! have_gsl; then
    echo "bench: installing libgsl-dev (GSL, for the peer) ..."
    if ! apt_install libgsl-dev || ! have_gsl; then
        echo "bench: GSL is missing and could not be installed; run: sudo apt-get install -y libgsl-dev" >&2
        exit 1
    fi
fi
if ! command -v gnuplot >/dev/null 2>&1; then
    echo "bench: installing gnuplot-nox (optional, for workprecision.png) ..."
    apt_install gnuplot-nox || echo "bench: gnuplot not available; the picture will be skipped"
fi
exit 0
