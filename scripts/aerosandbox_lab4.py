#!/usr/bin/env python3
"""Stability and control derivatives of aircraft/lab4.toml and aircraft/aerosonde.toml from
AeroSandbox's vortex-lattice method (AeroSandbox 4.2.10, `pip install aerosandbox==4.2.10`),
on the same geometry as flightmech's `solver = "vlm"`: the lifting surfaces only (no bodies),
the same reference geometry and moment reference point (the file's CG), α = 0, β = 0 (so
body and stability axes coincide).

Development script only: flightmech never runs it. Its printed numbers are copied into
src/verify/references.toml (`vlm.*` cases) and the lattice tests, with this script named.

AeroSandbox's VLM meshes the camber line of each section (NACA 2412 / 0012 for lab4, NACA
4412 / 0009 for the Aerosonde) and does not model control deflections; a control is modelled
here as a geometric deflection of the section (`Airfoil.add_control_surface`, hinge at
1 − c_f/c) over its span fraction, by ±2°, with cross-sections just inside and outside the
span ends (the step is then spread over a 1 %-of-span ramp). Derivatives are central finite
differences: Δα = Δβ = ±0.5°, rates ±0.005 in p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V.

AeroSandbox 4.2.10 applies the rotation rates about the origin of the geometry axes, not
about `xyz_ref` (`OperatingPoint.compute_rotation_velocity_geometry_axes`); the geometry is
therefore translated so that the CG is the origin, which makes the rates act about the CG.

Usage: python3 scripts/aerosandbox_lab4.py   (prints a table per aircraft)
"""

import math

import aerosandbox as asb
import aerosandbox.numpy as np

DEG = math.pi / 180.0


def surface(name, root_le, root_chord, tip_chord, half_span, sweep_deg, dihedral_deg,
            incidence_deg, twist_deg, airfoil, symmetric, vertical, control=None, deflection=0.0,
            antisymmetric=False):
    """A trapezoidal surface as asb.Wing. `control` = (eta0, eta1, chord_fraction): the
    sections in [eta0, eta1] of the half span get the airfoil deflected by `deflection` deg
    (trailing edge down / towards the airfoil's lower side). `antisymmetric`: the mirrored
    half gets −deflection (ailerons) — modelled by building the two halves separately."""
    x0, y0, z0 = (root_le[i] - CG[i] for i in range(3))
    g = dihedral_deg * DEG

    def le(eta):
        dx = eta * math.tan(sweep_deg * DEG)
        if vertical:
            return [x0 + dx, y0 + eta * math.sin(g), z0 + eta * math.cos(g)]
        return [x0 + dx, y0 + eta * math.cos(g), z0 + eta * math.sin(g)]

    def chord(eta):
        return root_chord + (tip_chord - root_chord) * eta / half_span

    def twist(eta):
        return incidence_deg + twist_deg * eta / half_span

    etas = [0.0, half_span]
    ramp = 0.005 * half_span
    if control is not None:
        e0, e1, _ = control
        for e in (e0 * half_span, e1 * half_span):
            for d in (-ramp, ramp):
                x = e + d
                if 0.0 < x < half_span:
                    etas.append(x)
    etas = sorted(set(etas))

    def xsecs(sign):
        out = []
        for eta in etas:
            af = airfoil
            if control is not None and deflection != 0.0:
                e0, e1, cf = control
                f = eta / half_span
                if e0 * half_span + ramp * 0.99 <= eta <= e1 * half_span - ramp * 0.99 or (
                        e0 == 0.0 and eta <= e1 * half_span - ramp * 0.99) or (
                        e1 >= 1.0 and eta >= e0 * half_span + ramp * 0.99):
                    af = airfoil.add_control_surface(deflection=sign * deflection,
                                                     hinge_point_x=1.0 - cf)
            p = le(eta)
            if sign < 0:
                p = [p[0], -p[1], p[2]]
            out.append(asb.WingXSec(xyz_le=p, chord=chord(eta), twist=twist(eta), airfoil=af))
        return out

    if symmetric and antisymmetric:
        right = asb.Wing(name=name + " right", xsecs=xsecs(1.0), symmetric=False)
        left_x = xsecs(-1.0)[::-1]
        left = asb.Wing(name=name + " left", xsecs=left_x, symmetric=False)
        return [right, left]
    return [asb.Wing(name=name, xsecs=xsecs(1.0), symmetric=symmetric)]


CG = [0.0, 0.0, 0.0]


def lab4(defl=None):
    global CG
    CG = [2.300, 0.0, 0.60]
    d = defl or {}
    w = surface("wing", (2.0, 0.0, 1.30), 1.132, 1.132, 11.318 / 2, 0.0, 1.73, 1.5, -3.0,
                asb.Airfoil("naca2412"), True, False, (0.62, 0.95, 0.25), d.get("aileron", 0.0),
                antisymmetric=True)
    h = surface("horizontal tail", (6.664, 0.0, 0.75), 0.5454, 0.5454, 2.182 / 2, 0.0, 0.0, -1.5,
                0.0, asb.Airfoil("naca0012"), True, False, (0.0, 1.0, 0.4), d.get("elevator", 0.0))
    f = surface("fin", (5.75, 0.0, 1.00), 1.80, 1.053, 1.5, 35.0, 0.0, 0.0, 0.0,
                asb.Airfoil("naca0012"), False, True, (0.05, 1.0, 0.4), d.get("rudder", 0.0))
    return asb.Airplane(name="lab4", xyz_ref=[0.0, 0.0, 0.0], wings=w + h + f,
                        s_ref=12.812, c_ref=1.132, b_ref=11.318), 60.0, 3000.0


def aerosonde(defl=None):
    global CG
    CG = [0.6184, 0.0, 0.0]
    d = defl or {}
    w = surface("wing", (0.55, 0.0, 0.04), 0.18994, 0.18994, 2.8956 / 2, 0.0, 3.0, 3.0, 0.0,
                asb.Airfoil("naca4412"), True, False, (0.55, 0.95, 0.25), d.get("aileron", 0.0),
                antisymmetric=True)
    h = surface("horizontal tail", (1.5384, 0.0, 0.05), 0.12, 0.12, 0.48 / 2, 0.0, 0.0, 0.0, 0.0,
                asb.Airfoil("naca0009"), True, False, (0.0, 1.0, 0.35), d.get("elevator", 0.0))
    f = surface("fin", (1.48, 0.0, 0.05), 0.20, 0.12, 0.28, 15.0, 0.0, 0.0, 0.0,
                asb.Airfoil("naca0009"), False, True, (0.0, 1.0, 0.35), d.get("rudder", 0.0))
    return asb.Airplane(name="aerosonde", xyz_ref=[0.0, 0.0, 0.0], wings=w + h + f,
                        s_ref=0.55, c_ref=0.18994, b_ref=2.8956), 25.0, 1500.0


def run(make, defl=None, alpha=0.0, beta=0.0, ph=0.0, qh=0.0, rh=0.0):
    ap, v, alt = make(defl)
    op = asb.OperatingPoint(atmosphere=asb.Atmosphere(altitude=alt), velocity=v, alpha=alpha,
                            beta=beta, p=ph * 2 * v / ap.b_ref, q=qh * 2 * v / ap.c_ref,
                            r=rh * 2 * v / ap.b_ref)
    vlm = asb.VortexLatticeMethod(airplane=ap, op_point=op, spanwise_resolution=12,
                                  chordwise_resolution=12,
                                  spanwise_spacing_function=np.cosspace)
    return vlm.run()


def rudder_sign(make):
    """The airfoil deflection sign that moves the fin's trailing edge to −y (left): δr > 0."""
    ap, _, _ = make({"rudder": 10.0})
    fin = [w for w in ap.wings if w.name == "fin"][0]
    pts, _ = fin.mesh_thin_surface(chordwise_resolution=12)
    x_te = pts[:, 0].max()
    te = pts[np.abs(pts[:, 0] - x_te) < 1e-6]
    return -1.0 if te[:, 1].mean() > 0 else 1.0


def derivatives(make):
    out = {}
    c = ["CL", "CD", "CY", "Cl", "Cm", "Cn"]

    def diff(key, h, **kw):
        plus = run(make, **{k: (v * h if k != "defl" else {kk: vv * h for kk, vv in v.items()})
                            for k, v in kw.items()})
        minus = run(make, **{k: (-v * h if k != "defl" else {kk: -vv * h for kk, vv in v.items()})
                             for k, v in kw.items()})
        return {n: (plus[n] - minus[n]) / (2 * h) for n in c}

    da = diff("alpha", 0.5, alpha=1.0)
    out.update({"CL_alpha": da["CL"] / DEG, "Cm_alpha": da["Cm"] / DEG})
    db = diff("beta", 0.5, beta=1.0)
    out.update({"CY_beta": db["CY"] / DEG, "Cl_beta": db["Cl"] / DEG, "Cn_beta": db["Cn"] / DEG})
    dp = diff("p", 0.005, ph=1.0)
    out.update({"Cl_p": dp["Cl"], "Cn_p": dp["Cn"]})
    dq = diff("q", 0.005, qh=1.0)
    out.update({"CL_q": dq["CL"], "Cm_q": dq["Cm"]})
    dr = diff("r", 0.005, rh=1.0)
    out.update({"Cl_r": dr["Cl"], "Cn_r": dr["Cn"]})
    # Controls: ±2°. Aileron δa > 0 = right trailing edge down (the right half gets +δ).
    dd = diff("aileron", 2.0, defl={"aileron": 1.0})
    out.update({"Cl_da": dd["Cl"] / DEG, "Cn_da": dd["Cn"] / DEG})
    de = diff("elevator", 2.0, defl={"elevator": 1.0})
    out.update({"CL_de": de["CL"] / DEG, "Cm_de": de["Cm"] / DEG})
    s = rudder_sign(make)
    dr_ = diff("rudder", 2.0, defl={"rudder": s})
    out.update({"CY_dr": dr_["CY"] / DEG, "Cl_dr": dr_["Cl"] / DEG, "Cn_dr": dr_["Cn"] / DEG})
    return out


if __name__ == "__main__":
    print(f"AeroSandbox {asb.__version__} vortex lattice, alpha = 0, beta = 0, per rad")
    for name, make in (("lab4", lab4), ("aerosonde", aerosonde)):
        d = derivatives(make)
        print(f"[{name}]")
        for k, v in d.items():
            print(f"{k} = {v:.5f}")
