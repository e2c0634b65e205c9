#!/bin/sh
# Installs the C library of lcpsolve under PREFIX: lib/liblcp_capi.{a,so}
# (stripped of debug symbols), include/lcpsolve.h and
# lib/pkgconfig/lcpsolve.pc, so that
#   PKG_CONFIG_PATH=PREFIX/lib/pkgconfig cc prog.c $(pkg-config --cflags --libs lcpsolve)
# builds against it (add --static for the archive).
#
# usage: lcp-capi/install.sh PREFIX [LIBDIR]
#   LIBDIR: where cargo put the libraries (default target/release, after
#   `cargo build --release -p lcp-capi`).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
prefix=${1:?usage: lcp-capi/install.sh PREFIX [LIBDIR]}
libs=${2:-$here/../target/release}
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$here/Cargo.toml" | head -n 1)
for f in liblcp_capi.a liblcp_capi.so; do
    [ -f "$libs/$f" ] || { echo "install.sh: $libs/$f is missing (cargo build --release -p lcp-capi)" >&2; exit 2; }
done
mkdir -p "$prefix/lib/pkgconfig" "$prefix/include"
cp "$libs/liblcp_capi.a" "$libs/liblcp_capi.so" "$prefix/lib/"
strip --strip-debug "$prefix/lib/liblcp_capi.a"
strip --strip-unneeded "$prefix/lib/liblcp_capi.so"
cp "$here/include/lcpsolve.h" "$prefix/include/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" "$here/lcpsolve.pc.in" \
    > "$prefix/lib/pkgconfig/lcpsolve.pc"
echo "installed lcpsolve $version under $prefix"
