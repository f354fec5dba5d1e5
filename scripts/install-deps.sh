#!/usr/bin/env bash
# Installs, with apt, every Debian package pourplan needs to build, test and benchmark.
# Idempotent: prints nothing and changes nothing when all of them are already present.
set -euo pipefail

PACKAGES=(
  build-essential   # g++ and make
  cmake             # build system (3.25 on bookworm)
  libeigen3-dev     # linear algebra
  libyaml-cpp-dev   # container and scene files
  nlohmann-json3-dev  # JSON outputs and table files
  libcli11-dev      # command line
  libtbb-dev        # oneTBB: parallel loops
  liburdfdom-dev    # URDF robot files (brings TinyXML and console_bridge)
  libtinyxml-dev    # URDF line numbers for malformed XML
  libconsole-bridge-dev  # urdfdom's log, captured into our error messages
  libfcl-dev        # FCL 0.7 signed distances (brings libccd and octomap)
  libccd-dev        # FCL's GJK / EPA
  liborocos-kdl-dev # KDL: the second kinematics implementation the tests and bench compare with
  libgtest-dev      # unit tests
  libgmock-dev      # matchers for unit tests
  libbenchmark-dev  # bench/ programs
  coinor-libipopt-dev  # Ipopt: the planner's outside reference in tests and bench
  pkgconf           # finds Ipopt (ipopt.pc)
)

# The web viewer's bundle is built with Node.js and npm (scripts/build-viewer.sh); Debian's
# are installed only when the machine has none.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

for option in "$@"; do
  case "$option" in
    # make fuzz: clang and its libFuzzer runtime.
    --fuzz) PACKAGES+=(clang libclang-rt-dev) ;;
    # make test: the browser the viewer's test drives headless (/usr/bin/chromium).
    --browser) PACKAGES+=(chromium) ;;
    *) echo "install-deps: unknown option '$option' (expected --fuzz or --browser)" >&2; exit 2 ;;
  esac
done

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
