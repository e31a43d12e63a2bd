# source scripts/env.bash  (after a build): Debian's ROS and the built package in this shell,
# so that rosrun ice_ridge_dem ... and roslaunch ice_ridge_dem ... work.
# shellcheck disable=SC1091
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.bash"  # PATH, WORKSPACE
if [ -f "${DEVEL_SETUP}" ]; then
  source "${DEVEL_SETUP}"
else
  echo "env.bash: no build yet in ${WORKSPACE}; run scripts/test or scripts/demo first" >&2
fi
