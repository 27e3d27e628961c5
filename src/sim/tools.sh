# Sourced by scripts/generate_world and scripts/benchmark_sim: builds the sim module alone, Release,
# into its own workspace (incremental: seconds) and puts its tools and libraries on the paths.
sim_tools_build() {
  local ws="${ACTIVE_HPE_SIM_WS:-/tmp/active_hpe_sim_ws}"
  mkdir -p "$ws"
  (cd "$ws" && colcon build --base-paths "$ACTIVE_HPE_ROOT" --build-base "$ws/build" --install-base "$ws/install" \
    --cmake-args -DCMAKE_BUILD_TYPE=Release -DACTIVE_HPE_MODULES=sim -DCATKIN_ENABLE_TESTING=OFF \
    > "$ws/build.log" 2>&1) || { echo "sim tools: build failed, see $ws/build.log" >&2; return 1; }
  SIM_TOOLS_BIN="$ws/install/active_hpe/lib/active_hpe"
  SIM_TOOLS_SETUP="$ws/install/setup.bash"
  # catkin installs libraries without an rpath.
  export LD_LIBRARY_PATH="$ws/install/active_hpe/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
}
