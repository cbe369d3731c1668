#!/usr/bin/env bash
# Fresh-machine setup for pfsph on Debian (bookworm):
#   1. installs the Debian packages the build needs (only those missing);
#   2. builds Kokkos 3.4.1 (Serial + OpenMP) from Debian's trilinos source package and installs
#      it into "$PFSPH_CACHE/kokkos-3.4.1" (skipped when a stamp says it is already there, or
#      when the caller brings their own Kokkos through Kokkos_ROOT);
#   3. with --configure DIR, configures a pfsph build tree in DIR against that Kokkos.
# Idempotent: a second run only checks and takes well under a second.
#
# Usage: bash scripts/setup.sh [--configure BUILD_DIR] [CMAKE_ARGS...]
#   CMAKE_ARGS go to the pfsph configure step; -DKokkos_ROOT=... or -DKokkos_DIR=... among them
#   skips the Kokkos build.
# Environment:
#   PFSPH_CACHE     cache directory (default: $HOME/.cache/pfsph)
#   Kokkos_ROOT     use this Kokkos installation instead of building one (e.g. a CUDA Kokkos)
#   PFSPH_SKIP_APT  set to 1 to skip the Debian package step
#   PFSPH_JOBS      parallel build jobs (default: nproc)
set -euo pipefail

readonly kokkos_version=3.4.1
readonly packages=(build-essential cmake ninja-build libeigen3-dev libgtest-dev libgmock-dev
    libbenchmark-dev nlohmann-json3-dev zlib1g-dev dpkg-dev xz-utils)
# Changing any of these rebuilds Kokkos on the next run (they are written into the stamp).
readonly kokkos_options=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_STANDARD=17
    -DCMAKE_CXX_EXTENSIONS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON
    -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON)

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PFSPH_CACHE=${PFSPH_CACHE:-${HOME:-$(echo ~)}/.cache/pfsph}
jobs=${PFSPH_JOBS:-$(nproc 2>/dev/null || echo 2)}
kokkos_prefix=$PFSPH_CACHE/kokkos-$kokkos_version
stamp=$kokkos_prefix/.pfsph-setup-stamp

configure_dir=""
cmake_args=()
while [ $# -gt 0 ]; do
    case $1 in
    --configure)
        [ $# -ge 2 ] || { echo "setup.sh: --configure needs a directory" >&2; exit 2; }
        configure_dir=$2
        shift 2
        ;;
    -h | --help)
        sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"
        exit 0
        ;;
    *)
        cmake_args+=("$1")
        shift
        ;;
    esac
done

log() { printf '[pfsph setup] %s\n' "$*"; }
die() { printf '[pfsph setup] error: %s\n' "$*" >&2; exit 1; }
now_ms() { date +%s%3N; }
since() { local t=$(($(now_ms) - $1)); printf '%d.%01d s' $((t / 1000)) $((t % 1000 / 100)); }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

apt_updated=0
apt_update() {
    as_root apt-get -qq -o DPkg::Lock::Timeout=300 update
    apt_updated=1
}

t_total=$(now_ms)

# --- 1. Debian packages ------------------------------------------------------------------------
install_packages() {
    if [ "${PFSPH_SKIP_APT:-0}" = 1 ]; then
        log "packages: skipped (PFSPH_SKIP_APT=1)"
        return
    fi
    if ! command -v dpkg-query >/dev/null; then
        log "packages: no dpkg-query (not Debian?); install by hand: ${packages[*]}"
        return
    fi
    local t missing=() p installed
    t=$(now_ms)
    installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true)
    for p in "${packages[@]}"; do
        grep -qx "$p install ok installed" <<<"$installed" || missing+=("$p")
    done
    if [ ${#missing[@]} -gt 0 ]; then
        log "packages: installing ${missing[*]}"
        apt_update
        as_root env DEBIAN_FRONTEND=noninteractive apt-get -q -y -o DPkg::Lock::Timeout=300 \
            install --no-install-recommends "${missing[@]}"
    fi
    log "packages: ok ($(since "$t"))"
}

# --- 2. Kokkos ---------------------------------------------------------------------------------
user_kokkos=""
for a in "${cmake_args[@]+"${cmake_args[@]}"}"; do
    case $a in -DKokkos_ROOT=* | -DKokkos_DIR=* | -DKokkos_ROOT:*=* | -DKokkos_DIR:*=*)
        user_kokkos=${a#*=} ;;
    esac
done
[ -n "$user_kokkos" ] || user_kokkos=${Kokkos_ROOT:-}

trilinos_source_known() { apt-cache showsrc trilinos 2>/dev/null | grep -q '^Package: trilinos$'; }

# Prints deb-src twins of the enabled deb822 stanzas (Types containing "deb") of one .sources file.
deb822_to_deb_src() {
    awk '
        function flush(  i) {
            if (n > 0 && is_deb && enabled) { for (i = 1; i <= n; i++) print buf[i]; print "" }
            n = 0; is_deb = 0; enabled = 1
        }
        BEGIN { n = 0; is_deb = 0; enabled = 1 }
        /^[ \t]*$/ { flush(); next }
        {
            line = $0; low = tolower(line)
            if (low ~ /^types:/) {
                k = split(substr(line, 7), t, /[ \t]+/)
                for (i = 1; i <= k; i++) if (t[i] == "deb") is_deb = 1
                line = "Types: deb-src"
            } else if (low ~ /^enabled:/) {
                v = tolower(substr(line, 9)); gsub(/[ \t]/, "", v)
                if (v == "no" || v == "false") enabled = 0
            }
            buf[++n] = line
        }
        END { flush() }' "$1"
}

# Makes `apt-get source trilinos` work: derives deb-src entries from the machine's own deb
# entries (so the mirror is whatever this machine already uses) and updates the package lists.
ensure_trilinos_source() {
    trilinos_source_known && return
    # Where this machine keeps its apt sources (normally /etc/apt/sources.list{,.d/}).
    local sl sp
    eval "$(apt-config shell sl Dir::Etc::sourcelist/f sp Dir::Etc::sourceparts/d)"
    sp=${sp%/}
    local deb_src_sources=$sp/pfsph-deb-src.sources deb_src_list=$sp/pfsph-deb-src.list
    # deb-src may be configured already, with lists not yet downloaded.
    if [ $apt_updated = 0 ] &&
        grep -Eqs '^[[:blank:]]*(deb-src[[:blank:]]|Types:.*deb-src)' "$sl" "$sp"/*.list \
            "$sp"/*.sources; then
        apt_update
        trilinos_source_known && return
    fi
    local f deb822="" oneline="" header
    header="# Written by pfsph scripts/setup.sh: deb-src twins of this machine's deb entries."
    shopt -s nullglob
    for f in "$sp"/*.sources; do
        [ "$f" = "$deb_src_sources" ] && continue
        grep -Eqi '^[[:blank:]]*Types:.*deb-src' "$f" && continue
        deb822+=$(deb822_to_deb_src "$f")$'\n\n'
    done
    for f in "$sl" "$sp"/*.list; do
        [ -f "$f" ] && [ "$f" != "$deb_src_list" ] || continue
        oneline+=$(sed -n 's/^[[:blank:]]*deb[[:blank:]]\{1,\}/deb-src /p' "$f" | grep -vxF -f <(
            grep -E '^[[:blank:]]*deb-src[[:blank:]]' "$f" || true) || true)$'\n'
    done
    shopt -u nullglob
    if [ -n "${deb822//[$'\n']/}" ]; then
        printf '%s\n%s' "$header" "$deb822" | as_root tee "$deb_src_sources" >/dev/null
        log "deb-src: wrote $deb_src_sources"
    fi
    if [ -n "${oneline//[$'\n']/}" ]; then
        printf '%s\n%s' "$header" "$oneline" | as_root tee "$deb_src_list" >/dev/null
        log "deb-src: wrote $deb_src_list"
    fi
    apt_update
    trilinos_source_known ||
        die "apt knows no source package 'trilinos' even with deb-src entries; set Kokkos_ROOT to an existing Kokkos install instead"
}

kokkos_stamp_text() {
    printf 'kokkos %s\ncompiler %s\noptions %s\n' "$kokkos_version" \
        "$(${CXX:-c++} --version 2>/dev/null | head -n 1)" "${kokkos_options[*]}"
}

kokkos_installed() {
    [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$(kokkos_stamp_text)" ] &&
        compgen -G "$kokkos_prefix/lib*/cmake/Kokkos/KokkosConfig.cmake" >/dev/null
}

build_kokkos() {
    if [ -n "$user_kokkos" ]; then
        log "kokkos: using the caller's Kokkos at $user_kokkos (no build)"
        return
    fi
    if kokkos_installed; then
        log "kokkos: $kokkos_version already installed in $kokkos_prefix"
        return
    fi
    local t work src tarball found
    t=$(now_ms)
    ensure_trilinos_source
    log "kokkos: apt sources ready ($(since "$t"))"

    work=$(mktemp -d "$PFSPH_CACHE/kokkos-build.XXXXXX")
    # The tarball and the build tree go whatever happens; only the install stays.
    trap 'rm -rf "$work"' EXIT
    local sandbox=()
    [ "$(id -u)" -ne 0 ] || sandbox=(-o APT::Sandbox::User=root)

    t=$(now_ms)
    (cd "$work" && apt-get -qq "${sandbox[@]}" source --download-only trilinos)
    tarball=$(compgen -G "$work/trilinos_*.orig.tar.*" | head -n 1) ||
        die "apt-get source downloaded no trilinos orig tarball"
    log "kokkos: downloaded $(basename "$tarball") ($(du -m "$tarball" | cut -f1) MB, $(since "$t"))"

    t=$(now_ms)
    tar -xf "$tarball" -C "$work" --wildcards '*/packages/kokkos/*'
    rm -f "$work"/trilinos_*
    src=$(compgen -G "$work/*/packages/kokkos/CMakeLists.txt" | head -n 1) ||
        die "no packages/kokkos in $(basename "$tarball")"
    src=$(dirname "$src")
    found=$(grep -Eo 'set\(Kokkos_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+' "$src/CMakeLists.txt" |
        awk '{print $2 + 0}' | paste -sd. -)
    [ "$found" = "$kokkos_version" ] ||
        die "the trilinos source package has Kokkos '$found', expected $kokkos_version; set Kokkos_ROOT to a Kokkos install instead"
    log "kokkos: extracted packages/kokkos ($(since "$t"))"

    t=$(now_ms)
    rm -rf "$kokkos_prefix"
    cmake -S "$src" -B "$work/build" -G Ninja "${kokkos_options[@]}" \
        -DCMAKE_INSTALL_PREFIX="$kokkos_prefix" >"$work/configure.log" 2>&1 ||
        { cat "$work/configure.log" >&2; die "configuring Kokkos failed"; }
    log "kokkos: configured ($(since "$t"))"
    t=$(now_ms)
    cmake --build "$work/build" -j "$jobs" >"$work/build.log" 2>&1 ||
        { tail -n 60 "$work/build.log" >&2; die "building Kokkos failed"; }
    cmake --install "$work/build" >/dev/null
    kokkos_stamp_text >"$stamp"
    log "kokkos: built and installed into $kokkos_prefix ($(since "$t"), $jobs jobs)"
    rm -rf "$work"
    trap - EXIT
}

mkdir -p "$PFSPH_CACHE"
# Serialise concurrent setups sharing one cache (several build trees, parallel CI jobs).
if command -v flock >/dev/null; then
    exec 9>"$PFSPH_CACHE/.setup.lock"
    flock 9
fi

install_packages
build_kokkos
log "setup done ($(since "$t_total"))"

# --- 3. optional: configure a build tree ------------------------------------------------------
if [ -n "$configure_dir" ]; then
    args=(-S "$root" -B "$configure_dir")
    # Keep whatever generator and build type an existing tree was configured with.
    [ -f "$configure_dir/CMakeCache.txt" ] || args+=(-G Ninja -DCMAKE_BUILD_TYPE=Release)
    [ -n "$user_kokkos" ] || args+=(-DKokkos_ROOT="$kokkos_prefix")
    cmake "${args[@]}" "${cmake_args[@]+"${cmake_args[@]}"}"
fi
