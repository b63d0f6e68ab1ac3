#!/usr/bin/env bash
# The one version of the project: Cargo.toml's [workspace.package] version, which the crate and the
# Python crate inherit (and so the wheel: python/pyproject.toml declares its version dynamic, and
# maturin takes the Python crate's). scripts/build-pkg.sh writes it into pkg/package.json.
#   scripts/version.sh          prints it, as cargo reads it (cargo metadata, no network)
#   scripts/version.sh check    fails, naming each file, when package.json, package-lock.json,
#                               Cargo.lock, python/ or CHANGELOG.md say another (scripts/test.sh)
#   scripts/version.sh notes    prints this version's CHANGELOG.md section (the release's notes)
# To release another version: set it in Cargo.toml, `npm version --no-git-tag-version X.Y.Z`
# (package.json and package-lock.json), any cargo command (Cargo.lock), a CHANGELOG.md section.
set -euo pipefail
cd "$(dirname "$0")/.."

# Every workspace member's version, resolved by cargo (so an inherited one reads as inherited).
members=$(cargo metadata --no-deps --offline --format-version 1)

version=$(python3 -c 'import json, sys; print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "snakelab"))' <<<"$members")

case "${1:-}" in
  "") echo "$version"; exit ;;
  notes)
    # From this version's heading to the next heading of the same level (or the link list).
    awk -v heading="## [$version]" 'index($0, heading) == 1 { on = 1; next } /^## |^\[/ { on = 0 } on' CHANGELOG.md
    exit ;;
  check) ;;
  *) echo "usage: scripts/version.sh [check|notes]" >&2; exit 2 ;;
esac

python3 - "$members" <<'PY'
import json, pathlib, re, sys, tomllib

members = {p["name"]: p for p in json.loads(sys.argv[1])["packages"]}
version = members["snakelab"]["version"]
wrong = []

def expect(where, found):
    if found != version:
        wrong.append(f"{where} says {found!r}")

for name, package in members.items():
    expect(f"{package['manifest_path']} (package {name})", package["version"])

package_json = json.loads(pathlib.Path("package.json").read_text())
expect("package.json", package_json.get("version"))
lock = json.loads(pathlib.Path("package-lock.json").read_text())
expect("package-lock.json (version)", lock.get("version"))
expect('package-lock.json (packages."")', lock.get("packages", {}).get("", {}).get("version"))

cargo_lock = tomllib.loads(pathlib.Path("Cargo.lock").read_text())
for entry in cargo_lock["package"]:
    if entry["name"] in members and "source" not in entry:
        expect(f"Cargo.lock (package {entry['name']})", entry["version"])

# The wheel's version is maturin's reading of python/Cargo.toml only while pyproject.toml
# declares it dynamic and writes none of its own.
project = tomllib.loads(pathlib.Path("python/pyproject.toml").read_text())["project"]
if "version" in project:
    expect("python/pyproject.toml ([project] version, which should be dynamic)", project["version"])
elif "version" not in project.get("dynamic", []):
    wrong.append("python/pyproject.toml declares no version: it should say dynamic = [\"version\"]")

# A release's notes: the changelog has a section for this version.
changelog = pathlib.Path("CHANGELOG.md").read_text()
if not re.search(rf"^## \[{re.escape(version)}\]", changelog, re.M):
    wrong.append(f"CHANGELOG.md has no '## [{version}]' section")

if wrong:
    print(f"version: Cargo.toml says {version}, but", file=sys.stderr)
    for line in wrong:
        print(f"  {line}", file=sys.stderr)
    sys.exit(1)
print(f"version {version}: Cargo.toml, python/, package.json, package-lock.json, Cargo.lock and CHANGELOG.md agree")
PY
