"""Elastic-plastic, hinge-by-hinge analysis of a planar frame (Part I, Sec. 2).

The matrix-displacement (direct stiffness) method with three degrees of
freedom a node (x, y, rz); members are Euler-Bernoulli frame elements with
axial stiffness.  Under a proportional reference load scaled by the load
factor lambda, an event-to-event analysis follows the frame from its elastic
state to collapse (Wang 1966; Harrison 1965; Fig. I-1):

1. solve the current structure -- the frame with a moment release at every
   plastic hinge -- for the response to the reference load;
2. first close any hinge whose rotation would reverse (it unloads
   elastically from Mp), and solve again, until every hinge is loading;
3. find the smallest load-factor increment at which another member end's
   moment reaches its plastic moment, and advance the whole state by it;
4. insert a hinge there (its moment stays at +-Mp) and repeat, until the
   structure is a mechanism: its stiffness is singular.

Collapse is found as a singular stiffness (a pivot of the diagonally scaled
matrix vanishes), not from large deflections.  A hinge's rotation is the
plastic rotation accumulated at it; at collapse this is what an elastic
analysis of the structure before the last hinge gives (Sec. 2, Fig. I-7).

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
.. [2] C. K. Wang, "Matrix Methods of Structural Analysis", International Textbook, 1966.
.. [3] H. B. Harrison, "The Elastic-Plastic Analysis of Plane Flexural Frames", Lehigh
   University, Fritz Laboratory Report No. 297.16, July 1965.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference.core import DeckError
from reference.core.result import RunResult
from reference.frames.frame import DOFS, Frame

CONTROL_AT_REST = 1e-9
"""A control deflection below this fraction of the largest nodal translation counts as none."""
MECHANISM_PIVOT = 1e-10
"""A squared Cholesky pivot of the unit-diagonal stiffness below this is a mechanism."""


def local_stiffness(E: float, A: float, I: float, L: float) -> np.ndarray:
    """The 6 x 6 stiffness of a plane frame member in its axes (u1, v1, r1, u2, v2, r2)."""
    a, b, c, d = E * A / L, 12 * E * I / L ** 3, 6 * E * I / L ** 2, E * I / L
    return np.array([
        [a, 0, 0, -a, 0, 0],
        [0, b, c, 0, -b, c],
        [0, c, 4 * d, 0, -c, 2 * d],
        [-a, 0, 0, a, 0, 0],
        [0, -b, -c, 0, b, -c],
        [0, c, 2 * d, 0, -c, 4 * d],
    ])


@dataclass
class _Member:
    """A member's geometry and its condensed stiffnesses for each pair of end releases."""

    index: int
    dofs: np.ndarray  # the 6 global dof numbers
    T: np.ndarray  # global -> local rotation (6 x 6)
    k: np.ndarray  # local stiffness
    L: float
    Mp: float

    def condensed(self, release: tuple[bool, bool]) -> tuple[np.ndarray, np.ndarray, list[int]]:
        """Local stiffness with the released end rotations condensed out, the matrix giving
        those rotations from the others, and their local indices (2: end i, 5: end j)."""
        c = [k for k, r in zip((2, 5), release) if r]
        if not c:
            return self.k, np.zeros((0, 6)), c
        r = [k for k in range(6) if k not in c]
        kcc_inv_kcr = np.linalg.solve(self.k[np.ix_(c, c)], self.k[np.ix_(c, r)])
        cond = np.zeros((6, 6))
        cond[np.ix_(r, r)] = self.k[np.ix_(r, r)] - self.k[np.ix_(r, c)] @ kcc_inv_kcr
        recover = np.zeros((len(c), 6))
        recover[:, r] = -kcc_inv_kcr
        return cond, recover, c


@dataclass(frozen=True)
class Hinge:
    """A plastic hinge at a member end, as it stood at collapse (or the end of the run)."""

    order: int
    """1 for the first hinge to form, and so on."""
    member: int
    end: str
    """'i' or 'j'."""
    node: int
    load_factor: float
    """The load factor at which it formed (last formed, if it closed and reformed)."""
    moment: float
    """Its moment, +-Mp, acting on the member end (counterclockwise positive)."""
    rotation: float
    """Plastic rotation accumulated up to collapse [rad], positive in the sense of flow."""
    active: bool
    """Still plastic at collapse (False: it unloaded and closed)."""


@dataclass(frozen=True)
class FrameResult(RunResult):
    """The outcome of a limit analysis (one frame: ``len(result) == 1``).

    Its "time" is the analysis' independent variable, the load factor: `t` is the
    load factor at the start and at every event, and `histories` gives the control
    deflection, the load factor and the force at those points.

    Attributes
    ----------
    frame : Frame
    first_hinge_load_factor, collapse_load_factor : float
        collapse_load_factor is None if the frame carries any load (no
        mechanism can form under this load pattern).
    initial_stiffness : float or None
        Resultant reference force per unit control deflection in the elastic
        range [force/length] (for a unit load at the control node along the
        control dof: the usual stiffness); None where the control dof does not
        move under the load (`stiffness_note` says so).
    load_scale : float
        The resultant of the reference forces [force]: force = load factor * load_scale.
    curve : ndarray, shape (K, 2)
        (control deflection, load factor) at the start and at every event.
    hinges : tuple of Hinge
        In order of formation.
    displacements : ndarray, shape (K, n_nodes, 3)
        Nodal displacements at every point of `curve`.
    mechanism : ndarray or None, shape (n_nodes, 3)
        The collapse mechanism (a null vector of the stiffness), scaled so its
        largest translation is 1.
    events : tuple of (load factor, kind, member, end)
        'hinge' and 'close' events in order.
    stiffness_note : str
        Why `initial_stiffness` is None ('' otherwise).
    """

    frame: Frame
    first_hinge_load_factor: float | None
    collapse_load_factor: float | None
    initial_stiffness: float
    load_scale: float
    curve: np.ndarray
    hinges: tuple
    displacements: np.ndarray
    mechanism: np.ndarray | None
    events: tuple
    stiffness_note: str = ""

    kind = "frame limit analysis"

    @property
    def status(self) -> np.ndarray:
        """0 if every load factor, stiffness and displacement of the analysis is finite, else -1."""
        numbers = [x for x in (self.first_hinge_load_factor, self.collapse_load_factor,
                               self.initial_stiffness, self.load_scale) if x is not None]
        finite = (np.isfinite(numbers).all() and np.isfinite(self.curve).all()
                  and np.isfinite(self.displacements).all())
        return np.array([0 if finite else -1])

    @property
    def message(self) -> str:
        """The outcome in words."""
        if not self.success:
            return ("The analysis became non-finite (NaN or inf): the frame's numbers are beyond "
                    "what float64 arithmetic can carry.")
        return "Collapse found." if self.collapse_load_factor is not None else "No mechanism forms."

    def __len__(self) -> int:
        return 1

    def scenario(self, i: int) -> FrameResult:
        if i != 0:
            raise IndexError(f"a frame result holds one analysis; scenario {i} does not exist")
        return self

    @classmethod
    def concatenate(cls, parts) -> FrameResult:
        if len(parts) != 1:
            raise ValueError("frame analyses are not batched: a result holds one analysis")
        return parts[0]

    def histories(self, i: int = 0) -> dict[str, np.ndarray]:
        """The load factor (as "t"), the control deflection and the force [frame units] at the
        start and at every event."""
        lam = self.curve[:, 1]
        return {"t": lam, "control_deflection": self.curve[:, 0], "load_factor": lam,
                "force": lam * self.load_scale}

    def state_names(self) -> tuple[str, ...]:
        return ("control_deflection",)

    def table(self, i: int = 0) -> dict[str, np.ndarray]:
        """The load-deflection curve: control deflection, load factor, force (the load factor
        times the resultant reference force), in the frame's units."""
        h = self.histories(i)
        return {name: h[name] for name in ("control_deflection", "load_factor", "force")}

    def summary_dict(self, i: int = 0) -> dict:
        """JSON-ready: the keys of Part I's Table I-1, the hinges, and the crush characteristic
        in lb and in where the frame has units and the control dof moves."""
        from reference.frames.crush import CrushCurve  # crush builds on this module

        try:
            curve = CrushCurve.from_result(self)
        except DeckError:  # no units, the control dof does not move, or no curve to speak of
            curve = None
        crush = {}
        if curve is not None:
            k, g = curve.bilinear()
            crush = {"crush_curve_lb_in": {"deflection": list(curve.deflection), "force": list(curve.force),
                                           "stiffness_lb_per_in": k, "limit_lb": g}}
        return {
            "title": self.frame.title,
            "units": self.frame.units,
            "first_hinge_load_factor": self.first_hinge_load_factor,
            "collapse_load_factor": self.collapse_load_factor,
            "initial_stiffness": self.initial_stiffness,
            **({"initial_stiffness_note": self.stiffness_note} if self.stiffness_note else {}),
            "load_scale": self.load_scale,
            "control": {"node": self.frame.control[0], "dof": self.frame.control[1]},
            "hinges": [{"order": h.order, "member": h.member, "end": h.end, "node": h.node,
                        "load_factor": h.load_factor, "moment": h.moment,
                        "rotation_at_incipient_collapse": h.rotation, "active_at_collapse": h.active}
                       for h in self.hinges],
            "events": [{"load_factor": lam, "event": kind, "member": m, "end": e}
                       for lam, kind, m, e in self.events],
            "curve": self.curve.tolist(),
            "status": int(self.status[0]),
            "message": self.message,
            **crush,
        }


class FrameModel:
    """A frame's degrees of freedom and members, ready for repeated solution."""

    def __init__(self, frame: Frame):
        self.frame = frame
        index = frame.node_index
        self.n_dof = 3 * len(frame.nodes)
        fixed = np.zeros(self.n_dof, dtype=bool)
        for s in frame.supports:
            for d in s.fix:
                fixed[3 * index[s.node] + DOFS.index(d)] = True
        self.fixed = fixed
        self.load = np.zeros(self.n_dof)
        for p in frame.loads:
            self.load[3 * index[p.node]:3 * index[p.node] + 3] += (p.fx, p.fy, p.mz)
        node = {n.id: n for n in frame.nodes}
        self.members = []
        self.permanent = []  # pinned ends, never plastic
        self.end_node = []  # node index at each end
        for k, m in enumerate(frame.members):
            ni, nj = node[m.i], node[m.j]
            dx, dy = nj.x - ni.x, nj.y - ni.y
            L = math.hypot(dx, dy)
            c, s = dx / L, dy / L
            r = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
            T = np.zeros((6, 6))
            T[:3, :3] = T[3:, 3:] = r
            dofs = np.r_[3 * index[m.i]:3 * index[m.i] + 3, 3 * index[m.j]:3 * index[m.j] + 3]
            self.members.append(_Member(k, dofs, T, local_stiffness(m.E, m.A, m.I, L), L, m.Mp))
            self.permanent.append((m.release_i or ni.hinge, m.release_j or nj.hinge))
            self.end_node.append((index[m.i], index[m.j]))
        self.control = 3 * index[frame.control[0]] + DOFS.index(frame.control[1])
        f = self.load.reshape(-1, 3)[:, :2].sum(axis=0)
        self.load_scale = float(np.hypot(*f)) or 1.0  # a pure moment load: per unit moment

    def solve(self, released: np.ndarray) -> tuple[np.ndarray, bool]:
        """Response to the reference load with the member ends `released` (n_members, 2)
        free of moment: the displacements per unit load factor (n_dof), or, if that
        structure is a mechanism, its mechanism mode; and whether it is one."""
        K = np.zeros((self.n_dof, self.n_dof))
        has_rotation = np.zeros(len(self.frame.nodes), dtype=bool)
        for mem, rel in zip(self.members, released):
            cond, _, _ = mem.condensed(tuple(bool(x) for x in rel))
            K[np.ix_(mem.dofs, mem.dofs)] += mem.T.T @ cond @ mem.T
            for end, free in zip(self.end_node[mem.index], rel):
                if not free:
                    has_rotation[end] = True
        fixed = self.fixed.copy()
        fixed[2::3] |= ~has_rotation  # a node every end is pinned to: its rotation is arbitrary
        free = np.flatnonzero(~fixed)
        Kf = K[np.ix_(free, free)]
        diag = np.diag(Kf)
        U = np.zeros(self.n_dof)
        scale = 1 / np.sqrt(np.where(diag > 0, diag, 1.0))
        S = Kf * np.outer(scale, scale)
        try:
            if (diag <= 0).any():
                raise np.linalg.LinAlgError
            chol = np.linalg.cholesky(S)
            if np.min(np.diag(chol)) ** 2 < MECHANISM_PIVOT:
                raise np.linalg.LinAlgError
        except np.linalg.LinAlgError:
            _, vectors = np.linalg.eigh(S)
            U[free] = vectors[:, 0] * scale  # the mechanism, back in displacements
            if self.load @ U < 0:
                U = -U  # the sense in which the load does work
            return U, True
        U[free] = np.linalg.solve(S, scale * self.load[free]) * scale
        return U, False

    def stiffness(self, U: np.ndarray) -> tuple[float | None, str]:
        """Resultant reference force per unit control deflection for the displacements U per
        unit load factor, or None and why: the control dof does not move under this load
        (less than CONTROL_AT_REST of the largest translation)."""
        moved = np.abs(U.reshape(-1, 3)[:, :2]).max()
        d = abs(U[self.control])
        if d <= CONTROL_AT_REST * moved:
            node, dof = self.frame.control
            return None, (f"the control dof {dof} of node {node} does not move under this load "
                          "(the load turned across it); choose the control dof along the load")
        return self.load_scale / d, ""

    def member_response(self, U: np.ndarray, released: np.ndarray):
        """End moments and axial forces of every member, and each end's rotation relative
        to its node (the hinge rotation at a released end), for displacements U."""
        n = len(self.members)
        moments, axial, relative = np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2))
        for mem, rel in zip(self.members, released):
            _, recover, c = mem.condensed(tuple(bool(x) for x in rel))
            d = mem.T @ U[mem.dofs]
            if c:
                d[c] = recover @ d
            f = mem.k @ d
            moments[mem.index] = f[2], f[5]
            axial[mem.index] = f[3]
            relative[mem.index] = d[[2, 5]] - U[mem.dofs[[2, 5]]]
        return moments, axial, relative


def analyse(frame: Frame, *, reversal: bool = True, max_events: int | None = None) -> FrameResult:
    """Follow `frame` from its elastic state to collapse, hinge by hinge.

    Parameters
    ----------
    frame : Frame
    reversal : bool
        Close a hinge whose rotation reverses (True, the correct analysis).
        False keeps every hinge once formed, the shortcut some programs take;
        on some frames it gives a collapse load several percent too low.
    max_events : int, optional
        Stop after this many events (default: four times the member ends).

    Raises
    ------
    DeckError
        The frame is a mechanism before any hinge forms (too few supports).
    """
    model = FrameModel(frame)
    n = len(frame.members)
    permanent = np.array(model.permanent, dtype=bool).reshape(n, 2)
    plastic = np.zeros((n, 2), dtype=bool)
    mp = np.array([m.Mp for m in frame.members])[:, None] * np.ones((1, 2))
    M = np.zeros((n, 2))
    rotation = np.zeros((n, 2))
    U = np.zeros(model.n_dof)
    lam = 0.0
    curve = [(0.0, 0.0)]
    snapshots = [U.reshape(-1, 3).copy()]
    events: list[tuple] = []
    formed: dict[tuple[int, int], tuple[int, float]] = {}
    first = collapse = None
    stiffness, note = math.nan, ""
    mechanism = None
    limit = max_events or 4 * 2 * n + 10
    for _ in range(limit):
        for _ in range(2 * n + 1):  # close the hinges that unload, until all load
            released = permanent | plastic
            dU, is_mechanism = model.solve(released)
            if is_mechanism and lam == 0.0:
                raise DeckError("the frame is a mechanism before any hinge forms: it needs more "
                                "supports (fix x, y or rz at some nodes)")
            dM, _, rel = model.member_response(dU, released)
            if not reversal:
                break
            flow = -np.sign(M) * rel  # plastic rotation (rate), positive while loading
            scale = max(np.abs(rel).max(), 1e-300)
            unloading = plastic & (flow < -1e-9 * scale)
            if not unloading.any():
                break
            for m, e in zip(*np.nonzero(unloading)):  # it unloads: elastic again, from Mp
                plastic[m, e] = False
                events.append((lam, "close", frame.members[m].id, "ij"[e]))
        if is_mechanism:  # every hinge of the mechanism rotates with its moment: collapse
            collapse = lam
            mechanism = dU.reshape(-1, 3)
            big = np.abs(mechanism[:, :2]).max()
            mechanism = mechanism / big if big > 0 else mechanism
            break
        if lam == 0.0:
            stiffness, note = model.stiffness(dU)
        # the next member end to reach its plastic moment
        elastic = ~(permanent | plastic)
        with np.errstate(divide="ignore", invalid="ignore"):
            target = np.where(dM > 0, mp, -mp)
            step = np.where(elastic & (np.abs(dM) > 1e-12 * mp), (target - M) / dM, np.inf)
        step = np.maximum(step, 0.0)
        dlam = step.min()
        if not math.isfinite(dlam):
            break  # no hinge can form: the frame carries any multiple of this load
        m, e = np.unravel_index(np.argmin(step), step.shape)
        lam += dlam
        M += dlam * dM
        U += dlam * dU
        rotation += np.where(plastic, dlam * -np.sign(M) * rel, 0.0)
        M[m, e] = math.copysign(mp[m, e], M[m, e])  # exactly at Mp
        plastic[m, e] = True
        formed[(m, e)] = (len(formed) + 1 if (m, e) not in formed else formed[(m, e)][0], lam)
        events.append((lam, "hinge", frame.members[m].id, "ij"[e]))
        first = lam if first is None else first
        curve.append((U[model.control], lam))
        snapshots.append(U.reshape(-1, 3).copy())
    order = sorted(formed.items(), key=lambda kv: kv[1][0])
    hinges = tuple(
        Hinge(order=k + 1, member=frame.members[m].id, end="ij"[e],
              node=frame.nodes[model.end_node[m][e]].id, load_factor=lam_formed,
              moment=float(M[m, e]), rotation=float(rotation[m, e]), active=bool(plastic[m, e]))
        for k, ((m, e), (_, lam_formed)) in enumerate(order))
    return FrameResult(frame, first, collapse, stiffness, model.load_scale, np.array(curve), hinges,
                       np.array(snapshots), mechanism, tuple(events), note)
