# Sourced by the project's scripts: one place for the environment every command needs.
# Debian's python3 must come before the pyenv interpreter that shadows it on this kind of machine:
# catkin needs catkin_pkg and the nodes need rospy, which only Debian's python3 has.
ACTIVE_HPE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ACTIVE_HPE_ROOT
export ACTIVE_HPE_VENV="${ACTIVE_HPE_VENV:-$ACTIVE_HPE_ROOT/.venv}"
# The venv comes first even before scripts/setup has made it, so that later commands of the same
# shell use it.
export PATH="$ACTIVE_HPE_VENV/bin:/usr/bin:/bin:$PATH"
export VIRTUAL_ENV="$ACTIVE_HPE_VENV"
export ROS_HOME="${ROS_HOME:-$ACTIVE_HPE_ROOT/.ros}"
mkdir -p "$ROS_HOME"
export PYTHONDONTWRITEBYTECODE=1

# The path of one of the package's executables (a benchmark, a tool) after an incremental Release
# build of the project: the same build the tests use, so no tool runs stale or differently built code.
active_hpe_executable() {
  mkdir -p "$ACTIVE_HPE_ROOT/log"
  "$ACTIVE_HPE_ROOT/scripts/build" > "$ACTIVE_HPE_ROOT/log/executables_build.txt" 2>&1 ||
    { echo "$1: the build failed, see log/executables_build.txt" >&2; return 1; }
  echo "$ACTIVE_HPE_ROOT/build/active_hpe/devel/lib/active_hpe/$1"
}
