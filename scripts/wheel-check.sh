#!/usr/bin/env bash
# The Python package as a user installs it, not the development install: builds the abi3 wheel
# with .venv-py's maturin, installs it with its `ray` extra into a fresh venv, and there, with no
# Rust on PATH and from outside the repository's python/, runs python/tests' check_env on every
# registered id, a short learner run and the co-design golden (natively and on Ray). Then builds
# the sdist and a wheel from it. scripts/test.sh runs it after the Python section.
#   scripts/wheel-check.sh     the learning profile, whose build the Python section's
#                              `maturin develop --profile learning` has already made
#   SNAKELAB_WHEEL_PROFILE=release scripts/wheel-check.sh    as release.yml builds the wheels
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
if [ ! -x .venv-py/bin/maturin ]; then
  echo "wheel-check: no .venv-py/bin/maturin: run scripts/setup.sh python" >&2
  exit 1
fi

profile=${SNAKELAB_WHEEL_PROFILE:-learning}
version=$(scripts/version.sh)
# Outside target/, which CI caches: the venv holds Ray.
out=$root/.wheel-check
rm -rf "$out"
mkdir -p "$out"

(cd python && ../.venv-py/bin/maturin build --quiet --profile "$profile" --out "$out")
wheels=("$out"/snakelab-"$version"-cp310-abi3-*.whl)
if [ ! -f "${wheels[0]}" ]; then
  echo "wheel-check: no snakelab-$version-cp310-abi3 wheel among: $(ls "$out")" >&2
  exit 1
fi
echo "wheel-check: [${SECONDS}s] ${wheels[0]##*/} ($(du -k "${wheels[0]}" | cut -f1) KiB)"

# A fresh venv: the wheel and what it declares, at python/requirements.txt's pins, and pytest.
python3 -m venv "$out/venv"
"$out/venv/bin/pip" install --quiet --disable-pip-version-check -c python/requirements.txt \
  "${wheels[0]}[ray]" pytest

# No Rust: an environment of only the system's PATH (cargo and rustc live in ~/.cargo/bin).
no_rust=(env -i HOME="$HOME" LANG=C.UTF-8 PATH=/usr/local/bin:/usr/bin:/bin)
if "${no_rust[@]}" sh -c 'command -v cargo || command -v rustc'; then
  echo "wheel-check: Rust is on the test environment's PATH (above)" >&2
  exit 1
fi
echo "wheel-check: [${SECONDS}s] the fresh venv has the wheel and its dependencies"
cd "$out"
"${no_rust[@]}" venv/bin/python - "$out/venv" <<'PY'
import pathlib, sys
import snakelab
where = pathlib.Path(snakelab.__file__).resolve()
if pathlib.Path(sys.argv[1]).resolve() not in where.parents:
    sys.exit(f"wheel-check: snakelab imported from {where}, not from the wheel's venv")
print(f"wheel-check: snakelab from {where.parent}, Python {sys.version.split()[0]}")
PY
tests=$root/python/tests
"${no_rust[@]}" venv/bin/python -m pytest -q -p no:cacheprovider \
  "$tests/test_envs.py::test_check_env" \
  "$tests/test_learners.py::test_q_learning_maze_beats_untrained_on_the_same_seed_and_its_policy_file_round_trips" \
  "$tests/test_codesign.py::test_ray_run_equals_native_golden" \
  "$tests/test_codesign.py::test_native_run_to_end_equals_golden_too"
cd "$root"
echo "wheel-check: [${SECONDS}s] the installed wheel passed"

# The sdist, and a wheel built from it alone (it must carry the crate it wraps). Unpacked at a
# fixed path and built into the same target directory, so cargo reuses the registry crates'
# builds and each run replaces, rather than adds, the build of the sdist's own two crates.
# Unpacked with fresh mtimes (-m): the sdist's files all say 2006, older than the workspace's
# build, which cargo would then take as the sdist's without compiling its sources.
(cd python && ../.venv-py/bin/maturin sdist --out "$out")
sdist=$out/snakelab-$version.tar.gz
mkdir -p "$out/sdist"
tar -xzmf "$sdist" -C "$out/sdist"
PATH="$root/.venv-py/bin:$PATH" CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}" \
  MATURIN_PEP517_ARGS="--profile $profile" .venv-py/bin/pip wheel --quiet --disable-pip-version-check \
  --no-deps --no-build-isolation --wheel-dir "$out/from-sdist" "$out/sdist/snakelab-$version"
echo "wheel-check: [${SECONDS}s] ${sdist##*/} ($(du -k "$sdist" | cut -f1) KiB) builds $(ls "$out/from-sdist")"
