"""The half car and the full car of SPEC §14 on the vertical rigid-ring tyre
of SPEC §4, written in numpy from the equations (an independent oracle of
crates/vehicle + crates/ringmodel; no envsim import).

Coordinates: every mass's displacement from its static position on a flat
road (m, rad; up, nose up, left up), in envsim's order: heave, pitch, [roll],
[seat], then per corner (fl, fr, rl, rr or f, r) its chain top to bottom
(the unsprung mass, then the tyre's masses). The state is `y = [q, u]`.

Written with total forces and gravity on every mass (envsim writes
deviations from the preloads; at rest both are zero):

* body point of corner i: `z_p = z + x_i θ + y_i φ`;
* link j of a corner (compression positive, link 0 is the suspension from
  the body point to the unsprung mass): `F_j = P_j + k_j (z_j − z_{j−1}) +
  c_j (v_j − v_{j−1})`, `z_{−1} = z_p`, preload `P_j = F0_i − g Σ_{l≥j} m_l`;
* anti-roll bar of an axle, energy `½ k_arb (s_l − s_r)²` with the travel
  `s = z_unsprung − z_p`: adds `∓ ∂E/∂z_unsprung` to the suspension force;
* contact (SPEC §4, the slope coupling): residual compression `s = s0 + w −
  z_last`; `F_n = r P(s) + c_vr (ẇ − v_last)`, `r = (k_vr cos²α + k_cr
  sin²α)/k_vr`; the road force is `cos α · F_n` while `s > 0` and `F_n > 0`,
  else 0 (lift-off);
* `P(s)`: the residual spring for which the sidewall (compliance `q`) in
  series gives MF's whole-tyre `F(ρ) = f_v (c1 ρ + c2 ρ²)`, i.e. `ρ − q F(ρ)
  = s` (solved as a quadratic), linear beyond the tyre's range;
* bottoming between the rim and the road on the whole deflection `ρ = q F0 +
  s0 + w − z_rim`: `F_b = BOTTOM_STIFF · max(0, ρ − ρ_btm)`, in parallel or as
  MF 6.2's `max(F_c, F_b)`;
* `m_j z̈_j = F_{j+1} − F_j − m_j g` (+ bottoming on the rim), `F_n` the road
  force; body `m z̈ = Σ F_0i − m g − F_s`, `I_θ θ̈ = Σ x_i F_0i − x_s F_s`,
  `I_φ φ̈ = Σ y_i F_0i − y_s F_s`; seat `m_s z̈_s = F_s − m_s g`.

Static loads by the lever rule: per wheel `m g b/(2L)` front and `m g a/(2L)`
rear (half car: half the body), the seat's weight split the same way at its
point, plus the unsprung and tyre weights below the suspension.

The corners' law is at standstill (`f_v = 1`): envsim-vehicle builds its
corner models with `Model::new` (speed 0); `law_speed` sets another speed.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass

import numpy as np

G_DEFAULT = 9.81

# The TNO 205/60 R15 MF-Swift example file's values (SPEC §4).
TNO = dict(belt_mass=7.698, cz=209651.5, c_vr=50.0, freq_long=76.63, damp_long=0.04881, fnomin=4000.0)

PRESETS = {
    "sedan": dict(
        body=dict(mass=1300.0, i_pitch=1800.0, i_roll=450.0, a=1.1, b=1.6, track_front=1.55, track_rear=1.54),
        front=dict(spring=28_000.0, damper=2_200.0, unsprung_mass=35.0, anti_roll=12_000.0),
        rear=dict(spring=24_000.0, damper=2_000.0, unsprung_mass=32.0, anti_roll=4_000.0),
        tyre=dict(preset="tno-205-60-r15"),
    ),
    "suv": dict(
        body=dict(mass=2000.0, i_pitch=3600.0, i_roll=900.0, a=1.35, b=1.5, track_front=1.65, track_rear=1.65),
        front=dict(spring=45_000.0, damper=3_500.0, unsprung_mass=55.0, anti_roll=20_000.0),
        rear=dict(spring=42_000.0, damper=3_200.0, unsprung_mass=52.0, anti_roll=8_000.0),
        tyre=dict(preset="tno-205-60-r15"),
    ),
}


def tno_tyre() -> dict:
    """The TNO tyre on its rim (SPEC §4): belt on the sidewall, residual spring."""
    m_b = TNO["belt_mass"]
    w = 2 * math.pi * TNO["freq_long"]
    k_bz = m_b * w * w
    c_bz = 2 * TNO["damp_long"] * math.sqrt(k_bz * m_b)
    k_vr = 1.0 / (1.0 / TNO["cz"] - 1.0 / k_bz)
    return dict(gravity=G_DEFAULT, mass=[dict(name="belt", mass=m_b, k=k_bz, c=c_bz)],
                contact=dict(k=k_vr, c=TNO["c_vr"]))


def load_params(spec: str | dict) -> dict:
    """A preset name, a TOML file name, or a parsed dict."""
    if isinstance(spec, dict):
        return spec
    if spec in PRESETS:
        return PRESETS[spec]
    with open(spec, "rb") as f:
        return tomllib.load(f)


@dataclass
class Law:
    """The residual spring `P(s)` of the contact link (see the module doc)."""

    g1: float  # f_v c1
    a: float  # f_v c2
    q: float  # sidewall compliance, m/N
    s_top: float = math.inf
    p_top: float = 0.0
    t_top: float = 0.0

    def rho(self, s):
        """Whole deflection for residual compression s: the small root of
        q a ρ² − (1 − q g1) ρ + s = 0."""
        b = 1.0 - self.q * self.g1
        qa = self.q * self.a
        if qa == 0.0:
            return s / b
        return (b - np.sqrt(b * b - 4.0 * qa * s)) / (2.0 * qa)

    def mf(self, rho):
        return self.g1 * rho + self.a * rho * rho

    def force(self, s):
        s = np.asarray(s, dtype=float)
        inside = self.mf(self.rho(np.minimum(s, self.s_top if math.isfinite(self.s_top) else s)))
        return np.where(s > self.s_top, self.p_top + self.t_top * (s - self.s_top), inside)

    def tangent_at_rho(self, rho):
        return 1.0 / (1.0 / (self.g1 + 2.0 * self.a * rho) - self.q)


class Car:
    """The validated vehicle: `Car(params, "full" | "half")`.

    `rhs(t, y)` is the first-order right-hand side for `solve_ivp`; the road
    is `road(t) -> (w, wdot, beta)`, arrays with one entry per corner.
    """

    def __init__(self, params: str | dict, layout: str = "full", road=None, law_speed: float = 0.0):
        p = load_params(params)
        tyre = p["tyre"]
        if "preset" in tyre:
            if tyre["preset"] != "tno-205-60-r15":
                raise ValueError(f"tyre preset {tyre['preset']!r} is not written here")
            tyre = tno_tyre()
        g = float(tyre.get("gravity", G_DEFAULT))
        self.g = g
        b = p["body"]
        a_, b_ = b["a"], b["b"]
        L = a_ + b_
        self.layout = layout
        half = layout == "half"
        m = b["mass"] * (0.5 if half else 1.0)
        i_th = b["i_pitch"] * (0.5 if half else 1.0)
        i_ph = 0.0 if half else b["i_roll"]
        seat = p.get("seat")
        if half:
            self.corner_names = ["f", "r"]
            cx = np.array([a_, -b_])
            cy = np.zeros(2)
            axle = np.array([0, 1])
        else:
            self.corner_names = ["fl", "fr", "rl", "rr"]
            tf, tr = b["track_front"], b["track_rear"]
            cx = np.array([a_, a_, -b_, -b_])
            cy = np.array([tf / 2, -tf / 2, tr / 2, -tr / 2])
            axle = np.array([0, 0, 1, 1])
        nc = len(cx)
        self.nc, self.cx, self.cy, self.axle = nc, cx, cy, axle
        self.nb = 2 if half else 3
        self.body_inertia = np.array([m, i_th, i_ph][: self.nb])
        self.seat = None
        if seat is not None:
            sy = 0.0 if half else seat.get("y", 0.0)
            self.seat = dict(x=seat["x"], y=sy, m=seat["mass"], k=seat["stiffness"], c=seat["damping"])
        # static sprung load per wheel by the lever rule
        ms = self.seat["m"] if self.seat else 0.0
        sx = self.seat["x"] if self.seat else 0.0
        sy = self.seat["y"] if self.seat else 0.0
        body_axle = np.array([m * b_ / L, m * a_ / L])
        seat_axle = np.array([ms * (b_ + sx) / L, ms * (a_ - sx) / L])
        if half:
            share = g * (body_axle + seat_axle)
        else:
            tracks = np.array([b["track_front"], b["track_rear"]])
            share = np.array([
                g * (0.5 * body_axle[axle[i]] + seat_axle[axle[i]] * (0.5 + math.copysign(1.0, cy[i]) * sy / tracks[axle[i]]))
                for i in range(nc)
            ])
        self.sprung_share = share
        # the chains: unsprung mass on the suspension, then the tyre's masses
        tm = tyre["mass"]
        axles = [p["front"], p["rear"]]
        names = ["unsprung"] + [t["name"] for t in tm]
        self.nm = len(names)
        self.mass = np.zeros((nc, self.nm))
        self.k = np.zeros((nc, self.nm))
        self.c = np.zeros((nc, self.nm))
        for i in range(nc):
            ax = axles[axle[i]]
            self.mass[i] = [ax["unsprung_mass"]] + [t["mass"] for t in tm]
            self.k[i] = [ax["spring"]] + [t["k"] for t in tm]
            self.c[i] = [ax["damper"]] + [t["c"] for t in tm]
        self.k_arb = np.array([axles[0].get("anti_roll", 0.0), axles[1].get("anti_roll", 0.0)])
        # static contact load, link preloads P_j = F0 − g Σ_{l≥j} m_l
        self.f0 = share + g * self.mass.sum(axis=1)
        below = np.cumsum(self.mass[:, ::-1], axis=1)[:, ::-1]
        self.preload = self.f0[:, None] - g * below
        ct = tyre["contact"]
        self.k_vr, self.c_vr = ct["k"], ct["c"]
        self.k_cr = ct.get("k_cr", self.k_vr)
        # the rim node: the mass named rim, else wheel, else the one above the lowest
        v = tyre.get("vertical")
        rim_name = v.get("rim") if v else None
        if rim_name is not None:
            self.rim = names.index(rim_name)
        elif "rim" in names:
            self.rim = names.index("rim")
        elif "wheel" in names:
            self.rim = names.index("wheel")
        else:
            self.rim = self.nm - 2
        q = sum(1.0 / kk for kk in self.k[0, self.rim + 1 :])
        self.q_links = q
        self.names = names
        self.law = None
        self.btm = None
        if v and (v.get("q_fz2", 0.0) != 0.0 or v.get("q_v2", 0.0) != 0.0 or v.get("bottom_stiff", 0.0) > 0.0):
            fnomin = v.get("fnomin", 4000.0)
            r0 = v.get("unloaded_radius")
            rr = v.get("rim_radius")
            cz = 1.0 / (q + 1.0 / self.k_vr)
            c2 = v.get("q_fz2", 0.0) * fnomin / r0**2 if v.get("q_fz2", 0.0) else 0.0
            c1 = math.sqrt(cz * cz - 4.0 * c2 * fnomin)
            f_v = 1.0 + v.get("q_v2", 0.0) * abs(law_speed) / v.get("longvl", 16.7)
            law = Law(g1=f_v * c1, a=f_v * c2, q=q)
            if law.a != 0.0:
                rho_top = (r0 - rr) if rr is not None else r0
                rho_ext = max(r0, rho_top) if 1.0 - q * (law.g1 + 2 * law.a * r0) > 0 else rho_top
                law.s_top = rho_ext - q * law.mf(rho_ext)
                law.p_top = law.mf(rho_ext)
                law.t_top = law.tangent_at_rho(rho_ext)
            self.law = law
            if v.get("bottom_stiff", 0.0) > 0.0:
                self.btm = dict(k=v["bottom_stiff"], rho=r0 - rr - v.get("bottom_offst", 0.0),
                                form=v.get("bottoming", "mf62"))
        # static residual compression carrying F0: F(ρ) = F0, s0 = ρ − q F0
        if self.law is None:
            self.s0 = self.f0 / self.k_vr
        else:
            la = self.law
            if la.a == 0.0:
                rho = self.f0 / la.g1
            else:
                rho = (-la.g1 + np.sqrt(la.g1**2 + 4 * la.a * self.f0)) / (2 * la.a)
            self.s0 = rho - q * self.f0
        self.rho0 = q * self.f0 + self.s0
        self.n = self.nb + (1 if self.seat else 0) + nc * self.nm
        self.road = road if road is not None else (lambda t: (np.zeros(nc), np.zeros(nc), np.zeros(nc)))

    # -- names and layout ---------------------------------------------------
    def dof_names(self) -> list[str]:
        out = ["heave", "pitch", "roll"][: self.nb]
        if self.seat:
            out.append("seat")
        for cn in self.corner_names:
            out += [f"{mn}_{cn}" for mn in self.names]
        return out

    def mass_vector(self) -> np.ndarray:
        parts = [self.body_inertia]
        if self.seat:
            parts.append([self.seat["m"]])
        parts.append(self.mass.reshape(-1))
        return np.concatenate(parts)

    def _split(self, v):
        nb = self.nb
        body = v[:nb]
        o = nb
        seat = None
        if self.seat:
            seat = v[o]
            o += 1
        chain = v[o:].reshape(self.nc, self.nm)
        return body, seat, chain

    def _points(self, body, x, y):
        z = body[0] + x * body[1]
        if self.nb == 3:
            z = z + y * body[2]
        return z

    # -- forces -------------------------------------------------------------
    def contact(self, s, vb, w, wdot, beta):
        """Vertical road force of the contact link (0 when lifted off)."""
        cos = 1.0 / np.sqrt(1.0 + beta * beta)
        ratio = (self.k_vr * cos**2 + self.k_cr * (1.0 - cos**2)) / self.k_vr
        spring = self.k_vr * s if self.law is None else self.law.force(s)
        fn = ratio * spring + self.c_vr * (wdot - vb)
        return np.where((s > 0.0) & (fn > 0.0), cos * fn, 0.0)

    def forces(self, t, y):
        """Accelerations and the road force per corner at (t, y)."""
        n = self.n
        q, u = y[:n], y[n:]
        (zb, zs, zc), (vb, vs, vc) = self._split(q), self._split(u)
        w, wdot, beta = self.road(t)
        g = self.g
        zp = self._points(zb, self.cx, self.cy)
        vp = self._points(vb, self.cx, self.cy)
        z_above = np.column_stack([zp, zc[:, :-1]])
        v_above = np.column_stack([vp, vc[:, :-1]])
        F = self.preload + self.k * (zc - z_above) + self.c * (vc - v_above)
        if self.nc == 4:
            travel = zc[:, 0] - zp
            for ax, (l, r) in enumerate([(0, 1), (2, 3)]):
                # E = ½ k (s_l − s_r)²; −∂E/∂z_ul pushes the left unsprung mass down: a compression force
                d = self.k_arb[ax] * (travel[l] - travel[r])
                F[l, 0] += d
                F[r, 0] -= d
        s = self.s0 + w - zc[:, -1]
        fz = self.contact(s, vc[:, -1], w, wdot, beta)
        fb = np.zeros(self.nc)
        if self.btm is not None:
            rho = self.rho0 + w - zc[:, self.rim]
            fbt = self.btm["k"] * np.maximum(rho - self.btm["rho"], 0.0)
            if self.btm["form"] == "parallel":
                fb = np.where(rho >= self.btm["rho"], fbt, 0.0)
            else:
                fb = np.where((rho >= self.btm["rho"]) & (fbt >= fz), fbt - fz, 0.0)
        F_below = np.column_stack([F[:, 1:], fz])
        net = F_below - F - g * self.mass
        net[:, self.rim] += fb
        ac = net / self.mass
        top = F[:, 0]
        fs = 0.0
        a_seat = None
        if self.seat:
            s_ = self.seat
            zps = self._points(zb, s_["x"], s_["y"])
            vps = self._points(vb, s_["x"], s_["y"])
            fs = s_["m"] * g + s_["k"] * (zps - zs) + s_["c"] * (vps - vs)
            a_seat = (fs - s_["m"] * g) / s_["m"]
        sx = self.seat["x"] if self.seat else 0.0
        sy = self.seat["y"] if self.seat else 0.0
        m_body = self.body_inertia[0]
        ab = [(top.sum() - m_body * g - fs) / m_body, (np.dot(self.cx, top) - sx * fs) / self.body_inertia[1]]
        if self.nb == 3:
            ab.append((np.dot(self.cy, top) - sy * fs) / self.body_inertia[2])
        parts = [np.array(ab)]
        if self.seat:
            parts.append([a_seat])
        parts.append(ac.reshape(-1))
        return np.concatenate(parts), fz + fb

    def rhs(self, t, y):
        a, _ = self.forces(t, y)
        return np.concatenate([y[self.n :], a])

    def road_force(self, t, y):
        return self.forces(t, y)[1]

    # -- linearisation --------------------------------------------------------
    def jacobian(self, t=0.0, y=None, h=1e-7):
        """The state matrix ∂rhs/∂y by central differences."""
        y = np.zeros(2 * self.n) if y is None else y
        J = np.zeros((2 * self.n, 2 * self.n))
        for j in range(2 * self.n):
            e = np.zeros(2 * self.n)
            e[j] = h
            J[:, j] = (self.rhs(t, y + e) - self.rhs(t, y - e)) / (2 * h)
        return J

    def linear_mck(self):
        """`M`, `C`, `K` of `M q̈ + C q̇ + K q = 0` from the Jacobian at rest."""
        n = self.n
        J = self.jacobian()
        M = np.diag(self.mass_vector())
        return M, -M @ J[n:, n:], -M @ J[n:, :n]


# -- the analytic two-track road of crates/vehicle/examples/vehicle_run.rs ----

def road_profile(x, side, amp, bump):
    """Height and slope at x (arrays) on track side (0 left, 1 right)."""
    x = np.asarray(x, dtype=float)
    x0, ramp = 0.5, 1.0
    a = np.pi * (x - x0) / ramp
    e = np.where(x <= x0, 0.0, np.where(x < x0 + ramp, 0.5 * (1 - np.cos(a)), 1.0))
    de = np.where((x > x0) & (x < x0 + ramp), 0.5 * np.pi / ramp * np.sin(a), 0.0)
    k1, k2 = 2 * np.pi / 1.3, 2 * np.pi / 0.37
    s = np.sin(k1 * x) + 0.6 * np.sin(k2 * x + side)
    ds = k1 * np.cos(k1 * x) + 0.6 * k2 * np.cos(k2 * x + side)
    w = amp * e * s
    dw = amp * (de * s + e * ds)
    xb, lb = 3.0, 0.5
    inb = (side == 0) & (x > xb) & (x < xb + lb)
    ab = 2 * np.pi * (x - xb) / lb
    w = w + np.where(inb, 0.5 * bump * (1 - np.cos(ab)), 0.0)
    dw = dw + np.where(inb, 0.5 * bump * 2 * np.pi / lb * np.sin(ab), 0.0)
    return w, dw


def two_track_road(car: Car, speed: float, amp: float, bump: float):
    """road(t) for `car`: front wheels at V t, rear a wheelbase behind; the
    half car on the left track."""
    L = car.cx[0] - car.cx[-1]
    lag = np.where(car.axle == 0, 0.0, L)
    side = (car.cy < 0).astype(float)

    def road(t):
        x = speed * t - lag
        w, dw = road_profile(x, side, amp, bump)
        return w, speed * dw, dw

    return road
