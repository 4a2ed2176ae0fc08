#!/bin/bash
# The Debian package, installed without root and without a container (issue 16 item 2):
#   tests/apps/package_check.sh BUILD_DIR
# makes the .deb with CPack into a scratch folder, `dpkg -x`es it into a scratch root, checks
# that its control file declares dependencies, that `ldd` resolves every library of every
# installed program, runs the installed `dqmotion demo` and `dqmotion models` from there (the
# package installs no private library, so no LD_LIBRARY_PATH), and removes the scratch root.
set -euo pipefail
build=$(realpath "$1")
work=$(mktemp -d "${TMPDIR:-/tmp}/dqm-package.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "package_check: FAIL: $*" >&2; exit 1; }
say() { echo "package_check: $*"; }

(cd "$build" && cpack -G DEB -B "$work/pkg") >"$work/cpack.log" 2>&1 || fail "cpack:$(tail -30 "$work/cpack.log")"
deb=$(ls "$work"/pkg/*.deb 2>/dev/null | head -1)
[ -n "$deb" ] || fail "cpack made no .deb:$(tail -30 "$work/cpack.log")"
depends=$(dpkg-deb --field "$deb" Depends)
[ -n "$depends" ] || fail "the package declares no Depends"
for lib in libc6 libstdc++6 libopencv-core; do
  [[ "$depends" == *"$lib"* ]] || fail "Depends lacks $lib: $depends"
done
say "$(basename "$deb"): $(du -k "$deb" | cut -f1) KiB, Installed-Size $(dpkg-deb --field "$deb" Installed-Size) KiB"
say "Depends: $depends"

root=$work/root
dpkg -x "$deb" "$root"
[ -x "$root/usr/bin/dqmotion" ] || fail "no usr/bin/dqmotion in the package"
[ -f "$root/usr/share/dqmotion/data/landmarks/arm_raise.jsonl" ] || fail "no built-in data in the package"
[ -f "$root/usr/lib/cmake/dqmotion/dqmotionConfig.cmake" ] || fail "no CMake package config in the package"
n=0
for f in "$root"/usr/bin/*; do
  n=$((n + 1))
  if ldd "$f" | grep "not found"; then
    fail "$f: ldd does not resolve every library"
  fi
done
say "ldd resolves every library of the $n installed programs"

(cd "$work" && env -u DQMOTION_DATA_DIR "$root/usr/bin/dqmotion" demo -o "$work/demo" --no-tracking \
  --no-pictures) >"$work/demo.log" 2>&1 || fail "the package's dqmotion demo:$(tail -20 "$work/demo.log")"
grep -q "Paper table table_3_1_planar" "$work/demo.log" || fail "the package's demo did not find the paper tables"
grep -q "Built-in landmark recording" "$work/demo.log" || fail "the package's demo did not find its recording"
if grep -E "skipped: (paper tables|built-in recording)" "$work/demo.log"; then
  fail "the package's demo skipped its built-in data"
fi
DQM_MODEL_DIR=$work/no-models "$root/usr/bin/dqmotion" models >"$work/models.log" 2>&1 ||
  fail "dqmotion models:$(cat "$work/models.log")"
grep -q "Model folder: $work/no-models" "$work/models.log" || fail "dqmotion models does not say where:$(cat "$work/models.log")"
grep -q "$root/usr/share/dqmotion/fetch-models" "$work/models.log" ||
  fail "dqmotion models does not name the installed fetch-models:$(cat "$work/models.log")"
say "the package's dqmotion demo and models ran from $root"
rm -rf "$root"
[ ! -e "$root" ] || fail "scratch root not removed"
say "ok"
