# source scripts/env.bash  (after a build): Debian's ROS and the built package in this shell,
# so that rosrun ice_ridge_dem ... and roslaunch ice_ridge_dem ... work.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
_ridge_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -f "${_ridge_root}/.catkin_ws/devel/setup.bash" ]; then
  source "${_ridge_root}/.catkin_ws/devel/setup.bash"
else
  echo "env.bash: no build yet; run scripts/test or scripts/demo first" >&2
fi
unset _ridge_root
# The OpenMP barrier's spin before sleeping, as scripts/lib.bash sets it (README, "Threads on a
# shared machine"); a value already set is kept.
export GOMP_SPINCOUNT="${GOMP_SPINCOUNT:-10000}"
