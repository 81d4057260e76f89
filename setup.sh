#!/usr/bin/env bash
# Installs everything trc needs on Debian 12, idempotently: the build
# toolchain and libraries from Debian's packages (apt-get, as root or via sudo),
# and the Python venv for tools/ (.venv, pinned by tools/requirements.txt).
#
#   ./setup.sh            packages + venv
#   ./setup.sh --no-venv  packages only (enough to build and test the C++)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake ninja-build pkg-config git ca-certificates
          libembree-dev libeigen3-dev libopenexr-dev libimath-dev libtinyobjloader-dev
          catch2 libtbb-dev nlohmann-json3-dev libstb-dev libtinygltf-dev
          python3 python3-venv libllvm19 clang libclang-rt-14-dev
          chromium chromium-driver)

want_venv=1
for arg in "$@"; do
  case "$arg" in
    --no-venv) want_venv=0 ;;
    *) echo "setup.sh: unknown option $arg (known: --no-venv)" >&2; exit 2 ;;
  esac
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup.sh: Debian packages present" >&2
fi

if [ "$want_venv" -eq 1 ]; then
  # Debian's own Python, not whatever python3 comes first on PATH.
  stamp=.venv/.requirements-installed
  if [ ! -x .venv/bin/python ] || ! cmp -s tools/requirements.txt "$stamp"; then
    echo "setup.sh: creating .venv from tools/requirements.txt" >&2
    /usr/bin/python3 -m venv .venv
    .venv/bin/pip install -q --disable-pip-version-check -r tools/requirements.txt
    cp tools/requirements.txt "$stamp"
  else
    echo "setup.sh: .venv up to date" >&2
  fi
fi
