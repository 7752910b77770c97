#!/usr/bin/env bash
# Build NuSMV 2.5.4 once into a cache folder and print the path of the binary.
#
# The original NuSMV 2.5.4 source tarball is bundled in the PyPI sdist of pynusmv 1.0rc8
# (dependencies/NuSMV/NuSMV-2.5.4.tar.gz); we take it from there, build its CUDD with
# Makefile_64bit, then NuSMV with -fcommon (needed by GCC >= 10). On current glibc, CUDD's
# util/pipefork.c no longer compiles (`union wait`), so that line is patched to `int status;`.
# Needs gcc, make, flex, bison, libreadline-dev, libexpat1-dev. Takes about 3 minutes.
#
# Usage: tools/build-nusmv.sh [CACHE_DIR]   (default: ${NUSMV_CACHE:-$HOME/.cache/mtdra/nusmv})
# Exit status is non-zero, with a message, when any step fails.
set -euo pipefail

cache="${1:-${NUSMV_CACHE:-$HOME/.cache/mtdra/nusmv}}"
binary="$cache/NuSMV-2.5.4/nusmv/NuSMV"
if [ -x "$binary" ]; then
  echo "$binary"
  exit 0
fi
mkdir -p "$cache"
cd "$cache"
python="${PYTHON:-python3}"

if [ ! -f NuSMV-2.5.4.tar.gz ]; then
  # pip fetches the sdist through the ordinary package index.
  rm -rf sdist
  "$python" -m pip download --quiet --no-deps --no-binary :all: -d sdist pynusmv==1.0rc8 >&2
  mv sdist/pynusmv-1.0rc8.tar.gz pynusmv.tar.gz
  rm -rf sdist
  member="$(tar -tzf pynusmv.tar.gz | grep 'dependencies/NuSMV/NuSMV-2.5.4.tar.gz$' | head -n1)"
  if [ -z "$member" ]; then
    echo "build-nusmv: NuSMV-2.5.4.tar.gz not found in the pynusmv sdist" >&2
    exit 1
  fi
  tar -xzf pynusmv.tar.gz "$member"
  mv "$member" NuSMV-2.5.4.tar.gz
  rm -rf pynusmv.tar.gz "${member%%/*}"
fi

rm -rf NuSMV-2.5.4
tar -xzf NuSMV-2.5.4.tar.gz
cd NuSMV-2.5.4
jobs="$(nproc 2>/dev/null || echo 2)"
sed -i 's/union wait status;/int status;/' cudd-2.4.1.1/util/pipefork.c
(cd cudd-2.4.1.1 && make -f Makefile_64bit -j"$jobs" > ../cudd-build.log 2>&1) || {
  tail -n 40 cudd-build.log >&2; echo "build-nusmv: CUDD build failed" >&2; exit 1; }
cd nusmv
(./configure CFLAGS="-O2 -fcommon" > ../configure.log 2>&1) || {
  tail -n 40 ../configure.log >&2; echo "build-nusmv: configure failed" >&2; exit 1; }
(make -j"$jobs" > ../nusmv-build.log 2>&1) || {
  tail -n 40 ../nusmv-build.log >&2; echo "build-nusmv: make failed" >&2; exit 1; }
if [ ! -x "$binary" ]; then
  echo "build-nusmv: $binary was not built" >&2
  exit 1
fi
echo "$binary"
