#!/bin/sh
# Trunk's post_build hook (Trunk.toml): writes the build's version and file list into its
# service worker (sw.js), so that each release caches under its own name and the browser
# replaces the old cache when the files change.
#
#   sh www/sw-version.sh [DIR]      DIR: a built dist/ (default: $TRUNK_STAGING_DIR, Trunk's)
#
# VERSION is the first 16 hex digits of a SHA-256 over every file's path and SHA-256 but sw.js's
# own (any change to the HTML, JS, wasm, CSS, manifest or icons makes a new version; the same
# files the same version); ASSETS lists those files, "./" standing for index.html's address.
# POSIX sh with sha256sum (or shasum -a 256 on macOS); idempotent on an already stamped dir.
set -eu

dir=${1:-${TRUNK_STAGING_DIR:?"give the built directory, or run as Trunk's post_build hook"}}
cd "$dir"
[ -f sw.js ] || { echo "sw-version.sh: no sw.js in $dir" >&2; exit 1; }

sha() {
    if command -v sha256sum >/dev/null 2>&1; then sha256sum; else shasum -a 256; fi
}

files=$(find . -type f ! -path ./sw.js | sed 's|^\./||' | LC_ALL=C sort)
version=$(for f in $files; do printf '%s ' "$f"; sha <"$f"; done | sha | cut -c1-16)

assets='"./"'
for f in $files; do
    case $f in
        *'"'* | *'\'*) echo "sw-version.sh: cannot list $f" >&2; exit 1 ;;
    esac
    assets="$assets, \"$f\""
done

tmp=sw.js.tmp.$$
sed -e "s|^const VERSION = .*;\$|const VERSION = \"$version\";|" \
    -e "s|^const ASSETS = .*;\$|const ASSETS = [$assets];|" sw.js >"$tmp"
grep -q "^const VERSION = \"$version\";\$" "$tmp" || { rm -f "$tmp"; echo "sw-version.sh: sw.js has no VERSION line" >&2; exit 1; }
mv "$tmp" sw.js
echo "sw-version.sh: $dir/sw.js version $version, $(printf '%s\n' "$files" | wc -l | tr -d ' ') files"
