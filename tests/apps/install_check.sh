#!/bin/bash
# The installed tree, used as an outsider would (issue 16 item 1; docs/install.md):
#   tests/apps/install_check.sh BUILD_DIR SOURCE_DIR
# 1. `cmake --install` into a scratch prefix, which is then moved (an installed tree is relocatable);
# 2. every installed binary and library is free of the source and build paths (strings), and so
#    are the CMake and pkg-config files;
# 3. the installed `dqmotion demo` finds its built-in data from the moved prefix;
# 4. a CMake project (tests/apps/install_consumer/, copied alone to a temporary folder) builds with
#    find_package(dqmotion COMPONENTS <every installed layer>) and runs;
# 5. asking for a component that is not installed fails with find_package's error naming it;
# 6. the same program built with `pkg-config --cflags --libs dqmotion` runs and prints the same.
# The scratch folder is removed on exit.
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d "${TMPDIR:-/tmp}/dqm-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "install_check: FAIL: $*" >&2; exit 1; }
say() { echo "install_check: $*"; }

# 1. install, then move the prefix
cmake --install "$build" --prefix "$work/first" >"$work/install.log" 2>&1 ||
  fail "cmake --install failed:$(tail -20 "$work/install.log")"
mv "$work/first" "$work/prefix"
prefix=$work/prefix
for f in bin/dqmotion include/dqm/geometry/dual_quaternion.hpp include/dqm/io/convert.hpp \
         lib/libdqm_geometry.a lib/libdqm_io.a \
         lib/cmake/dqmotion/dqmotionConfig.cmake lib/cmake/dqmotion/dqmotionConfigVersion.cmake \
         lib/cmake/dqmotion/dqmotionTargets.cmake lib/pkgconfig/dqmotion.pc \
         share/dqmotion/data/paper_tables/table_3_1_planar.csv share/dqmotion/data/landmarks/arm_raise.jsonl \
         share/dqmotion/data/viewer/viewer.html share/dqmotion/fetch-models share/doc/dqmotion/README.md \
         share/man/man1/dqmotion.1 share/bash-completion/completions/dqmotion; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
if [ -e "$prefix/bin/dqmotion-studio" ]; then
  for f in share/bash-completion/completions/dqmotion-studio share/man/man1/dqmotion-studio.1; do
    [ -e "$prefix/$f" ] || fail "not installed: $f"
  done
fi
[ ! -e "$prefix/bin/dqmotion-data-dirs.txt" ] || fail "the build tree's data list was installed"
say "installed $(find "$prefix" -type f | wc -l) files, $(du -sk "$prefix" | cut -f1) KiB"

# 2. no source or build path in what was installed
nbin=0
while IFS= read -r -d '' f; do
  case "$(head -c 4 "$f" | od -An -c | tr -d ' ')" in
    177ELF*|'!<ar'*) ;;
    *) continue ;;
  esac
  nbin=$((nbin + 1))
  if strings -a "$f" | grep -F -e "$src" -e "$build" >"$work/hits"; then
    fail "$f names the source or build tree: $(head -3 "$work/hits")"
  fi
done < <(find "$prefix" -type f -print0)
[ "$nbin" -ge 3 ] || fail "only $nbin binaries found under the prefix"
if grep -rlF -e "$src" -e "$build" "$prefix/lib/cmake" "$prefix/lib/pkgconfig"; then
  fail "a package file names the source or build tree"
fi
say "$nbin installed binaries and the package files name neither $src nor $build"

# 3. the installed CLI finds its data from the moved prefix (not the build tree's list)
(cd "$work" && env -u DQMOTION_DATA_DIR "$prefix/bin/dqmotion" demo -o "$work/demo" --no-tracking \
  --no-pictures) >"$work/demo.log" 2>&1 || fail "installed dqmotion demo:$(tail -20 "$work/demo.log")"
grep -q "Paper table table_3_1_planar" "$work/demo.log" || fail "installed demo did not find the paper tables"
grep -q "Built-in landmark recording" "$work/demo.log" || fail "installed demo did not find arm_raise.jsonl"
if grep -E "skipped: (paper tables|built-in recording)" "$work/demo.log"; then
  fail "installed demo skipped its built-in data"
fi
[ -f "$work/demo/arm_raise/session.json" ] || fail "installed demo wrote no arm_raise/session.json"
"$prefix/bin/dqmotion" --version | grep -q "^dqmotion " || fail "installed dqmotion --version"
say "installed dqmotion demo ran from the moved prefix"

# 4. a CMake consumer, the source tree out of reach
comps=$(sed -n 's/^set(dqmotion_COMPONENTS_INSTALLED \(.*\))$/\1/p' "$prefix/lib/cmake/dqmotion/dqmotionConfig.cmake")
[ -n "$comps" ] || fail "dqmotionConfig.cmake lists no components"
cp -r "$src/tests/apps/install_consumer" "$work/consumer"
table=$prefix/share/dqmotion/data/paper_tables/table_3_1_planar.csv
cm=(-G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
cmake -S "$work/consumer" -B "$work/consumer/build" "${cm[@]}" "-DDQM_COMPONENTS=${comps// /;}" \
  >"$work/consumer.log" 2>&1 || fail "consumer configure:$(tail -30 "$work/consumer.log")"
cmake --build "$work/consumer/build" >>"$work/consumer.log" 2>&1 || fail "consumer build:$(tail -30 "$work/consumer.log")"
got=$("$work/consumer/build/consumer" "$table")
got_all=$("$work/consumer/build/consumer_all" "$table")
rows=$(grep -vc -e '^#' -e '^label,' "$table")
[[ "$got" =~ ^rows\ $rows\ gltf-nodes\ [1-9][0-9]*\ distance\ 0\.[0-9]+$ ]] || fail "consumer printed '$got' ($rows rows expected)"
[ "$got" = "$got_all" ] || fail "consumer linked with every component printed '$got_all', not '$got'"
say "find_package(dqmotion COMPONENTS $comps): $got"

# 5. a component that is not installed
if cmake -S "$work/consumer" -B "$work/consumer/missing" "${cm[@]}" "-DDQM_COMPONENTS=geometry;warp_drive" \
     >"$work/missing.log" 2>&1; then
  fail "find_package(dqmotion COMPONENTS warp_drive) succeeded"
fi
grep -q "warp_drive" "$work/missing.log" || fail "the missing component is not named:$(cat "$work/missing.log")"
grep -q "dqmotion" "$work/missing.log" || fail "the package is not named:$(cat "$work/missing.log")"
say "a missing component: $(grep -m1 "not installed" "$work/missing.log" | sed 's/^ *//')"

# 6. pkg-config
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
flags=$(pkg-config --cflags --libs dqmotion) || fail "pkg-config dqmotion"
c++ -std=c++20 -O1 "$work/consumer/consumer.cpp" -o "$work/pc_consumer" $flags >"$work/pc.log" 2>&1 ||
  fail "pkg-config consumer build ($flags):$(tail -30 "$work/pc.log")"
got_pc=$("$work/pc_consumer" "$table")
[ "$got_pc" = "$got" ] || fail "pkg-config consumer printed '$got_pc', the CMake one '$got'"
say "pkg-config dqmotion: $got_pc"
say "ok"
