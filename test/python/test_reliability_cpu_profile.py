import os
import threading
import time

import pytest

from active_hpe.reliability.cpu_profile import (OTHER_THREADS, ComponentCpu, cpu_per_sim_second, profile_markdown,
                                                read_threads, thread_role)


def test_thread_roles_come_from_the_thread_names():
    assert thread_role("llvmpipe-0") == "rasterisation (llvmpipe threads)"
    assert thread_role("mediapipe/14733") == "BlazePose inference (mediapipe threads)"
    assert thread_role("python3") == OTHER_THREADS
    assert thread_role("llvmpipe-x") == OTHER_THREADS


def test_cpu_per_sim_second_sums_the_threads_of_a_role_and_skips_what_is_not_in_both_readings():
    before = {"/camera": {(1, "python3"): 1.0, (2, "llvmpipe-0"): 2.0, (3, "llvmpipe-1"): 2.0},
              "/gone": {(9, "python3"): 1.0}}
    after = {"/camera": {(1, "python3"): 1.5, (2, "llvmpipe-0"): 3.0, (3, "llvmpipe-1"): 2.5, (4, "python3"): 0.25},
             "/new": {(8, "python3"): 5.0}}
    rows = cpu_per_sim_second(before, after, sim_seconds=2.0)
    assert rows == [ComponentCpu("/camera", "rasterisation (llvmpipe threads)", 750.0),
                    ComponentCpu("/camera", OTHER_THREADS, 375.0)]
    with pytest.raises(ValueError, match="sim_seconds"):
        cpu_per_sim_second(before, after, 0.0)


def test_read_threads_sees_a_busy_thread_of_this_process():
    spun, release = threading.Event(), threading.Event()

    def spin():
        end = time.thread_time() + 0.3
        while time.thread_time() < end:
            pass
        spun.set()
        release.wait()   # alive at the second reading: an ended thread's CPU is in no reading

    before = read_threads(os.getpid())
    worker = threading.Thread(target=spin)
    worker.start()
    try:
        assert spun.wait(timeout=30.0)
        after = read_threads(os.getpid())
    finally:
        release.set()
        worker.join()
    busy = {thread: cpu for thread, cpu in after.items() if thread not in before}
    assert len(busy) == 1
    assert list(busy.values())[0] == pytest.approx(0.3, abs=0.1)
    rows = cpu_per_sim_second({"me": before}, {"me": after}, sim_seconds=1.0)
    assert rows[0].cpu_ms_per_sim_s >= 250.0


def test_profile_markdown_states_the_real_time_factor_and_the_shares():
    rows = [ComponentCpu("/camera_sim_node", "rasterisation (llvmpipe threads)", 600.0),
            ComponentCpu("/hpe_node", OTHER_THREADS, 400.0), ComponentCpu("/rosout", OTHER_THREADS, 0.1)]
    text = profile_markdown(rows, sim_seconds=10.0, wall_seconds=20.0, cores=2, title="dense")
    assert "real-time factor 0.50" in text
    assert "4000 ms of CPU on 2 cores, of which the loop used 1000 ms (25 %)" in text
    assert "| /camera_sim_node | rasterisation (llvmpipe threads) | 600 | 60.0 % |" in text
    assert "/rosout" not in text
    assert text.rstrip().endswith("| all | | 1000 | 100 % |")
