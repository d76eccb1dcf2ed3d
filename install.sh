#!/usr/bin/env bash
# Install what lptfoam needs on Debian 12: OpenFOAM v1912 (Debian package), a Python venv in
# .venv and lptfoam itself.  ./install.sh --test also installs the test tools.
set -euo pipefail
cd "$(dirname "$0")"

extras="[viz]"                       # pyvista: 3-D cloud pictures in the report
[ "${1:-}" = "--test" ] && extras="[test,viz]"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

need_apt=0
command -v MPPICFoam >/dev/null 2>&1 || need_apt=1
[ -d /usr/share/doc/openfoam-examples/examples ] || need_apt=1
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || need_apt=1
command -v cc >/dev/null 2>&1 || need_apt=1   # compiles lptfoam's ASCII parser (optional)
command -v m4 >/dev/null 2>&1 || need_apt=1   # some tutorials' Allrun (mixerVesselAMI2D) run m4
if [ "$need_apt" = 1 ]; then
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq \
        openfoam openfoam-examples openmpi-bin python3 python3-venv python3-pip gcc libc6-dev m4 \
        >/dev/null
fi

python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' || {
    echo "lptfoam needs Python >= 3.11 (found $(python3 --version))" >&2; exit 1; }

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".${extras}"
echo "lptfoam installed in $(pwd)/.venv ($(.venv/bin/lptfoam --version))"
