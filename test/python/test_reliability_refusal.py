import sys

from active_hpe.reliability.refusal import start_refused


def python(code):
    return [sys.executable, "-c", code]


def test_a_node_that_exits_naming_the_parameter_refused():
    refusal = start_refused(python("import sys; print('parameter ~resolution must be > 0', file=sys.stderr); "
                                   "sys.exit(1)"), timeout=10.0)
    assert refusal.returncode == 1
    assert refusal.refused_naming("~resolution")
    assert not refusal.refused_naming("~max_range")


def test_a_clean_exit_is_no_refusal():
    assert not start_refused(python("print('parameter ~resolution')"), timeout=10.0).refused_naming("~resolution")


def test_a_node_that_keeps_running_is_killed_and_did_not_refuse():
    refusal = start_refused(python("import time; print('parameter ~resolution', flush=True); time.sleep(30)"),
                            timeout=1.0)
    assert refusal.returncode is None
    assert "~resolution" in refusal.output and not refusal.refused_naming("~resolution")
