"""A scenario's pieces, assembled: the controller (with its model, contact QP, stepping law, recovery step and
the soles' floor), the gait, the initial state and the standing start.  Used by contourwalk.app.runner (which
builds every run from them) and the API."""

from __future__ import annotations

import importlib
import inspect
import sys
from dataclasses import fields

import numpy as np

from contourwalk.app.scenario import Scenario
from contourwalk.config.errors import ConfigError, ContourwalkWarning
from contourwalk.config.names import Output
from contourwalk.control.gait import Gait, GaitFamily, load_gait_or_family, resolve_gait_path
from contourwalk.control.manifold import ManifoldEvaluator
from contourwalk.hybrid.simulation import Simulation
from contourwalk.model.biped import Biped, yaw_state


def controller_class(type_: str, source: str | None = None):
    """The class a scenario's ``controller.type`` names: ``contouring``, ``baseline`` or ``module:Class``
    (a subclass of contourwalk.controllers.base.Controller, constructed as ``Class(biped, gait, s_d, kp=, kd=)``)."""
    from contourwalk.controllers.base import Controller

    if type_ == "contouring":
        from contourwalk.controllers.contouring import ContouringController

        return ContouringController
    if type_ == "baseline":
        from contourwalk.controllers.baseline import VelocityTrackingController

        return VelocityTrackingController
    mod_name, _, cls_name = type_.partition(":")
    try:
        mod = importlib.import_module(mod_name)
    except ImportError as exc:
        raise ConfigError(source, "controller.type", f"cannot import {mod_name!r} ({exc}); the module must be "
                                                     "importable (on sys.path / PYTHONPATH)") from None
    cls = getattr(mod, cls_name, None)
    if not (isinstance(cls, type) and issubclass(cls, Controller)):
        raise ConfigError(source, "controller.type", f"expected {cls_name!r} in {mod_name} to be a subclass of "
                                                     "contourwalk.controllers.base.Controller")
    return cls


def _accepts(cls, name: str) -> bool:
    """Whether ``cls(...)`` takes the keyword ``name`` (a user's controller need not)."""
    params = inspect.signature(cls).parameters
    return name in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def controller_gains(ctrl) -> tuple[np.ndarray, np.ndarray] | None:
    """(Kp, Kd) of eq. (13) as the controller declares them (its ``kp``, ``kd``), None when it declares none
    (a controller of the user's) or is a ContouringController whose ``command`` or ``compute`` is its own law."""
    from contourwalk.controllers.contouring import ContouringController

    if not (hasattr(ctrl, "kp") and hasattr(ctrl, "kd")):
        return None
    cls = type(ctrl)
    if isinstance(ctrl, ContouringController) and (cls.command is not ContouringController.command
                                                   or cls.compute is not ContouringController.compute):
        return None
    return np.asarray(ctrl.kp, float), np.asarray(ctrl.kd, float)


def make_controller(scn: Scenario, plant: Biped, gait: Gait, cls: type | None = None):
    """The scenario's controller (or one of class ``cls``), with its own model when the scenario asks for a
    mismatch."""
    settings = scn.file.controller
    scale = settings.model_mass_scale
    cbiped = plant if scale == 1.0 else Biped(plant.params.replace(mass_scale=plant.params.mass_scale * scale),
                                              support=plant.support)
    cls = cls or controller_class(settings.type, scn.source)
    kw = {}  # (the loop sets the condition check: Controller.set_condition_check)
    wc = scn.file.contact_qp()
    if wc is not None and _accepts(cls, "wrench_constraint"):  # the contact QP (contourwalk.control.contact_qp)
        from contourwalk.control.contact_qp import WrenchConstraint

        weight = cbiped.total_mass * cbiped.params.gravity  # (mu - mu_margin > 0: the schema's _friction_cone)
        kw["wrench_constraint"] = WrenchConstraint(
            cbiped, cop_margin=wc.cop_margin, mu=cbiped.params.friction - wc.mu_margin,
            torsion=wc.torsion, normal_min=wc.normal_min * weight)
    if plant.robot == "yaw" and settings.type == "contouring":  # the curved contour's 13 outputs
        from contourwalk.controllers.curved import CurvedContouringController

        cls, kw["contour"] = CurvedContouringController, scn.contour
    kp, kd = settings.gains()
    ctrl = cls(cbiped, gait, scn.s_d, kp=kp, kd=kd, **kw)
    return ctrl, cbiped


def load_gait_for(scn: Scenario, plant: Biped) -> Gait:
    path = resolve_gait_path(scn.file.gait, scn.base_dir)
    if not path.exists():
        raise ConfigError(scn.source, "gait", f"gait file not found: {path}")
    if scn.file.gait_model_check == "strict":
        return load_gait_or_family(path, expect_hash=plant.gait_hash())
    gait = load_gait_or_family(path)
    if gait.model_hash and gait.model_hash != plant.gait_hash():
        print(f"contourwalk: warning: {path} was made for model {gait.model_hash}, this one is {plant.gait_hash()}; "
              "its hybrid invariance does not carry over", file=sys.stderr)
    return gait


GROUND_SINK = 1e-4  # m


def initial_state(scn: Scenario, plant: Biped, gait: Gait):
    """Left stance at the scenario's phase, with the outputs y(0) = scenario errors and ẏ(0) = 0.

    The hip starts at x_h(0) = s_d(0) + position error; the stance foot is placed accordingly.
    """
    if plant.robot == "yaw":  # the 9-joint twin's state with both yaw hinges at zero (mjcf/README.md)
        twin = Biped(plant.params.replace(robot="paper"), support=plant.support)
        qpos, qvel = initial_state(scn, twin, gait)
        return yaw_state(twin, plant, qpos, qvel)
    ev = ManifoldEvaluator(plant, gait)
    theta = gait.theta0 + scn.file.initial.phase * gait.step_length
    s0, v0, a0 = scn.s_d(0.0)
    x_st = s0 - theta
    q0 = ev.configuration("L", theta, x_st)
    try:
        q0 = ev.solve_outputs(q0, "L", x_st, 0.0, scn.s_d, scn.file.initial.error_vector())
    except (ValueError, np.linalg.LinAlgError):
        raise ConfigError(scn.source, "initial.errors", "no configuration has these initial output errors") from None
    st = ev.state("L", theta, v0, a0, x_st=x_st, qpos=q0)
    qpos = st.qpos
    if scn.support == "contact":  # the stance sole 0.1 mm into the floor: MuJoCo generates no contact at a
        qpos[2] -= GROUND_SINK     # distance of exactly 0, and a foot without one falls at the first step
    return qpos, st.qvel


def scenario_warning(scn: Scenario, key: str, msg: str, stacklevel: int = 3) -> None:
    """A ContourwalkWarning naming the scenario's file and ``key`` (the command line prints it as one line)."""
    import warnings

    warnings.warn(ContourwalkWarning(f"{scn.source + ': ' if scn.source else ''}{key}: {msg}"), stacklevel=stacklevel)


def check_initial_feet(scn: Scenario, plant: Biped, qpos: np.ndarray) -> float | None:
    """On the ground, the two foot boxes' distance at t = 0 (m; None held); a ContourwalkWarning when they
    start through each other: the feet do not collide with each other in the model (mjcf/README.md), so such a
    run starts, and stays, where a real robot could not be."""
    if scn.support != "contact":
        return None
    from contourwalk.analysis.footprints import feet_distance

    gap = feet_distance(plant, qpos)
    if gap < 0.0:
        key = "initial.standing" if scn.file.initial.standing is not None else "initial.errors"
        scenario_warning(scn, key, f"the feet start {-gap * 1e3:.1f} mm through each other (they do not collide "
                                   "in the model); a y_h2sw error of minus the contour error keeps the swing "
                                   "foot where the gait puts it", stacklevel=4)
    return gap


def gait_lift_tol(gait) -> float:
    """The gait's (or its family members' largest) allowance for the old stance foot's downward corner
    speed at touchdown (m/s per m/s): what its optimizer held, -impact.old_stance_vz_min, else 0."""
    members = gait.members if isinstance(gait, GaitFamily) else [gait]
    return max([0.0] + [-float(g.margins.get("impact.old_stance_vz_min", 0.0)) + 1e-9 for g in members])


def capture_omega(ctrl) -> float:
    """ω = √(g/z_h) (1/s) of the linear inverted pendulum at the hip's height on the gait: the capture point's."""
    return float(np.sqrt(ctrl.biped.params.gravity / float(ctrl.gait.phi("L")(ctrl.gait.theta0)[6])))


def start_stepping(scn: Scenario, ctrl) -> None:
    """controller.stepping: the capture-point stepping law given to the contouring controller."""
    from contourwalk.config.quick_schema import TwoStepSection
    from contourwalk.config.validation import settings_of
    from contourwalk.control.stepping import CapturePointStepping, LateralCapture
    from contourwalk.control.two_step import TwoStep

    if not hasattr(ctrl, "start_stepping"):
        raise ConfigError(scn.source, "controller.stepping", "stepping needs the contouring controller")
    st, g = scn.file.controller.stepping_law(), ctrl.gait
    ls, y = st.lateral_law(), Output.Y_H  # the lateral capture step, with the contour row's rate target (ė*)
    lateral = None if ls is None else LateralCapture(
        **ls.model_dump(exclude={"width"}), width=2.0 * abs(g.y_land) if ls.width else 0.0,
        rate=float(ctrl.terms.catch_up[y]), kp_kd=float(ctrl.terms.kp[y] / ctrl.terms.kd[y]),
        step_time=g.step_length / max(float(ctrl.s_d(0.0)[1]), 0.1))
    two = settings_of(scn.file.controller.two_step, TwoStepSection)
    if lateral is not None and two is not None:  # the landing after a floor step (contourwalk.control.two_step)
        if lateral.width <= 0.0:
            raise ConfigError(scn.source, "controller.two_step", "two_step needs stepping.lateral.width (its floor)")
        half, inset = 0.5 * scn.file.model.foot_width, scn.file.model.foot_inset
        lateral.two_step = TwoStep(omega=capture_omega(ctrl), step_time=lateral.step_time, y_std=abs(g.y_std),
                                   inset=inset, gap=lateral.width - lateral.narrow - 2.0 * inset - half,
                                   **two.model_dump())
    ctrl.start_stepping(CapturePointStepping(omega=capture_omega(ctrl), gain=st.gain, deadband=st.deadband,
                                             max_step=(st.max_step, st.max_step), freeze=st.freeze, lateral=lateral))


def start_speed_gait(scn: Scenario, ctrl) -> None:
    """controller.speed_gait: a fast hip's step is its speed's member of the gait family (the contouring controller)."""
    if not hasattr(ctrl, "start_speed_gait"):
        raise ConfigError(scn.source, "controller.speed_gait", "speed_gait needs the contouring controller")
    if getattr(ctrl, "family", None) is None:
        raise ConfigError(scn.source, "controller.speed_gait", "speed_gait needs a gait family (gait: ground, ...)")
    ctrl.start_speed_gait(scn.file.controller.speed_gait_law().threshold)


def start_quick_step(scn: Scenario, ctrl) -> None:
    """controller.quick_step: a step whose capture point leaves the stance sole goes on as a shorter family member's."""
    from contourwalk.control.quick_step import QuickStep

    if not hasattr(ctrl, "start_quick_step"):
        raise ConfigError(scn.source, "controller.quick_step", "quick_step needs the contouring controller")
    if getattr(ctrl, "family", None) is None:
        raise ConfigError(scn.source, "controller.quick_step", "quick_step needs a gait family (gait: ground, ...)")
    ctrl.start_quick_step(QuickStep(omega=capture_omega(ctrl), **scn.file.controller.quick_step_law().model_dump()))


def start_settled_return(scn: Scenario, ctrl) -> None:
    """controller.settled_return: the contour row's catch-up rate raised once the hip follows its return
    (contourwalk.control.settled_return), given to the contouring controller (after catch_up and stepping)."""
    from contourwalk.config.names import Output
    from contourwalk.control.settled_return import SettledReturn

    key = "controller.settled_return"
    if not hasattr(ctrl, "start_settled_return"):
        raise ConfigError(scn.source, key, "settled_return needs the contouring controller")
    if float(ctrl.terms.catch_up[Output.Y_H]) <= 0.0:
        raise ConfigError(scn.source, key, "settled_return needs controller.catch_up.contour > 0 (the rate it raises)")
    sr = scn.file.controller.settled_return_law()
    if sr.rate <= float(ctrl.terms.catch_up[Output.Y_H]):
        raise ConfigError(scn.source, key, f"settled_return.rate ({sr.rate:g} m/s) must exceed catch_up.contour")
    ctrl.start_settled_return(SettledReturn(omega=capture_omega(ctrl), **sr.model_dump()))


def start_recovery(scn: Scenario, ctrl) -> None:
    """controller.recovery: the recovery step given to the contouring controller."""
    from contourwalk.control.recovery import RecoveryStep

    if not hasattr(ctrl, "start_recovery"):
        raise ConfigError(scn.source, "controller.recovery", "the recovery step needs the contouring controller")
    rc, p = scn.file.controller.recovery_law(), ctrl.biped.params
    names = {f.name for f in fields(RecoveryStep)}
    ctrl.start_recovery(RecoveryStep(omega=capture_omega(ctrl), heel=p.foot_forward - 0.5 * p.foot_length,
                                     **{k: v for k, v in rc.model_dump().items() if k in names}))


def start_rebase(scn: Scenario, ctrl) -> None:
    """controller.rebase: the new lateral swing row re-based after a wide step (contourwalk.control.rebase)."""
    from contourwalk.config.rebase_schema import RebaseSection
    from contourwalk.config.validation import settings_of
    from contourwalk.control.rebase import Rebase

    law = settings_of(scn.file.controller.rebase, RebaseSection)
    if not hasattr(ctrl, "start_rebase"):
        raise ConfigError(scn.source, "controller.rebase", "rebase needs the contouring controller")
    if law.sideways and scn.file.controller.observer() is None:  # (its sideways gate would never open)
        raise ConfigError(scn.source, "controller.rebase", "rebase.sideways needs controller.disturbance_observer")
    ctrl.start_rebase(Rebase(omega=capture_omega(ctrl), disturbance=ctrl.work.disturbance, **law.model_dump()))


def start_edge(scn: Scenario, ctrl) -> None:
    """controller.edge: the contact QP's CoP bound on the pushed edge after a sideways push (contourwalk.control.edge)."""
    from contourwalk.control.edge import EdgeBound

    wc, law = getattr(ctrl, "wrench_constraint", None), scn.file.controller.edge_law()
    if wc is None or not hasattr(ctrl, "work"):
        raise ConfigError(scn.source, "controller.edge", "edge needs the contouring controller with its contact QP")
    wc.edge = EdgeBound(wc, ctrl.work.disturbance, margin=law.margin, hold=law.hold, roll=law.roll)


def start_feet_apart(scn: Scenario, plant: Biped, ctrl) -> None:
    """controller.feet_apart: the soles' floor (contourwalk.control.feet_apart) given to the contouring controller, at
    f = 2 (inset + width/2) + gap, the sole-point distance across at which the soles' inner edges are ``gap`` apart."""
    from contourwalk.control.feet_apart import FeetApart

    fa = scn.file.controller.feet_apart_law()
    if not hasattr(ctrl, "start_feet_apart"):
        raise ConfigError(scn.source, "controller.feet_apart", "feet_apart needs the contouring controller")
    if plant.robot == "yaw" or not scn.contour.straight:
        raise ConfigError(scn.source, "controller.feet_apart", "feet_apart needs the straight line (its floor is "
                                                               "across the stance foot, whose frame the line's)")
    p = ctrl.biped.params
    ctrl.start_feet_apart(FeetApart(floor=2.0 * (p.foot_inset + 0.5 * p.foot_width) + fa.gap, band=fa.band,
                                    smooth=fa.smooth, wide=fa.wide, engage=fa.engage, hold=fa.hold,
                                    feet=(ctrl.biped.foot["L"], ctrl.biped.foot["R"])))


def start_hip_strategy(scn: Scenario, ctrl) -> None:
    """controller.hip_strategy: θ_rh's and z_h's weights in the contact QP lowered after a sideways push
    (contourwalk.control.hip_strategy), given to the contouring controller."""
    from contourwalk.control.hip_strategy import HipStrategy

    hs = scn.file.controller.hip_strategy_law()
    if not hasattr(ctrl, "start_hip_strategy") or getattr(ctrl, "wrench_constraint", None) is None:
        raise ConfigError(scn.source, "controller.hip_strategy", "hip_strategy needs the contouring controller "
                                                                 "with its contact QP (controller.wrench_constraint)")
    if scn.file.controller.observer() is None:
        raise ConfigError(scn.source, "controller.hip_strategy", "hip_strategy needs controller.disturbance_observer "
                                                                 "(it acts after a sideways push the observer feels)")
    ctrl.start_hip_strategy(HipStrategy(omega=capture_omega(ctrl), **hs.model_dump()))


def standing_summary(sim: Simulation) -> dict:
    """summary.json's keys of a standing start: the time in double support (s; the whole run where the
    trailing foot never lifted), whether the lift-off guard had to force it, and the trailing foot's
    slip, rotation, centre of pressure and friction while both feet stood."""
    if sim.trailing is None:
        return {"double_support_time": 0.0}
    t = sim.lift_off_time if sim.lift_off_time is not None else sim.d.time
    return {"double_support_time": float(t), "lift_off_forced": bool(sim.lift_off.forced),
            **sim.trailing.summary(sim.m.opt.timestep)}


def standing_start(scn: Scenario, plant: Biped, ctrl, gait):
    """A standing start (initial.standing): the double-support domain's plan and controller given to
    ``ctrl``; returns the keyframe's qpos and the lift-off guard (docs/ground.md)."""
    from contourwalk.control import standing
    from contourwalk.control.double_support import DoubleSupport, DoubleSupportQP
    from contourwalk.hybrid.domains import LiftOffGuard

    st, wc = scn.file.initial.standing, scn.file.contact_qp()
    if not hasattr(ctrl, "start_standing") or wc is None:
        raise ConfigError(scn.source, "initial.standing", "a standing start needs the contouring controller with "
                                                          "its contact QP (controller.wrench_constraint)")
    first = gait
    if isinstance(gait, GaitFamily):  # the blend for the speed at the first touchdown after lift-off
        first = gait.at(scn.s_d(st.lift_off)[1])
        for _ in range(3):
            first = gait.at(ctrl.touchdown_speed(st.lift_off, first.step_length))
    try:
        p = standing.plan(plant, first, scn.s_d, st.lift_off, st.window)
        qpos = standing.initial_pose(plant, p, scn.s_d, scn.file.initial.error_vector())
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise ConfigError(scn.source, "initial.standing", str(exc)) from None
    qpos[2] -= GROUND_SINK  # (both soles 0.1 mm into the floor, as initial_state's stance sole)
    weight = ctrl.biped.total_mass * ctrl.biped.params.gravity
    qp = DoubleSupportQP(ctrl.biped, cop_margin=wc.cop_margin, mu=ctrl.biped.params.friction - wc.mu_margin,
                         torsion=wc.torsion, normal_min=0.5 * wc.normal_min * weight)
    ds = DoubleSupport(ctrl.biped, p, scn.s_d, ctrl.kp, ctrl.kd, qp, pole=st.pole)
    ctrl.start_standing(ds)
    # lift-off when the trailing foot's normal force falls to the touchdown guard's "firm contact" (20 N,
    # 5 % of the weight): below it the unloading foot stands on its corners and its CoP is its edge
    return qpos, LiftOffGuard(p.t_lift - p.window, p.t_lift + 0.1, force_max=scn.file.guard.touchdown_force)
