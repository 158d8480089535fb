"""The FMI 2.0 co-simulation API through fmpy's low-level FMU2Slave: call sequences, bad values,
FMU state, instances, threads, reset and logging (fmi2-cs-checklist.md, issue 4)."""

import ctypes
import json
import math
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from fmpy.fmi2 import (
    fmi2DoStepStatus,
    fmi2FMUstate,
    fmi2LastSuccessfulTime,
    fmi2PendingStatus,
    fmi2Terminated,
)

from support import (
    CYCLE,
    DECLARED_CATEGORIES,
    ENUMS,
    DISCARD,
    ERROR,
    MD,
    OK,
    REALS,
    VARS,
    WARNING,
    Slave,
    library,
    make_callbacks,
    status_of,
)

H = 0.01  # communication step [s]


def started(**kw):
    s = Slave(**kw)
    assert s.start() == OK, s.log
    return s


# --- instantiation --------------------------------------------------------------------------


def test_wrong_guid_gives_null_with_a_reason():
    s = Slave(instantiate=False, guid="{00000000-1111-2222-3333-444444444444}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.fmu.instantiate(callbacks=s.callbacks)
    assert any("different builds" in m for m in s.messages(ERROR, "logStatusError")), s.log


def test_model_exchange_and_missing_arguments_give_null():
    s = Slave(instantiate=False)
    f = s.fmu.fmi2Instantiate
    guid = MD.guid.encode()
    assert f(b"me", 0, guid, b"", ctypes.byref(s.callbacks), 0, 0) is None
    assert any("Co-Simulation only" in m for m in s.messages(ERROR)), s.log
    assert f(b"", 1, guid, b"", ctypes.byref(s.callbacks), 0, 0) is None
    assert f(None, 1, guid, b"", ctypes.byref(s.callbacks), 0, 0) is None
    assert f(b"x", 1, None, b"", ctypes.byref(s.callbacks), 0, 0) is None
    assert f(b"x", 1, guid, b"", None, 0, 0) is None


@pytest.mark.parametrize(
    "location",
    [None, b"", b"file:///nonexistent/resources", b"file:///tmp/a%20b/resources/", b"file:/tmp", b"not a uri"],
)
def test_any_resource_location_is_accepted(location):
    s = Slave(instantiate=False)
    c = s.fmu.fmi2Instantiate(b"res", 1, MD.guid.encode(), location, ctypes.byref(s.callbacks), 0, 0)
    assert c is not None, s.log
    s.fmu.component = c
    assert s.start() == OK
    assert s.step(0.0, H) == OK
    s.free()


# --- call sequences ---------------------------------------------------------------------------


def test_illegal_call_sequences_are_refused_and_leave_the_instance_usable():
    s = Slave()
    fmu = s.fmu
    d = s.vr("piston.diameter")
    assert s.step(0.0, H) == ERROR
    assert "illegal call sequence" in s.log[-1][2]
    assert status_of(fmu.exitInitializationMode) == ERROR
    assert status_of(fmu.terminate) == ERROR
    assert status_of(fmu.getReal, [d]) == ERROR, "getters are not allowed in Instantiated"
    assert status_of(fmu.getRealStatus, fmi2LastSuccessfulTime) == ERROR
    assert status_of(fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(fmu.setupExperiment, None, 0.0, 2.0) == OK, "may be called again"
    assert status_of(fmu.enterInitializationMode) == OK
    assert status_of(fmu.setupExperiment, None, 0.0, None) == ERROR
    assert status_of(fmu.enterInitializationMode) == ERROR
    assert s.step(0.0, H) == ERROR
    assert status_of(fmu.exitInitializationMode) == OK
    assert status_of(fmu.exitInitializationMode) == ERROR
    assert s.step(0.0, H) == OK
    before = s.reals()
    assert status_of(fmu.terminate) == OK
    assert s.reals() == before, "final values stay readable after fmi2Terminate"
    assert s.step(H, H) == ERROR
    assert status_of(fmu.terminate) == ERROR
    assert s.set(T_cold=80.0) == ERROR
    assert all(c == "logStatusError" for st, c, _ in s.log if st == ERROR)
    s.free()


def test_setting_outputs_time_and_fixed_parameters_after_initialization_is_refused():
    s = started()
    assert s.set(pressure=1e5) == ERROR
    assert "is an output" in s.log[-1][2]
    assert s.set(time=1.0) == ERROR
    assert "independent" in s.log[-1][2]
    assert s.set(piston__diameter=0.015) == ERROR
    assert "fixed parameter" in s.log[-1][2]
    assert s.set(substeps=720) == ERROR
    assert s.set(losses__shuttle=False) == ERROR
    assert s.set(gas=2) == ERROR
    assert s.get("piston.diameter", "substeps", "losses.shuttle", "gas") == [0.014, 360, True, 1]
    assert s.set(T_cold=80.0, speed=150.0) == OK, "inputs are settable at a communication point"
    assert s.step(0.0, H) == OK
    s.free()


def test_non_finite_values_are_refused_naming_the_variable():
    """A non-finite value is discarded like one out of range: nothing was set, the instance
    steps on (a strict importer that stops on fmi2Error need not)."""
    s = Slave()
    assert s.start() == OK
    for value in (math.nan, math.inf, -math.inf):
        assert s.set(speed=value) == DISCARD
        assert "'speed'" in s.log[-1][2] and "not a finite number" in s.log[-1][2], s.log[-1]
    assert s.get("speed") == pytest.approx(188.49555921538757)
    s2 = Slave()
    assert s2.set(regenerator__porosity=math.nan) == DISCARD
    assert "'regenerator.porosity'" in s2.log[-1][2]
    assert s2.start() == OK, "the refused NaN changed nothing"
    assert s.step(0.0, H) == OK, "the instance steps on after the refusal"
    s.free()
    s2.free()


def test_values_outside_min_max_or_the_enumeration_are_discarded():
    s = Slave()
    assert s.set(piston__diameter=-0.01) == DISCARD
    assert "below its minimum 0.0001" in s.log[-1][2]
    assert s.log[-1][:2] == (DISCARD, "logStatusDiscard")
    assert s.set(regenerator__porosity=1.5) == DISCARD
    assert "above its maximum 0.99" in s.log[-1][2]
    assert s.set(substeps=2) == DISCARD
    assert s.set(gas=9) == DISCARD
    assert "not an item of Species" in s.log[-1][2]
    assert s.set(T_cold=-5.0) == DISCARD
    assert s.start() == OK
    assert s.get("piston.diameter", "regenerator.porosity", "substeps", "gas") == [0.014, 0.668034111, 360, 1]
    s.free()


def test_unknown_value_references_are_refused():
    s = started()
    fmu = s.fmu
    for call, args in [
        (fmu.getReal, ([9999],)),
        (fmu.setReal, ([9999], [1.0])),
        (fmu.getInteger, ([9999],)),
        (fmu.setInteger, ([9999], [1])),
        (fmu.getBoolean, ([9999],)),
        (fmu.setBoolean, ([9999], [1])),
        (fmu.getString, ([0],)),
        (fmu.setString, ([0], ["x"])),
    ]:
        assert status_of(call, *args) == ERROR, call
        assert "unknown" in s.log[-1][2]
    assert "unknown Real value reference 9999" in s.messages(ERROR)[0]
    # a batch with one unknown element is refused whole
    assert status_of(fmu.setReal, [s.vr("T_cold"), 9999], [80.0, 1.0]) == ERROR
    assert s.get("T_cold") == 77.0
    assert status_of(fmu.getReal, []) == OK
    assert status_of(fmu.getString, []) == OK
    s.free()


def test_batched_gets_of_every_variable_in_any_order_with_duplicates():
    s = started()
    assert s.step(0.0, H) == OK
    by_type = {}
    for v in MD.variables:
        by_type.setdefault("Integer" if v.type == "Enumeration" else v.type, []).append(v.value_reference)
    get = {"Real": s.fmu.getReal, "Integer": s.fmu.getInteger, "Boolean": s.fmu.getBoolean}
    for kind, vrs in by_type.items():
        forward = get[kind](vrs)
        mixed = list(reversed(vrs)) + vrs[:3]
        assert get[kind](mixed) == list(reversed(forward)) + forward[:3]
        if kind == "Boolean":
            assert set(forward) <= {0, 1}
    assert s.get("time") == pytest.approx(H)
    assert all(math.isfinite(x) for x in s.reals())
    s.free()


# --- initialization ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "values, name",
    [
        # Each value is inside its declared range (a value outside is refused at the set call);
        # together with the others it breaks a consistency condition that no range can declare.
        ({"regenerator.inner_diameter": 0.005}, "regenerator.inner_diameter"),
        ({"conduction.inner_diameter": 0.007}, "conduction.inner_diameter"),
        ({"displacer.rod_diameter": 0.007}, "displacer.rod_diameter"),
        ({"dead_volume.compression": 0.0, "dead_volume.expansion": 0.0}, "dead_volume.compression"),
    ],
)
def test_invalid_parameters_are_refused_at_exit_initialization_and_can_be_fixed(values, name):
    s = Slave()
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set_values(values) == OK
    assert status_of(s.fmu.exitInitializationMode) == ERROR
    message = s.log[-1][2]
    value = next(iter(values.values()))
    assert name in message and f"{value:g}" in message and "allowed" in message, message
    assert "stays in Initialization Mode" in message
    assert s.step(0.0, H) == ERROR
    fixed = {k: VARS[k].start for k in values}
    assert s.set_values({k: float(v) for k, v in fixed.items()}) == OK
    assert status_of(s.fmu.exitInitializationMode) == OK
    assert s.step(0.0, H) == OK
    s.free()


def test_outputs_in_initialization_mode_are_those_after_it():
    s = Slave()
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set(T_cold=90.0) == OK
    during = s.reals()
    assert status_of(s.fmu.exitInitializationMode) == OK
    assert s.reals() == during
    assert s.get("cycle.net_cooling_power") > 0
    s.free()


def test_a_correlation_range_notice_comes_once_and_informs():
    s = Slave()
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set(T_cold=30.0) == OK
    assert status_of(s.fmu.exitInitializationMode) == OK, "a notice does not change the status"
    notices = s.messages(OK, "logNoticeRange")
    assert len(notices) == 1 and "T_cold" in notices[0], s.log
    statuses = [s.step(k * H, H) for k in range(20)]
    assert set(statuses) == {OK}
    assert s.set(T_cold=35.0) == OK
    assert s.step(20 * H, H) == OK, "the same reason is told once per simulation"
    assert len(s.messages(category="logNoticeRange")) == 1
    assert not s.messages(WARNING)
    s.free()


def test_notice_status_escalates_notices():
    s = Slave()
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set(T_cold=30.0, notice_status=ENUMS["NoticeStatus"]["warning"]) == OK
    assert status_of(s.fmu.exitInitializationMode) == WARNING
    assert len(s.messages(WARNING, "logNoticeRange")) == 1, s.log
    assert s.step(0.0, H) == OK, "the instance goes on"
    s.free()


# --- stepping -----------------------------------------------------------------------------------


def test_do_step_refuses_bad_steps_and_tolerates_round_off():
    s = Slave()
    assert s.start(stop_time=0.1) == OK
    for h in (0.0, -H, math.nan, math.inf):
        assert s.step(0.0, h) == ERROR
    assert "communicationStepSize" in s.log[-1][2]
    assert s.step(0.5, H) == ERROR
    assert "does not continue the last step" in s.log[-1][2]
    assert s.step(math.nan, H) == ERROR
    assert s.get("time") == 0.0, "refused steps change nothing"
    assert s.step(1e-12, H) == OK, "round-off in the communication point is tolerated"
    t = H
    for _ in range(9):  # 10 steps of 0.01 add up to 0.1 with round-off
        assert s.step(t, H) == OK
        t += H
    assert s.get("time") == pytest.approx(0.1, abs=1e-12)
    assert s.step(t, H) == ERROR
    assert "past stopTime" in s.log[-1][2]
    assert status_of(s.fmu.getRealStatus, fmi2LastSuccessfulTime) == OK
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.1, abs=1e-12)
    s.free()


def test_variable_steps_and_a_shortened_last_step():
    s = started()
    t = 0.0
    for h in (0.001, 0.05, 1 / 30, 0.0999999999999987, 0.3):
        assert s.step(t, h) == OK
        t += h
    assert s.get("time") == pytest.approx(t, rel=1e-15)
    s.free()


def test_t_cold_above_t_hot_steps():
    # Every input inside its declared range simulates: T_cold above T_hot is a regime, not an
    # error. Its notice is logged once, under logNoticeRegime, and the step returns fmi2OK.
    s = started()
    assert s.step(0.0, H) == OK
    before = s.reals()
    assert s.set(T_cold=300.0) == OK
    assert s.step(H, H) == OK
    assert len(s.messages(OK, "logNoticeRegime")) == 1, s.log
    assert s.get("time") == pytest.approx(2 * H)
    assert all(math.isfinite(x) for x in s.reals())
    assert s.reals() != before
    s.free()


def test_status_functions():
    s = started()
    fmu = s.fmu
    assert s.step(0.0, H) == OK
    assert fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(H)
    assert fmu.getBooleanStatus(fmi2Terminated) == 0
    for call, kind in [
        (fmu.getStatus, fmi2DoStepStatus),
        (fmu.getStatus, fmi2PendingStatus),
        (fmu.getRealStatus, fmi2DoStepStatus),
        (fmu.getIntegerStatus, fmi2DoStepStatus),
        (fmu.getBooleanStatus, fmi2DoStepStatus),
        (fmu.getStringStatus, fmi2PendingStatus),
    ]:
        assert status_of(call, kind) == DISCARD, (call, kind)
        assert s.log[-1][0] == DISCARD
    assert status_of(fmu.terminate) == OK
    assert fmu.getBooleanStatus(fmi2Terminated) == 1
    s.free()


def test_unsupported_functions_return_error_and_log():
    s = started()
    lib = library()
    c = ctypes.c_void_p(s.fmu.component)  # a pointer, not a C int
    vr = (ctypes.c_uint * 1)(s.vr("pressure"))
    order = (ctypes.c_int * 1)(1)
    value = (ctypes.c_double * 1)()
    calls = [
        ("fmi2GetRealOutputDerivatives", (c, vr, 1, order, value)),
        ("fmi2SetRealInputDerivatives", (c, vr, 1, order, value)),
        ("fmi2GetDirectionalDerivative", (c, vr, 1, vr, 1, value, value)),
        ("fmi2CancelStep", (c,)),
        ("fmi2EnterEventMode", (c,)),
        ("fmi2NewDiscreteStates", (c, None)),
        ("fmi2EnterContinuousTimeMode", (c,)),
        ("fmi2CompletedIntegratorStep", (c, 1, None, None)),
        ("fmi2SetTime", (c, ctypes.c_double(0.0))),
        ("fmi2SetContinuousStates", (c, value, 1)),
        ("fmi2GetDerivatives", (c, value, 1)),
        ("fmi2GetEventIndicators", (c, value, 1)),
        ("fmi2GetContinuousStates", (c, value, 1)),
        ("fmi2GetNominalsOfContinuousStates", (c, value, 1)),
    ]
    for name, args in calls:
        f = getattr(lib, name)
        f.restype = ctypes.c_int
        assert f(*args) == ERROR, name
        assert s.log[-1][2].startswith(f"{name}: not supported"), s.log[-1]
    assert s.step(0.0, H) == OK, "the instance is still usable"
    s.free()


def test_null_pointers_are_refused():
    s = started()
    lib = library()
    c = ctypes.c_void_p(s.fmu.component)  # a pointer, not a C int
    get = lib.fmi2GetReal
    get.restype = ctypes.c_int
    assert get(c, None, 3, None) == ERROR
    assert "vr is NULL" in s.log[-1][2]
    assert get(c, None, 0, None) == OK
    assert get(None, None, 0, None) == ERROR
    state = lib.fmi2SetFMUstate
    state.restype = ctypes.c_int
    assert state(c, None) == ERROR
    lib.fmi2FreeInstance(None)
    s.free()


# --- FMU state ----------------------------------------------------------------------------------


def trajectory(s, t0, n):
    return s.run(t0, H, n)


def test_state_restore_continues_bit_identically():
    s = started()
    s.run(0.0, H, 50)
    state = s.fmu.getFMUstate()
    first = trajectory(s, 0.5, 50)
    assert s.set(T_cold=90.0) == OK, "changes after the snapshot are undone by the restore"
    s.run(1.0, H, 3)
    s.fmu.setFMUstate(state)
    assert s.get("time") == pytest.approx(0.5)
    assert trajectory(s, 0.5, 50) == first
    blob = s.fmu.serializeFMUstate(state)
    other = Slave(name="other")
    copy = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(copy)
    assert trajectory(other, 0.5, 50) == first, "a serialized state continues bit-identically in another instance"
    assert other.fmu.serializeFMUstate(copy) == blob
    s.fmu.freeFMUstate(state)
    other.fmu.freeFMUstate(copy)
    s.free()
    other.free()


def test_get_fmu_state_overwrites_a_given_state_in_place():
    s = started()
    state = s.fmu.getFMUstate()
    address = state.value
    s.run(0.0, H, 5)
    assert s.fmu.fmi2GetFMUstate(s.fmu.component, ctypes.byref(state)) == OK
    assert state.value == address
    after = s.reals()
    s.run(5 * H, H, 5)
    s.fmu.setFMUstate(state)
    assert s.reals() == after
    s.fmu.freeFMUstate(state)
    assert not state.value, "fmi2FreeFMUstate sets the state to NULL"
    s.fmu.freeFMUstate(state)  # freeing NULL is ignored
    s.free()


CHILD = r"""
import json, sys
from support import Slave
s = Slave(name="child")
assert s.start() == 0
s.run(0.0, 0.01, 30)
state = s.fmu.getFMUstate()
open(sys.argv[2], "wb").write(s.fmu.serializeFMUstate(state))
rows = s.run(0.3, 0.01, 30)
json.dump([[x.hex() for x in r] for r in rows], open(sys.argv[3], "w"))
"""


def test_a_serialized_state_restores_in_another_process(tmp_path):
    blob_path, rows_path = tmp_path / "state.bin", tmp_path / "rows.json"
    subprocess.run(
        [sys.executable, "-c", CHILD, "-", str(blob_path), str(rows_path)],
        check=True, cwd=Path(__file__).parent,  # python -c imports from the working directory
    )
    expected = [[float.fromhex(x) for x in r] for r in json.loads(rows_path.read_text())]
    s = Slave(name="parent")
    state = s.fmu.deSerializeFMUstate(blob_path.read_bytes())
    s.fmu.setFMUstate(state)
    assert s.get("time") == pytest.approx(0.3)
    assert s.run(0.3, H, 30) == expected
    s.fmu.freeFMUstate(state)
    s.free()


def test_corrupted_or_truncated_states_are_refused():
    s = started()
    s.run(0.0, H, 3)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    bad = [b"", b"garbage", blob[:-1], blob[: len(blob) // 2], blob + b"\0"]
    for i in (0, 9, 20, len(blob) // 2, len(blob) - 2):
        flipped = bytearray(blob)
        flipped[i] ^= 0xFF
        bad.append(bytes(flipped))
    for b in bad:
        assert status_of(s.fmu.deSerializeFMUstate, b) == ERROR
        assert "fmi2DeSerializeFMUstate" in s.log[-1][2] and "refused" in s.log[-1][2]
    good = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(good)
    assert s.get("time") == pytest.approx(3 * H)
    size = ctypes.c_size_t()
    assert s.fmu.fmi2SerializedFMUstateSize(s.fmu.component, state, ctypes.byref(size)) == OK
    small = ctypes.create_string_buffer(size.value - 1)
    assert status_of(s.fmu.fmi2SerializeFMUstate, s.fmu.component, state, small, size.value - 1) == ERROR
    assert "too small" in s.log[-1][2]
    s.fmu.freeFMUstate(state)
    s.fmu.freeFMUstate(good)
    s.free()


# --- instances, threads, reset ------------------------------------------------------------------


def reference(values, n=40, name="ref"):
    s = Slave(name=name)
    assert s.start(values=values) == OK
    rows = s.run(0.0, H, n)
    s.free()
    return rows


def test_two_instances_are_independent():
    a, b = Slave(name="a"), Slave(name="b")
    assert a.start(values={"T_cold": 77.0}) == OK
    assert b.start(values={"T_cold": 100.0, "piston.stroke": 0.0025}) == OK
    rows_a, rows_b = [], []
    for k in range(40):
        assert a.step(k * H, H) == OK
        assert b.step(k * H, H) == OK
        rows_a.append(a.reals())
        rows_b.append(b.reals())
    assert rows_a == reference({"T_cold": 77.0})
    assert rows_b == reference({"T_cold": 100.0, "piston.stroke": 0.0025})
    assert rows_a != rows_b
    a.free()
    b.free()


def test_instances_created_on_one_thread_step_concurrently_on_others():
    cases = [{"T_cold": 60.0 + 10 * k} for k in range(4)]
    slaves = [Slave(name=f"t{k}") for k in range(len(cases))]
    for s, values in zip(slaves, cases):
        assert s.start(values=values) == OK
    results = [None] * len(slaves)
    errors = []

    def work(k):
        try:
            results[k] = slaves[k].run(0.0, H, 40)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(slaves))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for values, rows in zip(cases, results):
        assert rows == reference(values)
    for s in slaves:
        s.free()


def test_reset_restores_every_start_value_and_flag():
    fresh = Slave(name="fresh")
    assert fresh.start() == OK
    expected_start = fresh.reals()
    expected = fresh.run(0.0, H, 20)
    s = Slave(name="reused")
    assert s.start(start_time=0.5, stop_time=0.6, values={"T_cold": 90.0, "piston.stroke": 0.003, "substeps": 720}) == OK
    s.run(0.5, H, 5)
    assert status_of(s.fmu.terminate) == OK
    assert status_of(s.fmu.reset) == OK
    assert s.step(0.0, H) == ERROR, "after reset the instance is Instantiated again"
    assert s.start() == OK
    assert s.reals() == expected_start
    assert s.run(0.0, H, 20) == expected
    # reset is also the way out of Initialization Mode with invalid parameters
    assert status_of(s.fmu.reset) == OK
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set(regenerator__inner_diameter=0.005) == OK  # in range, inconsistent
    assert status_of(s.fmu.exitInitializationMode) == ERROR
    assert status_of(s.fmu.reset) == OK
    assert s.start() == OK
    assert s.run(0.0, H, 20) == expected
    fresh.free()
    s.free()


# --- logging ------------------------------------------------------------------------------------


def test_logger_categories_and_debug_logging():
    s = Slave(name="logging", logging_on=False)
    assert s.start() == OK
    assert s.messages(category="logFmiCalls") == [], "loggingOn = false: no call traces"
    s.step(1.0, H)
    assert s.log[-1][:2] == (ERROR, "logStatusError"), "errors are logged without loggingOn"
    assert s.environments == {s.key}, "the logger gets the componentEnvironment of fmi2Instantiate"
    assert set(s.names) == {"logging"}
    s.fmu.setDebugLogging(True, ["logFmiCalls"])
    s.step(0.0, H)
    assert any(m.startswith("fmi2DoStep(currentCommunicationPoint = 0") for m in s.messages(OK, "logFmiCalls"))
    s.fmu.setDebugLogging(False, [])
    n = len(s.log)
    s.step(5.0, H)
    assert len(s.log) == n, "all categories off"
    s.fmu.setDebugLogging(True, ["logAll"])
    s.step(5.0, H)
    assert [c for _, c, _ in s.log[n:]] == ["logFmiCalls", "logStatusError"]
    assert status_of(s.fmu.setDebugLogging, True, ["logEvents"]) == ERROR
    assert "unknown log category 'logEvents'" in s.log[-1][2]
    assert all(c in DECLARED_CATEGORIES for _, c, _ in s.log)
    assert all(st in (OK, WARNING, DISCARD, ERROR) for st, _, _ in s.log), "never Pending"
    s.free()


def test_logging_on_at_instantiation_traces_calls():
    s = Slave(name="traced", logging_on=True)
    assert any(m.startswith("fmi2Instantiate(") for m in s.messages(OK, "logFmiCalls"))
    assert s.start() == OK
    traced = [m.split("(")[0] for m in s.messages(OK, "logFmiCalls")]
    assert traced[-3:] == ["fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode"]
    s.free()


def test_percent_signs_in_messages_are_escaped():
    s = Slave(name="percent")
    weird = "100%s%n%d%%x"
    assert status_of(s.fmu.setDebugLogging, True, [weird]) == ERROR
    # fmpy's C proxy ran vsnprintf on the message: an unescaped %s or %n would have read
    # missing varargs (a crash or garbage) instead of printing the name as given.
    assert f"unknown log category '{weird}'" in s.log[-1][2], s.log[-1]
    s.free()


def test_cycle_outputs_are_finite_and_consistent_after_steps():
    s = started()
    s.run(0.0, H, 10)
    values = dict(zip(CYCLE, [s.get(n) for n in CYCLE]))
    assert all(math.isfinite(v) for v in values.values())
    assert values["cycle.COP"] == pytest.approx(values["cycle.net_cooling_power"] / values["cycle.input_power"], rel=1e-12)
    assert len(REALS) > len(CYCLE)
    s.free()


def test_values_that_would_overflow_are_outside_the_declared_range():
    """A wire diameter of 1e-300 m would overflow the regenerator correlations: it is below the
    declared minimum and refused at the set call; the declared minimum itself simulates finitely,
    with every call fmi2OK (its validity notices are logged, not returned)."""
    s = Slave()
    assert status_of(s.fmu.setupExperiment, None, 0.0, None) == OK
    assert status_of(s.fmu.enterInitializationMode) == OK
    assert s.set(regenerator__wire_diameter=1e-300) == DISCARD
    assert "below its minimum" in s.log[-1][2], s.log[-1]
    assert s.set(regenerator__wire_diameter=float(VARS["regenerator.wire_diameter"].min)) == OK
    assert status_of(s.fmu.exitInitializationMode) == OK
    assert s.step(0.0, H) == OK
    assert all(math.isfinite(x) for x in s.reals())
    s.free()


def test_a_huge_step_is_whole_revolutions_and_returns_ok():
    """1e9 s at 3000 rpm (4.8e10 revolutions) at constant inputs: whole revolutions come from
    the revolution cache, so the step is taken in full, with fmi2OK and finite outputs."""
    s = Slave()
    assert s.start(values={"speed": 314.159}) == OK
    assert s.step(0.0, 1e9) == OK
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == 1e9
    assert all(x == x and abs(x) != float("inf") for x in s.reals())
    s.free()


def test_a_step_past_the_bound_of_work_stops_there_and_the_instance_goes_on():
    """With the lumped cold head at 10^6 substeps a revolution, each 0.05 s instant of the
    internal grid is a new operating point, a pass over 10^6 grid points: a 1e9 s step needs
    more than the bound of work per call (2.5e7 substeps), stops at an instant of the grid with
    fmi2Discard and the time reached (FMI 2.0 section 4.2.3), and the importer goes on."""
    s = Slave()
    values = {"speed": 314.159, "substeps": 1000000, "cold_head.model": 2}
    assert s.start(values=values) == OK
    assert s.step(0.0, 1e9) == DISCARD
    reached = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < reached < 1e9
    assert s.fmu.getBooleanStatus(fmi2Terminated) == 0
    assert any("bound of work per call" in m for m in s.messages(DISCARD, "logStatusDiscard")), s.log
    assert s.step(reached, H) == OK
    assert all(x == x and abs(x) != float("inf") for x in s.reals())
    s.free()
