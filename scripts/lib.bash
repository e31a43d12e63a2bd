# Shared by scripts/test, scripts/demo and scripts/ridge_dem: Debian packages and the catkin build.
# Debian's ROS lives under /usr; a pyenv python3 earlier on PATH lacks the ROS Python modules.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The catkin workspace lives outside the repository, one per checkout (RIDGE_WORKSPACE overrides):
# inside the package, rosrun finds the built ridge_dem and force_plot twice, beside the scripts of
# the same names, and asks which to run; under the package's build/ it finds no binary at all.
WORKSPACE="${RIDGE_WORKSPACE:-${XDG_CACHE_HOME:-${HOME}/.cache}/ice_ridge_dem/$(basename "${REPO_ROOT}")-$(printf '%s' "${REPO_ROOT}" | sha1sum | cut -c1-8)}"
DEVEL_SETUP="${WORKSPACE}/devel/setup.bash"
# OpenMP threads that wait at a barrier spin 10 000 times before they sleep, not libgomp's default
# 300 000: on a quiet machine the same speed, on a shared one (rviz, builds) 3-10x faster, since a
# spinning thread no longer holds a core while its partner waits to be scheduled
# (docs/benchmarks.md, "Threads on a shared machine"). A value already set is kept.
export GOMP_SPINCOUNT="${GOMP_SPINCOUNT:-10000}"
# malloc advises the kernel to back what it maps with transparent huge pages (2 MiB; glibc 2.35
# on): fewer TLB misses in the step's columns, the paper punch about 2 % and a million-block bed
# 3-5 % faster (docs/benchmarks.md, "Huge pages"). A hugetlb tunable already set is kept
# (glibc.malloc.hugetlb=0 turns it off).
case "${GLIBC_TUNABLES:-}" in
  *glibc.malloc.hugetlb=*) ;;
  *) export GLIBC_TUNABLES="${GLIBC_TUNABLES:+${GLIBC_TUNABLES}:}glibc.malloc.hugetlb=1" ;;
esac

# Every command the README, the scripts and the tests call comes from one of these (checked in a
# fresh debootstrap chroot, docs/contributing.md): rosbash gives rosrun,
# rospack-tools rospack, python3-roslaunch roscore and roslaunch; the python3-*-msgs packages let
# rostopic echo and rosbag read /tf, the wrench, the markers and /clock.
RIDGE_PACKAGES=(
  build-essential cmake catkin ros-base-dev libroscpp-dev librosbag-dev python3-rosbag
  python3-rostest librostest-dev python3-roslaunch python3-rostopic python3-rosservice python3-rospy
  rosbash rospack-tools python3-rosnode python3-rosparam python3-rospkg python3-rosmaster
  libvisualization-msgs-dev libtf2-ros-dev libstd-srvs-dev libgeometry-msgs-dev libros-rosgraph-msgs-dev
  python3-std-srvs python3-visualization-msgs python3-geometry-msgs python3-tf2-msgs python3-rosgraph-msgs
  python3-std-msgs ros-message-generation libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libactionlib-dev libactionlib-msgs-dev python3-actionlib python3-actionlib-msgs
  libdiagnostic-updater-dev libdiagnostic-msgs-dev python3-diagnostic-msgs
  libeigen3-dev libyaml-cpp-dev libgtest-dev libbenchmark-dev nlohmann-json3-dev
  python3-matplotlib python3-yaml python3-numpy "python3-vtk9|python3-paraview"
  parallel slurmctld slurmd slurm-client munge
)

# Installs whichever of RIDGE_PACKAGES (and any extra arguments) is missing.
ensure_packages() {
  local missing=()
  local pkg
  local alternative found
  # "a|b": either package will do (python3-vtk9 and python3-paraview, which conflict, both give
  # VTK's Python modules to the tests); the first is installed when neither is.
  for pkg in "${RIDGE_PACKAGES[@]}" "$@"; do
    found=0
    for alternative in ${pkg//|/ }; do
      if dpkg-query -W -f='${Status}' "$alternative" 2>/dev/null | grep -q 'install ok installed'; then
        found=1
        break
      fi
    done
    [ "${found}" -eq 1 ] || missing+=("${pkg%%|*}")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "Installing Debian packages: ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: packages are missing and this is not root: apt-get install ${missing[*]}" >&2
    return 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# Builds the package in WORKSPACE, a catkin workspace whose source space is the repository itself.
build_workspace() {
  # The workspace of earlier versions, inside the package: its binaries would make rosrun ask again.
  if [ -d "${REPO_ROOT}/.catkin_ws" ] && [ "${WORKSPACE}" != "${REPO_ROOT}/.catkin_ws" ]; then
    echo "Removing the old in-package workspace ${REPO_ROOT}/.catkin_ws (the build is now in ${WORKSPACE})" >&2
    rm -rf "${REPO_ROOT}/.catkin_ws"
  fi
  mkdir -p "${WORKSPACE}" "${REPO_ROOT}/build"
  local log="${REPO_ROOT}/build/build.log"
  if ! (cd "${WORKSPACE}" && catkin_make -j2 --source "${REPO_ROOT}" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
        -DPython3_EXECUTABLE=/usr/bin/python3 \
        -DCMAKE_BUILD_TYPE=Release -DRIDGE_NATIVE_KERNEL=ON "$@") \
      >"${log}" 2>&1; then
    tail -n 60 "${log}" >&2
    echo "error: the build failed; full log in ${log}" >&2
    return 1
  fi
}

# Sets up ROS and the built package in this shell.
source_workspace() {
  set +u
  # shellcheck disable=SC1090
  source "${DEVEL_SETUP}"
  set -u
}
