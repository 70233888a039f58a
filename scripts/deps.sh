# Sourced by scripts/run and scripts/test: installs the Debian 12 packages wallfollow needs.
WALLFOLLOW_PACKAGES=(cmake ninja-build g++ pkg-config libbox2d-dev libeigen3-dev libyaml-cpp-dev
  nlohmann-json3-dev libpng-dev libgtest-dev libgmock-dev libosmesa6-dev libstb-dev libgif-dev parallel
  python3)
# Extra packages for scripts/test: a throw-away Slurm for the cluster test (tests "slurm.array"),
# and ccache, which gives the pip test's build (python.pip_install) the libraries' objects of the
# build it runs in instead of compiling them a second time.
WALLFOLLOW_TEST_PACKAGES=(slurm-wlm munge python3-numpy python3-pytest python3-venv python3-dev
  pybind11-dev ccache)
# ROS 1 (Debian 12 ships it) for the ROS test (tests "ros1.sim"): a rosmaster, roslaunch, rospy,
# the message packages the nodes use, and genpy with the definitions gazebo_msgs is generated from.
WALLFOLLOW_ROS_PACKAGES=(python3-rospy python3-rosmaster python3-roslaunch python3-rostopic
  python3-rosgraph python3-rosnode python3-sensor-msgs python3-geometry-msgs python3-nav-msgs
  python3-tf2-msgs python3-std-srvs python3-std-msgs python3-rosgraph-msgs python3-genpy
  python3-genmsg ros-std-msgs ros-geometry-msgs)
# Extra packages for scripts/fuzz (libFuzzer comes with clang's runtime).
WALLFOLLOW_FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)
# Extra packages for scripts/check (formatting and static analysis).
WALLFOLLOW_CHECK_PACKAGES=(clang-format clang-tidy)

# Installs the missing packages of WALLFOLLOW_PACKAGES and of any extra list names given.
wallfollow_install_deps() {
  local missing=() wanted=("${WALLFOLLOW_PACKAGES[@]}")
  for list in "$@"; do
    local -n extra=$list
    wanted+=("${extra[@]}")
  done
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -eq 0 ]; then
    echo "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "missing Debian packages; run:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    return 1
  fi
}

# Configures and builds into $1 (Release).
wallfollow_build() {
  local dir=$1
  local launcher=()
  # ccache, when the machine has it, shares compiled objects between build folders and worktrees.
  # Its depend mode reads the compiler's own dependency file instead of running the preprocessor
  # once more, so a miss costs next to nothing.
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_DEPEND=${CCACHE_DEPEND:-true}
  fi
  cmake -S "$WALLFOLLOW_ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON "${launcher[@]}" "${@:2}" >/dev/null
  cmake --build "$dir" --parallel "$(nproc)"
}
