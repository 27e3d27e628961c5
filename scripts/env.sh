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
