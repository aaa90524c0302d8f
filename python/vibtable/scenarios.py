"""The coupling scenarios that the example scripts and the tests run, as `System`s."""

from .cosim import System, build_companion
from .paths import TABLE_FMU

TABLE_RECORD = ["phi2_dot", "y1", "y1_ddot", "M", "omega0", "u_supply"]


def builtin_motor(table=TABLE_FMU):
    """The table alone with its built-in motor (the reference for the external drive)."""
    return System(fmus={"table": table}, record=[("table", v) for v in TABLE_RECORD])


def external_drive(table=TABLE_FMU, motor=None):
    """The table in external_torque mode, driven by the InductionMotor FMU."""
    motor = motor or build_companion("InductionMotor")
    return System(
        fmus={"table": table, "motor": motor},
        start={"table": {"external_torque": True}},
        connections=[("table", "phi2_dot", "motor", "w"), ("motor", "M", "table", "M_ext")],
        record=[("table", v) for v in TABLE_RECORD] + [("motor", "M")],
    )


def frequency_control(table=TABLE_FMU, controller=None, target=24.5, load_time=4.0, load=150.0):
    """A PI controller sets omega0, with V/f voltage u_supply, to reach a vertical acceleration
    amplitude; a load is put on the table at `load_time`."""
    controller = controller or build_companion("FrequencyController")
    return System(
        fmus={"table": table, "controller": controller},
        start={"controller": {"target": target}},
        connections=[("table", "y1_ddot", "controller", "acceleration"), ("controller", "omega0", "table", "omega0"),
                     ("controller", "u_supply", "table", "u_supply")],
        events=[(load_time, "table", "m_load", load)],
        record=[("table", v) for v in TABLE_RECORD] + [("controller", "amplitude")],
    )


def start_stop(table=TABLE_FMU, off_time=3.0):
    """Supply on at 0, off at `off_time`: run-up, operation, run-down through resonance."""
    return System(
        fmus={"table": table},
        events=[(off_time, "table", "u_supply", 0.0)],
        record=[("table", v) for v in TABLE_RECORD + ["F_found_y", "u_supply"]],
    )


# The two-way coupling with a foundation FMU: the table's loads drive the foundation, the
# foundation's motion and rates drive the table's isolators (model-notes 3b).
FOUNDATION_CONNECTIONS = [
    ("table", "F_found_x", "foundation", "F_x"),
    ("table", "F_found_y", "foundation", "F_y"),
    ("table", "M_found", "foundation", "M"),
    ("foundation", "x", "table", "x_found"),
    ("foundation", "y", "table", "y_found"),
    ("foundation", "phi", "table", "phi_found"),
    ("foundation", "x_dot", "table", "x_found_dot"),
    ("foundation", "y_dot", "table", "y_found_dot"),
    ("foundation", "phi_dot", "table", "phi_found_dot"),
]
FOUNDATION_RECORD = ["x", "y", "phi", "x_dot", "y_dot", "phi_dot", "E", "P_soil"]


def on_foundation(table=TABLE_FMU, foundation=None, k_soil=1.0e6, off_time=None, extra_record=()):
    """The table on the Foundation FMU (a block on soil springs and dampers), coupled both ways;
    the supply cut at `off_time` for a run-down (None: it stays on)."""
    foundation = foundation or build_companion("Foundation")
    record = [("table", v) for v in ["x1", "y1", "phi1", "phi2_dot", "x1_dot", "y1_dot", "phi1_dot", "M",
                                     "F_found_x", "F_found_y", "M_found", "P_motor", "P_dissipated", "E_mech",
                                     *extra_record]]
    return System(
        fmus={"table": table, "foundation": foundation},
        start={"foundation": {"k_soil": k_soil}},
        connections=list(FOUNDATION_CONNECTIONS),
        events=[] if off_time is None else [(off_time, "table", "u_supply", 0.0)],
        record=record + [("foundation", v) for v in FOUNDATION_RECORD],
    )
