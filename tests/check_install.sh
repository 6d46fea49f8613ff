#!/usr/bin/env bash
# tests/check_install.sh BUILD SOURCE: the installed package (README, "Install"), as ctest's
# Install.PackageAndOutOfTreeTarget runs it. Installs BUILD into BUILD/install-check, checks what
# the prefix holds, builds examples/custom_target against it (a target type from outside the
# tree, gannet's command line around it), runs that type's case, and imports the installed
# Python module. Exits non-zero, naming what failed, at the first failure.
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
prefix="$build/install-check"
example="$build/custom-target-check"
fail() { echo "check_install: $*" >&2; exit 1; }

rm -rf "$prefix" "$example"
cmake --install "$build" --prefix "$prefix" > "$build/install-check.log"
for f in bin/gannet lib/libgannet_cli.a lib/cmake/gannet/gannetConfig.cmake \
  include/gannet/cases/target_registry.hpp include/gannet/cli/cli.hpp \
  share/gannet/plots/gannet_plot.py share/gannet/cases/bird_plate_hemi.toml \
  share/doc/gannet/LICENSE share/doc/gannet/CITATION.cff; do
  [[ -e "$prefix/$f" ]] || fail "the install lacks $f"
done

# The installed program finds its data beside itself, not in the build tree.
"$prefix/bin/gannet" --version | grep -qF "data files (the plot scripts): $prefix/share/gannet" ||
  fail "the installed gannet does not look for its data in $prefix/share/gannet"

# A target type from outside: its own project, against the install only.
generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S "$source/examples/custom_target" -B "$example" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$example.log" ||
  fail "configuring examples/custom_target failed (see $example.log)"
cmake --build "$example" >> "$example.log" || fail "building examples/custom_target failed (see $example.log)"
"$example/gannet_spring" run "$source/examples/custom_target/bird_on_spring.toml" \
  --set output.progress=false --set time.end=0.0012 --out "$example/run" 2> "$example/run.log" ||
  fail "gannet_spring's run failed (see $example/run.log)"
head -1 "$example/run/history.csv" | grep -q "spring.uy" || fail "history.csv has no spring.uy column"
grep -q 'type = "spring_plate"' "$example/run/case.resolved.toml" ||
  fail "case.resolved.toml does not write the spring_plate back"
# gannet's own program does not know the type: the registration is the example's.
if "$prefix/bin/gannet" run "$source/examples/custom_target/bird_on_spring.toml" --out "$example/no" \
  2> "$example/no.log"; then fail "gannet ran a type it does not have"; fi
grep -q "spring_plate" "$example/no.log" || fail "gannet's refusal does not name the type"

# The Python module of the install.
python=/usr/bin/python3
[[ -x $python ]] || python=python3
site=$(find "$prefix/lib" -maxdepth 3 -type d -name dist-packages | head -1)
[[ -n "$site" ]] || fail "the install has no Python package folder"
PYTHONPATH="$site" "$python" -c "import gannet, sys; assert gannet.__file__.startswith('$site'), gannet.__file__" ||
  fail "the installed Python module does not import"
echo "check_install: $prefix and examples/custom_target are good"
