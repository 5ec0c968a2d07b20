"""Jones-Wilkins-Lee equation of state of detonation products, with a programmed burn (seed
eq. 7, DESIGN §4.1): its case keys, explosive presets, Numba pressure and sound speed, and the
CJ state of its products.

p = A (1 - w/(R1 V)) exp(-R1 V) + B (1 - w/(R2 V)) exp(-R2 V) + w rho e,  V = rho0/rho.

SI throughout: density kg/m^3, pressure Pa, specific internal energy J/kg, speeds m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from fvsph_cli import ignition_growth
from fvsph_cli.case import plausible
from fvsph_cli.case.keys import FLOAT, STR, Key, Variant
from fvsph_cli.eos.base import CJState, Fail, parameter_row
from fvsph_cli.eos.hugoniot import hugoniot_pressure_sound_sq, von_neumann_state

NAME = "jwl"
EXPLOSIVE = True
MIXTURES = ("shared", "equilibrium")
_POSITIVE, _NONNEGATIVE = "(0, inf)", "[0, inf)"
VARIANT = Variant(
    NAME,
    "Jones-Wilkins-Lee products EOS with a programmed burn.",
    keys=(
        Key("rho0", FLOAT, unit="kg/m^3", bounds=_POSITIVE, doc="unreacted density"),
        Key("A", FLOAT, unit="Pa", bounds=_NONNEGATIVE, doc="JWL coefficient A"),
        Key("B", FLOAT, unit="Pa", bounds=_NONNEGATIVE, doc="JWL coefficient B"),
        Key("R1", FLOAT, bounds=_POSITIVE, doc="JWL exponent R1"),
        Key("R2", FLOAT, bounds=_POSITIVE, doc="JWL exponent R2"),
        Key("omega", FLOAT, bounds="[0, 2)", doc="JWL Grueneisen coefficient"),
        Key("e0", FLOAT, unit="J/kg", bounds=_NONNEGATIVE, doc="specific detonation energy"),
        Key("D", FLOAT, unit="m/s", bounds=_POSITIVE, doc="detonation velocity (programmed burn)"),
        Key(
            "unreacted_c0",
            FLOAT,
            0.0,
            "m/s",
            "unreacted explosive's Hugoniot Us = c0 + s up: c0; 0 = none (unlit explosive has "
            "no pressure); used as burn.unreacted says",
            _NONNEGATIVE,
        ),
        Key("unreacted_s", FLOAT, 0.0, doc="unreacted Hugoniot slope s", bounds=_NONNEGATIVE),
        Key(
            "unreacted_gamma",
            FLOAT,
            0.0,
            doc="unreacted Grueneisen coefficient Gamma0 (rho Gamma = rho0 Gamma0)",
            bounds="[0, 4]",
        ),
        # the unreacted solid as a JWL of its own (the ignition-and-growth calibrations' form)
        Key(
            "unreacted_A",
            FLOAT,
            0.0,
            "Pa",
            "unreacted JWL A; 0 = none (give it or the Hugoniot, not both)",
            _NONNEGATIVE,
        ),  # fmt: skip
        Key("unreacted_B", FLOAT, 0.0, "Pa", "unreacted JWL B (may be negative)"),
        Key("unreacted_R1", FLOAT, 0.0, doc="unreacted JWL R1", bounds=_NONNEGATIVE),
        Key("unreacted_R2", FLOAT, 0.0, doc="unreacted JWL R2", bounds=_NONNEGATIVE),
        Key("unreacted_omega", FLOAT, 0.0, doc="unreacted JWL omega", bounds="[0, 2)"),
        Key(
            "mixture",
            STR,
            "shared",
            choices=MIXTURES,
            doc="a partly burnt particle (0 < lam < 1, with an unreacted EOS): 'shared' = "
            "both phases at the particle's rho and e, p and c^2 lam-weighted; 'equilibrium' = "
            "solid and products at one pressure and temperature (the closure of the "
            "ignition-and-growth calibrations; needs the unreacted JWL and both cv)",
        ),
        Key(
            "unreacted_cv",
            FLOAT,
            0.0,
            "J/(kg K)",
            "unreacted solid's specific heat at constant volume (mixture = 'equilibrium')",
            _NONNEGATIVE,
        ),  # fmt: skip
        Key(
            "products_cv",
            FLOAT,
            0.0,
            "J/(kg K)",
            "products' specific heat at constant volume (mixture = 'equilibrium')",
            _NONNEGATIVE,
        ),  # fmt: skip
        *ignition_growth.KEYS,
    ),
)
# the order of params(); then eos/hugoniot.py's c0, s, Gamma0 of the unlit solid, its JWL
# (A, B, R1, R2, omega) and, computed: [16] the specific energy at which that JWL has p = 0 at
# rho0, [17] 1 for the equilibrium mixture, [18] the solid's cv, [19] the products' cv, [20]
# the unreacted JWL's c^2 at rest (its floor: spalled solid keeps a sound speed)
PARAMETERS = ("rho0", "A", "B", "R1", "R2", "omega", "e0", "D", "unreacted_c0", "unreacted_s",
              "unreacted_gamma", "unreacted_A", "unreacted_B", "unreacted_R1", "unreacted_R2",
              "unreacted_omega")  # fmt: skip
UNREACTED_KEYS = PARAMETERS[8:]
UNREACTED_JWL_KEYS = PARAMETERS[11:]
PRODUCT_PARAMETERS = PARAMETERS[:8]
BODY_DEFAULTS = {"p": "0 (not settable)", "u": "material e0"}
BODY_NOTE = (
    "Explosive (jwl) bodies: p must be omitted (or 0); pressure follows from the EOS and the burn."
)

# --------------------------------------------------------------------------- presets

MBAR = 1e11  # Pa
SOURCE = "Dobratz & Crawford, LLNL Explosives Handbook, UCRL-52997 (1985), Table 8-7"
# Source of every row: B. M. Dobratz and P. C. Crawford, *LLNL Explosives Handbook: Properties
# of Chemical Explosives and Explosive Simulants*, UCRL-52997 Change 2 (1985), Table 8-7 (JWL
# parameters; rho0 g/cm^3, D cm/us, P_CJ, A, B and E0 in Mbar, E0 per unit initial volume).
# Stored in SI: e0 = E0 / rho0 is the specific detonation energy (J/kg). `checked` says whether
# the row was compared with the handbook's page by a second reader ("page") or only by
# consistency: its JWL CJ state, from the CJ solver below, reproduces the row's P_CJ and D
# (tests/test_presets.py: P_CJ to 0.5 %, D to 0.5 %; every row does, P_CJ to 0.11 %,
# except HMX, whose P_CJ the handbook marks as estimated: -4.9 %).
# name: (rho0 g/cm^3, D cm/us, P_CJ Mbar, A Mbar, B Mbar, R1, R2, omega, E0 Mbar, checked)
_TABLE = {
    "TNT": (1.630, 0.693, 0.210, 3.712, 0.03231, 4.15, 0.95, 0.30, 0.070, "page"),
    "Comp B": (1.717, 0.798, 0.295, 5.242, 0.07678, 4.20, 1.10, 0.34, 0.085, "consistency"),
    "PETN": (1.770, 0.830, 0.335, 6.170, 0.16926, 4.40, 1.20, 0.25, 0.101, "page"),
    "LX-14": (1.835, 0.8826, 0.370, 8.261, 0.1724, 4.55, 1.32, 0.38, 0.102, "consistency"),
    "PBX-9501": (1.840, 0.880, 0.370, 8.524, 0.1802, 4.60, 1.30, 0.38, 0.102, "consistency"),
    "C-4": (1.601, 0.8193, 0.280, 6.0977, 0.1295, 4.50, 1.40, 0.25, 0.090, "page"),
    "Octol": (1.821, 0.848, 0.342, 7.486, 0.1338, 4.50, 1.20, 0.38, 0.096, "consistency"),
    "Tetryl": (1.730, 0.791, 0.285, 5.868, 0.10671, 4.40, 1.20, 0.28, 0.082, "consistency"),
    "NM": (1.128, 0.628, 0.125, 2.092, 0.05689, 4.40, 1.20, 0.30, 0.051, "consistency"),
    "HMX": (1.891, 0.911, 0.420, 7.783, 0.07071, 4.20, 1.00, 0.30, 0.105, "page"),
}
# The unreacted solid's shock Hugoniot Us = c0 + s up (km/s, its own rho0 g/cm^3), for
# burn.unreacted (eos/hugoniot.py). Gamma0 is not tabulated with these fits: the presets leave
# unreacted_gamma = 0 (the pressure follows the Hugoniot alone) and a case may set it.
# Only three explosives have a fit we could source; the others have none (0: no unreacted
# EOS; case/plausible warns when the burn needs one). The fits are for up below about
# 1-1.5 km/s, the pressures below initiation; at the von Neumann state of a steady front
# (up about 2.2-2.8 km/s) they are extrapolated. How each was checked:
# - TNT, cast 1.614: 2.39 + 2.05 up, Coleburn & Liddiard, J. Chem. Phys. 44, 1929 (1966), as
#   quoted in the LLNL Explosives Handbook (Dobratz & Crawford 1985) and Cooper, *Explosives
#   Engineering* (1996); recalled by two readers, not compared with a page.
# - Comp B, 1.715: 3.06 + 2.01 up, Marsh, *LASL Shock Hugoniot Data* (1980); seen in one
#   transcription of Marsh's table (github Jake-Diamond-9/shock_calculations), not the page.
# - NM, liquid 1.125: 1.65 + 1.64 up, Marsh (1980); the same transcription.
# Consistency (tests/eos/test_hugoniot.py): each fit's von Neumann state on the Rayleigh line
# of the preset's D lies above the products' CJ pressure (TNT 1.19, Comp B 1.14, NM 1.6 x P_CJ).
# name: (rho0 g/cm^3 of the fit, c0 km/s, s, source)
UNREACTED = {
    "TNT": (1.614, 2.39, 2.05, "Coleburn & Liddiard 1966 (as quoted), recalled"),
    "Comp B": (1.715, 3.06, 2.01, "Marsh 1980, one transcription"),
    "NM": (1.125, 1.65, 1.64, "Marsh 1980, one transcription"),
}
NOTES = {
    "Comp B": "Composition B, grade A (RDX/TNT 60/40)",
    "LX-14": "HMX/Estane 95.5/4.5",
    "PBX-9501": "HMX/Estane/BDNPA-F 95/2.5/2.5",
    "C-4": "RDX/polyisobutylene plasticiser 91/9",
    "Octol": "HMX/TNT 78/22",
    "NM": "nitromethane, liquid",
    "HMX": "near crystal density; P_CJ estimated in the handbook",
}


def _si(x: float) -> float:
    """A unit conversion without its binary noise (6929.999999999999 -> 6930.0)."""
    return float(f"{x:.12g}")


def _preset(name: str) -> dict:
    rho0, D, _, A, B, R1, R2, omega, E0, _ = _TABLE[name]
    rho = _si(rho0 * 1000.0)
    return {
        "eos": NAME,
        "rho0": rho,
        "A": _si(A * MBAR),
        "B": _si(B * MBAR),
        "R1": R1,
        "R2": R2,
        "omega": omega,
        "e0": _si(E0 * MBAR / rho),
        "D": _si(D * 1e4),
    } | _unreacted_preset(name)


def _unreacted_preset(name: str) -> dict:
    """The unreacted Hugoniot keys of a preset (SI); none where no fit is sourced."""
    if name not in UNREACTED:
        return {}
    _, c0, s, _ = UNREACTED[name]
    return {"unreacted_c0": _si(c0 * 1e3), "unreacted_s": s, "unreacted_gamma": 0.0}


#: the case keys each preset fills (SI)
PRESETS: dict[str, dict] = {name: _preset(name) for name in _TABLE}
# Ignition-and-growth sets (burn.model = "ignition_growth"): products JWL, unreacted JWL and
# rate constants, in LLNL units (Mbar, us, g/cm^3; E0 per unit initial volume), each as
# transcribed by the kunit Lee-Tarver library (LS-DYNA card writer, its "audit" pages) from
# the primary table it names; none was compared with the primary page here. Cross-checks:
# cast TNT's products and unreacted JWL agree with a second, independent LS-DYNA deck; Comp B's
# products JWL is Dobratz & Crawford's (the "Comp B" row above, at rho0 1.712); the LX-17
# and Comp B unreacted JWL are the same numbers (778.1, -0.05031, 11.3, 1.13, 0.8938), which
# kunit reports for both tables (genuine reuse or a transcription slip: unchecked).
# D is the products' JWL CJ speed by the solver below (rounded to 1 m/s; a test checks it);
# the rate terms: (I, a, b, x, G1, c, d, y, G2, e, g, z, lam_ig_max, lam_G1_max, lam_G2_min).
# Cv: the heat capacities per unit initial volume (Mbar/K) of solid and products, which the
# equilibrium mixture uses (LS-DYNA's R5/R6 ... as kunit lists them: the solid's omega Cv is
# its R3; the products' Cv 1.0e-5 in every set).
# name: (rho0, D m/s, products (A, B, R1, R2, omega), E0, unreacted (A, B, R1, R2, omega),
#        rate terms, (Cv solid, Cv products), source)
_IGNITION_GROWTH = {
    # Lee & Tarver (1980) two-term law for cast TNT, its growth term in the G2 slot
    "TNT I&G": (1.610, 6972.0, (3.712, 0.032306, 4.15, 0.95, 0.30), 0.070,
                (17.98, -0.931, 6.2, 3.1, 0.8926),
                (50.0, 0.0, 0.222, 4.0, 0.0, 0.0, 0.0, 0.0, 40.0, 0.222, 0.667, 1.2,
                 1.0, 0.0, 0.0), (2.05e-5, 1.0e-5),
                "FOI-R--0151--SE, Table 1 (cast TNT), as transcribed by kunit"),
    "Comp B I&G": (1.712, 7991.0, (5.242, 0.07678, 4.2, 1.1, 0.34), 0.085,
                   (778.1, -0.05031, 11.3, 1.13, 0.8938),
                   (44.0, 0.01, 2.0 / 9.0, 4.0, 414.0, 2.0 / 9.0, 2.0 / 3.0, 2.0, 0.0, 0.0, 0.0,
                    0.0, 0.3, 1.0, 0.0), (2.487e-5, 1.0e-5),
                   "Murphy, Lee, Weston & Williams, Modeling Shock Initiation in Composition "
                   "B (1993, OSTI 10175213), Table 1, LANL Comp B column, as transcribed by "
                   "kunit"),
    "LX-17 I&G": (1.905, 7680.0, (14.8105, 0.6379, 6.2, 2.2, 0.5), 0.069,
                  (778.1, -0.05031, 11.3, 1.13, 0.8938),
                  (4.0e6, 0.22, 0.667, 7.0, 4600.0, 0.667, 1.0, 3.0, 30.0, 0.667, 0.667, 1.0,
                   0.02, 0.8, 0.8), (2.487e-5, 1.0e-5),
                  "LLNL, Ignition and Growth parameters for LX-17 and ultrafine TATB "
                  "(OSTI 15016041), Table 1A (25 C), as transcribed by kunit"),
}  # fmt: skip


def _ignition_growth_preset(name: str) -> dict:
    rho0, D, (A, B, R1, R2, omega), E0, unreacted, rates, (cv_s, cv_p), _ = _IGNITION_GROWTH[name]
    rho = _si(rho0 * 1000.0)
    A_u, B_u, R1_u, R2_u, omega_u = unreacted
    values = {
        "eos": NAME, "rho0": rho, "A": _si(A * MBAR), "B": _si(B * MBAR), "R1": R1, "R2": R2,
        "omega": omega, "e0": _si(E0 * MBAR / rho), "D": D,
        "unreacted_A": _si(A_u * MBAR), "unreacted_B": _si(B_u * MBAR), "unreacted_R1": R1_u,
        "unreacted_R2": R2_u, "unreacted_omega": omega_u, "mixture": "equilibrium",
        "unreacted_cv": _si(cv_s * MBAR / rho), "products_cv": _si(cv_p * MBAR / rho),
    }  # fmt: skip
    return values | ignition_growth.from_llnl(*rates)


IGNITION_GROWTH_PRESETS: dict[str, dict] = {n: _ignition_growth_preset(n) for n in _IGNITION_GROWTH}
PRESETS.update(IGNITION_GROWTH_PRESETS)
NOTES.update({n: "ignition and growth (burn.model = 'ignition_growth')" for n in _IGNITION_GROWTH})

#: the published CJ pressure of each preset (Pa), for the tests and docs
PUBLISHED_P_CJ: dict[str, float] = {name: _si(row[2] * MBAR) for name, row in _TABLE.items()}
CHECKED: dict[str, str] = {name: row[-1] for name, row in _TABLE.items()}


def presets_markdown() -> list[str]:
    """Its section of docs/presets.md: every preset with its JWL CJ pressure from the CJ
    solver below, against the published one."""
    lines = [
        "# Explosive presets",
        "",
        '`preset = "NAME"` in a `[materials.X]` table fills `eos = "jwl"`, `rho0`, `D`, `A`, '
        "`B`, `R1`, `R2`, `omega` and `e0`; keys given beside it override the preset.",
        f"Source of every row: {SOURCE}. e0 = E0 / rho0 (the table gives E0 per unit initial "
        "volume). P_CJ (JWL) is the CJ state of the row's JWL products by fvsph's own CJ solver; "
        "`tests/test_presets.py` checks it against the published P_CJ (0.5 %; HMX, whose "
        "published P_CJ the handbook marks as estimated, 6 %). Checked: `page` = compared with "
        "the handbook's page by a second reader; `consistency` = only by that CJ check.",
        "",
        "Generated by `python -m fvsph_cli.presets` (`make docs`); a test keeps it in sync.",
        "",
        "| preset | what | rho0 kg/m³ | D m/s | A GPa | B GPa | R1 | R2 | ω | e0 MJ/kg "
        "| P_CJ published GPa | P_CJ (JWL) GPa | checked |",
        "|" + "---|" * 13,
    ]
    for name in _TABLE:
        v = PRESETS[name]
        cj = cj_state(v)
        lines.append(
            f"| `{name}` | {NOTES.get(name, '')} | {v['rho0']:.0f} | {v['D']:.0f} "
            f"| {v['A'] / 1e9:.5g} | {v['B'] / 1e9:.5g} | {v['R1']:g} | {v['R2']:g} "
            f"| {v['omega']:g} | {v['e0'] / 1e6:.4f} | {PUBLISHED_P_CJ[name] / 1e9:.1f} "
            f"| {cj.p / 1e9:.2f} | {CHECKED[name]} |"
        )
    return lines + _unreacted_markdown() + _ignition_growth_markdown()


def _unreacted_markdown() -> list[str]:
    lines = [
        "",
        "## Unreacted explosive (burn.unreacted)",
        "",
        "The unlit solid's shock Hugoniot Us = c0 + s up fills `unreacted_c0` and `unreacted_s` "
        "(`unreacted_gamma` = 0: no Grueneisen value is tabulated with these fits); presets "
        "not listed have none. The fits hold for up below about 1-1.5 km/s; p_VN is the fit's "
        "von Neumann state on the Rayleigh line of the preset's D (an extrapolation), against "
        "the products' CJ pressure. Sources and how each was checked: `fvsph_cli/eos/jwl.py` "
        "(`UNREACTED`); docs/unreacted.md shows what the unreacted EOS does.",
        "",
        "| preset | rho0 of the fit kg/m³ | c0 m/s | s | p_VN GPa | p_VN / P_CJ | source |",
        "|" + "---|" * 7,
    ]
    for name, (rho_fit, c0, s, source) in UNREACTED.items():
        v = PRESETS[name]
        p_vn, _ = von_neumann_state(v["D"], v["rho0"], v["unreacted_c0"], v["unreacted_s"])
        lines.append(
            f"| `{name}` | {rho_fit * 1e3:.0f} | {c0 * 1e3:.0f} | {s:g} | {p_vn / 1e9:.1f} "
            f"| {p_vn / cj_state(v).p:.2f} | {source} |"
        )
    return lines


def _ignition_growth_markdown() -> list[str]:
    lines = [
        "",
        '## Ignition and growth (burn.model = "ignition_growth")',
        "",
        "Products JWL, unreacted JWL and Lee-Tarver rate constants of a published "
        "calibration, in the case's SI keys (`ig_*`: I in 1/s, G1 in Pa^-y/s, G2 in Pa^-z/s). "
        "D is the products' JWL CJ speed by fvsph's CJ solver (no published D is used). "
        "Every set is a secondary transcription of the table named (`fvsph_cli/eos/jwl.py`, "
        "`_IGNITION_GROWTH`), not compared with its page; docs/ignition-growth.md shows "
        "what the model does.",
        "",
        "| preset | rho0 kg/m³ | D (JWL CJ) m/s | P_CJ (JWL) GPa | I 1/s | x | G1 | y | G2 | z "
        "| source |",
        "|" + "---|" * 11,
    ]
    for name, (*_, source) in _IGNITION_GROWTH.items():
        v = PRESETS[name]
        cj = cj_state(v)
        lines.append(
            f"| `{name}` | {v['rho0']:.0f} | {cj.D:.0f} | {cj.p / 1e9:.2f} | {v['ig_I']:.3g} "
            f"| {v['ig_x']:g} | {v['ig_G1']:.3g} | {v['ig_y']:g} | {v['ig_G2']:.3g} "
            f"| {v['ig_z']:g} | {source} |"
        )
    return lines


# --------------------------------------------------------------------------- Numba kernels


@njit(cache=True, inline="always")
def jwl_pressure(rho, e, rho0, A, B, R1, R2, omega):
    """Pressure of the products at density rho (kg/m^3) and specific energy e (J/kg)."""
    V = rho0 / rho
    return (
        A * (1.0 - omega / (R1 * V)) * math.exp(-R1 * V)
        + B * (1.0 - omega / (R2 * V)) * math.exp(-R2 * V)
        + omega * rho * e
    )


@njit(cache=True, inline="always")
def jwl_sound_speed_sq(rho, e, rho0, A, B, R1, R2, omega):
    """Isentropic c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho; may be < 0 far off the isentrope."""
    V = rho0 / rho
    dV_drho = -V / rho
    e1 = math.exp(-R1 * V)
    e2 = math.exp(-R2 * V)
    # d/dV of A(1 - w/(R V)) exp(-R V) = A exp(-R V) [w/(R V^2) - R (1 - w/(R V))]
    dp_dV = A * e1 * (omega / (R1 * V * V) - R1 + omega / V) + B * e2 * (
        omega / (R2 * V * V) - R2 + omega / V
    )
    p = jwl_pressure(rho, e, rho0, A, B, R1, R2, omega)
    return dp_dV * dV_drho + omega * e + p * omega / rho


@njit(cache=True)
def pressure_sound(params, rho, e, lam):
    """(p, c) of one particle: p = lam p_JWL (programmed burn, DESIGN §4.1), plus
    (1 - lam) p_unreacted where the unlit solid has a Hugoniot (unreacted_c0 > 0), or an
    unreacted JWL: in the shared mixture (`shared_pressure_sound`), or in pressure and
    temperature equilibrium (mixture = "equilibrium", params[17] = 1) where its solve
    converges."""
    if params[17] > 0.0 and params[8] <= 0.0 and params[11] > 0.0:
        if EQUILIBRIUM_LAM_MIN < lam < 1.0:
            v_s, v_p, T = equilibrium_volumes(params, rho, e, lam)
            if v_s > 0.0:
                return equilibrium_pressure_sound(params, v_s, v_p, T, lam)
    return shared_pressure_sound(params, rho, e, lam)


@njit(cache=True, inline="always")
def shared_pressure_sound(params, rho, e, lam):
    """(p, c) of one particle without the equilibrium mixture: p = lam p_JWL, plus
    (1 - lam) p_unreacted where the unlit solid has a Hugoniot (unreacted_c0 > 0) or an
    unreacted JWL. Its own function, so that a case without the equilibrium mixture does
    not compile the equilibrium solve (most of this module's code: 3.5 s of the slab's
    first run, against 0.5 s).

    Without an unreacted EOS, the sound speed is that of the products at (rho, e) whatever
    lam is: unlit explosive would otherwise have c = 0 and no time-step limit (a floor the
    prototype needed). With one, both phases share rho and e (the unlit solid's own energy
    is e - e0, the chemical energy not yet released) and p, c^2 are the lam-weighted means:
    the exact p and c of that mixture at frozen lam (a simpler rule than pressure
    equilibrium).
    """
    rho0, A, B, R1, R2, omega = params[0], params[1], params[2], params[3], params[4], params[5]
    p = jwl_pressure(rho, e, rho0, A, B, R1, R2, omega)
    c2 = jwl_sound_speed_sq(rho, e, rho0, A, B, R1, R2, omega)
    # far-expanded products can give c^2 < 0 off the isentrope; the omega term is a floor
    c2 = max(c2, omega * (omega + 1.0) * max(e, 0.0))
    c0, A_u = params[8], params[11]
    if (c0 <= 0.0 and A_u <= 0.0) or lam >= 1.0:
        return lam * p, math.sqrt(c2)
    if c0 > 0.0:
        p_u, c2_u = hugoniot_pressure_sound_sq(rho, e - params[6], rho0, c0, params[9], params[10])
    else:
        p_u, c2_u = unreacted_jwl(params, rho, e - params[6] + params[16])
    return lam * p + (1.0 - lam) * p_u, math.sqrt(lam * c2 + (1.0 - lam) * c2_u)


# ----- the equilibrium mixture: each JWL in its temperature form, p = A e^-R1V + B e^-R2V +
# w cv T / v with e = cv T + e_cold(V), e_cold = A/(R1 rho0) e^-R1V + B/(R2 rho0) e^-R2V (the
# energy form above, rewritten); the solid's energy zero is shifted by e0 - e_rest (its own).

EQUILIBRIUM_LAM_MIN = 1e-9  # below it the products' share is round-off: the solid alone
EQUILIBRIUM_STEP = 0.1  # the bracket search's step in log v_p (a factor 1.105) ...
EQUILIBRIUM_MIN_STEPS = 32  # ... or finer: this many steps across a narrow range
SOLID_LIGHTEST, SOLID_DENSEST = 0.5, 3.0  # the solid's density range, times rho0
PRODUCTS_DENSER, PRODUCTS_LIGHTER = 2.5, 1e4  # the products' density about the mixture's
EQUILIBRIUM_BISECTIONS = 44  # then halvings: log v_p to 0.1 * 2^-44 (6e-15)


@njit(cache=True)
def cold_energy(v, rho0, A, B, R1, R2):
    """e_cold (J/kg) of a JWL at specific volume v: its energy at T = 0."""
    V = rho0 * v
    return A / (R1 * rho0) * math.exp(-R1 * V) + B / (R2 * rho0) * math.exp(-R2 * V)


@njit(cache=True)
def temperature_pressure(v, T, rho0, A, B, R1, R2, omega, cv):
    """p (Pa) of a JWL in its temperature form at specific volume v and temperature T."""
    V = rho0 * v
    return A * math.exp(-R1 * V) + B * math.exp(-R2 * V) + omega * cv * T / v


@njit(cache=True)
def _mixture_temperature(params, v, e, lam, v_s):
    """(v_p, T) of the phases given the solid's volume v_s: volumes and energies add up."""
    rho0 = params[0]
    v_p = (v - (1.0 - lam) * v_s) / lam
    heat = lam * params[19] + (1.0 - lam) * params[18]
    own = e - (1.0 - lam) * (params[6] - params[16])  # on the phases' own energy zeros
    cold = lam * cold_energy(v_p, rho0, params[1], params[2], params[3], params[4])
    cold += (1.0 - lam) * cold_energy(v_s, rho0, params[11], params[12], params[13], params[14])
    return v_p, (own - cold) / heat


@njit(cache=True)
def _pressure_gap(params, v, e, lam, v_s):
    """p_products - p_solid at the temperature the energy balance gives for v_s."""
    v_p, T = _mixture_temperature(params, v, e, lam, v_s)
    if v_p <= 0.0 or v_s <= 0.0:  # round-off at the bracket's ends: no such state
        return -1e300
    rho0 = params[0]
    p_p = temperature_pressure(v_p, T, rho0, params[1], params[2], params[3], params[4],
                               params[5], params[19])  # fmt: skip
    p_s = temperature_pressure(v_s, T, rho0, params[11], params[12], params[13], params[14],
                               params[15], params[18])  # fmt: skip
    return p_p - p_s


@njit(cache=True)
def equilibrium_volumes(params, rho, e, lam):
    """(v_s, v_p, T) of the phases at one pressure and temperature.

    The products' volume v_p fixes the solid's, v_s = (v - lam v_p)/(1 - lam), and the energy
    balance T; the gap p_products - p_solid falls as v_p grows. Its root is bracketed in
    log v_p within plausible densities (the solid between SOLID_LIGHTEST and SOLID_DENSEST
    times rho0, the products at most PRODUCTS_DENSER times denser and PRODUCTS_LIGHTER
    times lighter than the mixture), stepping down from the largest v_p by EQUILIBRIUM_STEP
    (or a 32nd of a narrower range: in strong expansion the gap can turn back down within
    it) to the first point with a gap >= 0 at T > 0 (`_scan`), then bisected. A phase
    squeezed far enough turns cold (T < 0) with a spurious root: a bracket's hot end needs
    T > 0. Starting from the mixture's own volume and walking to the sign change is cheaper,
    but where the gap is not monotone (strong expansion) it finds another root than the
    scan and the pressure jumps along a release (tried). v_s = -1 where no root is found
    (the caller falls back on the shared rule)."""
    v = 1.0 / rho
    rho0 = params[0]
    # v_p from the solid's bounds, intersected with the products' own
    top = (v - (1.0 - lam) / (SOLID_DENSEST * rho0)) / lam
    bottom = (v - (1.0 - lam) / (SOLID_LIGHTEST * rho0)) / lam
    top = min(top, PRODUCTS_LIGHTER * v)
    bottom = max(bottom, v / PRODUCTS_DENSER)
    if not (0.0 < bottom < top):
        return -1.0, 0.0, 0.0
    x_far, x_near = math.log(top), math.log(bottom)
    step = min(EQUILIBRIUM_STEP, (x_far - x_near) / EQUILIBRIUM_MIN_STEPS)
    x_cold, x_hot, found = _scan(params, v, e, lam, x_near, x_far, step)
    if found:
        v_s, v_p, T = _bisect(params, v, e, lam, x_cold, x_hot)
        if T > 0.0:
            return v_s, v_p, T
    return -1.0, 0.0, 0.0


@njit(cache=True)
def _bisect(params, v, e, lam, x_cold, x_hot):
    """(v_s, v_p, T) at the root of the gap between x_cold (gap < 0) and x_hot (gap >= 0)."""
    for _ in range(EQUILIBRIUM_BISECTIONS):
        mid = 0.5 * (x_cold + x_hot)
        if _gap(params, v, e, lam, mid)[0] < 0.0:
            x_cold = mid
        else:
            x_hot = mid
    v_p = math.exp(0.5 * (x_cold + x_hot))
    v_s = (v - lam * v_p) / (1.0 - lam)
    _, T = _mixture_temperature(params, v, e, lam, v_s)
    return v_s, v_p, T


@njit(cache=True)
def _scan(params, v, e, lam, x_near, x_far, step):
    """(x_cold, x_hot, found): the first point with a gap >= 0 at T > 0 stepping down from
    the largest v_p, the last point before it."""
    if _gap(params, v, e, lam, x_far)[0] >= 0.0:
        return 0.0, 0.0, False
    x_cold = x_far
    steps = int((x_far - x_near) / step) + 1
    for k in range(1, steps + 1):
        trial = max(x_far - k * step, x_near)
        gap, T = _gap(params, v, e, lam, trial)
        if gap >= 0.0 and T > 0.0:
            return x_cold, trial, True
        x_cold = trial
    return 0.0, 0.0, False


@njit(cache=True)
def _gap(params, v, e, lam, x):
    """(p_products - p_solid, T) at log v_p = x."""
    v_s = (v - lam * math.exp(x)) / (1.0 - lam)
    _, T = _mixture_temperature(params, v, e, lam, v_s)
    return _pressure_gap(params, v, e, lam, v_s), T


@njit(cache=True)
def equilibrium_pressure_sound(params, v_s, v_p, T, lam):
    """(p, c) of the equilibrium mixture: the common pressure (tension floored at 0, as for
    the solid alone) and the mass-weighted c^2 of the phases at their own states."""
    rho0 = params[0]
    p = temperature_pressure(v_s, T, rho0, params[11], params[12], params[13], params[14],
                             params[15], params[18])  # fmt: skip
    e_p = params[19] * T + cold_energy(v_p, rho0, params[1], params[2], params[3], params[4])
    e_s = params[18] * T + cold_energy(v_s, rho0, params[11], params[12], params[13], params[14])
    c2_p = jwl_sound_speed_sq(1.0 / v_p, e_p, rho0, params[1], params[2], params[3], params[4],
                              params[5])  # fmt: skip
    c2_s = jwl_sound_speed_sq(1.0 / v_s, e_s, rho0, params[11], params[12], params[13],
                              params[14], params[15])  # fmt: skip
    c2 = lam * max(c2_p, 0.0) + (1.0 - lam) * max(c2_s, 0.0)
    return max(p, 0.0), math.sqrt(c2)


@njit(cache=True)
def solid_density(params, rho, e, lam):
    """The unreacted solid's own density in a particle: its equilibrium volume's where the
    mixture is 'equilibrium', else the particle's (the shared rule)."""
    if params[17] > 0.0 and EQUILIBRIUM_LAM_MIN < lam < 1.0:
        v_s, _, _ = equilibrium_volumes(params, rho, e, lam)
        if v_s > 0.0:
            return 1.0 / v_s
    return rho


@njit(cache=True)
def mixture_states(params, idx, rho, e, lam, p, cs, rho_s):
    """p, cs (as `update` gives them) and the solid's own density (`solid_density`) of the
    particles idx, with one equilibrium solve each where `update` and `solid_density`
    would take two (the rate law needs both)."""
    for k in range(idx.shape[0]):
        i = idx[k]
        rho_s[i] = rho[i]
        if params[17] > 0.0 and EQUILIBRIUM_LAM_MIN < lam[i] < 1.0:
            v_s, v_p, T = equilibrium_volumes(params, rho[i], e[i], lam[i])
            if v_s > 0.0:
                p[i], cs[i] = equilibrium_pressure_sound(params, v_s, v_p, T, lam[i])
                rho_s[i] = 1.0 / v_s
                continue
        p[i], cs[i] = pressure_sound(params, rho[i], e[i], lam[i])


@njit(cache=True, inline="always")
def unreacted_jwl(params, rho, e_u):
    """(p, c^2) of the unlit solid's own JWL at rho and its specific energy e_u (zero of the
    JWL's energy: p = 0 at rest at rho0 for e_u = params[16]). Tension is floored at 0 as
    for the Hugoniot form."""
    rho0, A, B, R1, R2 = params[0], params[11], params[12], params[13], params[14]
    omega = params[15]
    p = jwl_pressure(rho, e_u, rho0, A, B, R1, R2, omega)
    c2 = max(jwl_sound_speed_sq(rho, e_u, rho0, A, B, R1, R2, omega), params[20])
    return max(p, 0.0), c2


def update(params: np.ndarray, idx, rho, e, lam, p, cs) -> None:
    """p and cs of the particles idx (the equilibrium solve compiled only for a material
    that has the equilibrium mixture)."""
    (_update_equilibrium if params[17] > 0.0 else _update_shared)(params, idx, rho, e, lam, p, cs)


@njit(cache=True)
def _update_shared(params, idx, rho, e, lam, p, cs):
    for k in range(idx.shape[0]):
        i = idx[k]
        p[i], cs[i] = shared_pressure_sound(params, rho[i], e[i], lam[i])


@njit(cache=True)
def _update_equilibrium(params, idx, rho, e, lam, p, cs):
    for k in range(idx.shape[0]):
        i = idx[k]
        p[i], cs[i] = pressure_sound(params, rho[i], e[i], lam[i])


def without_unreacted(mat) -> dict:
    """The material with no unreacted EOS (burn.unreacted resolved to none)."""
    return dict(mat) | {k: 0.0 for k in UNREACTED_KEYS}


def params(mat: dict[str, Any]) -> np.ndarray:
    """The flat parameter row of a resolved material (order: PARAMETERS, then the unreacted
    JWL's rest energy; a table without the unreacted keys has no unreacted EOS)."""
    row = parameter_row({k: 0.0 for k in UNREACTED_KEYS} | dict(mat), PARAMETERS)
    equilibrium = float(mat.get("mixture", "shared") == "equilibrium" and row[11] > 0.0)
    cv = [float(mat.get("unreacted_cv", 0.0)), float(mat.get("products_cv", 0.0))]
    e_rest = unreacted_rest_energy(row)
    c2_rest = 0.0
    if row[11] > 0.0:  # the unreacted JWL's bulk sound speed at rest: its floor in tension
        c2_rest = jwl_sound_speed_sq(row[0], e_rest, row[0], *row[11:16])
    return np.append(row, [e_rest, equilibrium, *cv, max(c2_rest, 0.0)])


def unreacted_rest_energy(row: np.ndarray) -> float:
    """e_u (J/kg) at which the unreacted JWL has p = 0 at rho0 (0 without one): the JWL's
    energy zero is not its rest state;
    p(V = 1) = A (1 - w/R1) e^-R1 + B (1 - w/R2) e^-R2 + w rho0 e_u."""
    rho0, A, B, R1, R2, omega = row[0], row[11], row[12], row[13], row[14], row[15]
    if A <= 0.0 or omega <= 0.0:
        return 0.0
    cold = A * (1.0 - omega / R1) * math.exp(-R1) + B * (1.0 - omega / R2) * math.exp(-R2)
    return -cold / (omega * rho0)


# --------------------------------------------------------------------------- case rules


def initial_state(body: dict, mat: dict, fail: Fail) -> None:
    """An explosive body starts unreacted at rest: p = 0, rho = rho0, u = e0 unless given."""
    if body.get("p", 0.0) != 0.0:
        problem = "not allowed on an explosive (jwl) body: pressure follows from the EOS and burn"
        fail(("p",), problem, body["p"], "omit p (or 0.0)")
    body["p"] = 0.0
    body.setdefault("rho", mat["rho0"])
    body.setdefault("u", mat["e0"])


def condensed(mat: dict) -> bool:
    """An explosive is condensed: its densities are checked for g/cm^3 (case/plausible.py)."""
    return True


def check_material(mat: dict, fail: Fail) -> None:
    """D and e0 in SI, and D within a few per cent of the CJ speed of the products."""
    plausible.explosive_units(mat, fail)
    with np.errstate(all="ignore"):  # absurd constants may give no CJ point: a nan, refused
        D_cj = cj_state(mat).D
    plausible.cj_speed(float(mat["D"]), D_cj, fail)
    _check_unreacted_jwl(mat, fail)
    ignition_growth.check_rate(mat, fail)


def _check_unreacted_jwl(mat: dict, fail: Fail) -> None:
    """One unreacted EOS at most, an unreacted JWL complete (R1, R2, omega > 0), and the
    equilibrium mixture with its unreacted JWL and both specific heats."""
    equilibrium = mat.get("mixture", "shared") == "equilibrium"
    if equilibrium and not mat.get("unreacted_A", 0.0) > 0.0:
        fail(("mixture",), "needs an unreacted JWL (unreacted_A > 0, ...)", "equilibrium",
             "'shared', or give the unreacted JWL")  # fmt: skip
    if not mat.get("unreacted_A", 0.0) > 0.0:
        return
    if mat.get("unreacted_c0", 0.0) > 0.0:
        problem = "an unreacted Hugoniot and an unreacted JWL (unreacted_A) both given"
        fail(("unreacted_c0",), problem, mat["unreacted_c0"], "0 with unreacted_A > 0")
    for key in ("unreacted_R1", "unreacted_R2", "unreacted_omega"):
        if not mat.get(key, 0.0) > 0.0:
            fail((key,), "must be > 0 with an unreacted JWL (unreacted_A > 0)",
                 mat.get(key, 0.0), "float > 0")  # fmt: skip
    if equilibrium:
        for key in ("unreacted_cv", "products_cv"):
            if not mat.get(key, 0.0) > 0.0:
                fail((key,), "must be > 0 with mixture = 'equilibrium'", mat.get(key, 0.0),
                     "float > 0 (J/(kg K))")  # fmt: skip


def stiffened_form(mat: dict) -> None:
    return None


def detonation_speed(mat: dict) -> float:
    """The programmed burn's front speed, m/s."""
    return float(mat["D"])


def unreacted_density(mat: dict) -> float:
    """The density the CJ state is reckoned from, kg/m^3."""
    return float(mat["rho0"])


def products(mat: dict) -> JWL:
    """The products EOS as a numpy object (exact solutions, CJ state)."""
    return JWL.from_case(mat)


def cj_state(mat: dict) -> CJState:
    """The CJ state of the products (not the case's programmed-burn D)."""
    return cj_jwl(products(mat))


# --------------------------------------------------------------------------- numpy products EOS


@dataclass(frozen=True)
class JWL:
    """JWL products EOS constants (SI).

    rho0 [kg/m^3] unreacted density, A, B [Pa], R1, R2, omega [-], e0 [J/kg] specific
    detonation energy, D [m/s] detonation velocity used by the programmed burn.
    """

    rho0: float
    A: float
    B: float
    R1: float
    R2: float
    omega: float
    e0: float
    D: float

    @classmethod
    def from_case(cls, mat: dict[str, Any]) -> JWL:
        """Build from a case material table (keys as the fields; other keys ignored)."""
        return cls(**{k: float(mat[k]) for k in PRODUCT_PARAMETERS})

    def cold_terms(self, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The two exponential JWL terms p_ref(V) [Pa] and their derivative dp_ref/dV [Pa]."""
        w = self.omega
        x1 = np.exp(-self.R1 * V)
        x2 = np.exp(-self.R2 * V)
        p_ref = self.A * (1.0 - w / (self.R1 * V)) * x1 + self.B * (1.0 - w / (self.R2 * V)) * x2
        # d/dV [(1 - w/(R V)) e^{-R V}] = (w/(R V^2) + w/V - R) e^{-R V}
        dp_dV = self.A * (w / (self.R1 * V**2) + w / V - self.R1) * x1
        dp_dV = dp_dV + self.B * (w / (self.R2 * V**2) + w / V - self.R2) * x2
        return p_ref, dp_dV

    def pressure(self, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
        """JWL pressure [Pa] at density rho [kg/m^3] and specific internal energy e [J/kg]."""
        rho = np.asarray(rho, dtype=float)
        e = np.asarray(e, dtype=float)
        p_ref, _ = self.cold_terms(self.rho0 / rho)
        return p_ref + self.omega * rho * e

    def sound_speed(self, rho: ArrayLike, e: ArrayLike) -> np.ndarray:
        """JWL sound speed [m/s]: c^2 = (dp/drho)_e + (p/rho^2) (dp/de)_rho."""
        rho = np.asarray(rho, dtype=float)
        e = np.asarray(e, dtype=float)
        V = self.rho0 / rho
        p_ref, dp_dV = self.cold_terms(V)
        p = p_ref + self.omega * rho * e
        dp_drho = -dp_dV * V / rho + self.omega * e  # dV/drho = -V/rho
        c2 = dp_drho + p / rho**2 * (self.omega * rho)
        return np.sqrt(np.maximum(c2, 0.0))

    def hugoniot_pressure(self, V: ArrayLike) -> np.ndarray:
        """Products Hugoniot pressure [Pa] at relative volume V, centred at (rho0, e0, p = 0).

        From e - e0 = p (v0 - v)/2 with v0 - v = (1 - V)/rho0, substituted in the (linear in e)
        JWL: p [1 - w (1 - V)/(2 V)] = p_ref(V) + w rho0 e0 / V.
        """
        V = np.asarray(V, dtype=float)
        p_ref, _ = self.cold_terms(V)
        w = self.omega
        return (p_ref + w * self.rho0 * self.e0 / V) / (1.0 - w * (1.0 - V) / (2.0 * V))


#: TNT, seed table 1 (DESIGN 4.1).
TNT = JWL(1630.0, 371.2e9, 3.231e9, 4.15, 0.95, 0.3, 4.29e6, 6930.0)


# --------------------------------------------------------------------------- CJ state


def _rayleigh_speed(jwl: JWL, V: float) -> float:
    """Speed D [m/s] of the Rayleigh line from (V = 1, p = 0) through the Hugoniot at V.

    Rayleigh line: rho0^2 D^2 = p / (v0 - v)  =>  D^2 = p / (rho0 (1 - V)).
    """
    return float(np.sqrt(jwl.hugoniot_pressure(V) / (jwl.rho0 * (1.0 - V))))


def _state_on_hugoniot(jwl: JWL, V: float) -> CJState:
    """Detonation state at V on the Hugoniot, on the Rayleigh line through it."""
    D = _rayleigh_speed(jwl, V)
    p = float(jwl.hugoniot_pressure(V))
    rho = jwl.rho0 / V
    e = jwl.e0 + 0.5 * p * (1.0 - V) / jwl.rho0  # Hugoniot energy
    u = D * (1.0 - V)  # mass conservation: rho0 D = rho (D - u)
    c = float(jwl.sound_speed(rho, e))
    return CJState(D=D, p=p, rho=rho, u=u, c=c)


GOLDEN = 0.5 * (3.0 - 5.0**0.5)  # golden-section fraction


def golden_minimum(f, lo: float, hi: float, xatol: float) -> float:
    """Minimiser of a unimodal f on [lo, hi] to within xatol (golden-section search; no scipy
    here: importing scipy.optimize would double the start-up of a short run)."""
    a, b = lo, hi
    x1, x2 = a + GOLDEN * (b - a), b - GOLDEN * (b - a)
    f1, f2 = f(x1), f(x2)
    while b - a > xatol:
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = a + GOLDEN * (b - a)
            f1 = f(x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = b - GOLDEN * (b - a)
            f2 = f(x2)
    return 0.5 * (a + b)


def bisect_root(f, lo: float, hi: float) -> float:
    """Root of f in [lo, hi], f(lo) f(hi) < 0, by bisection down to adjacent floats."""
    f_lo = f(lo)
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            return mid
        f_mid = f(mid)
        if f_mid == 0.0:
            return mid
        if (f_mid < 0.0) == (f_lo < 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid


def cj_jwl(jwl: JWL) -> CJState:
    """CJ point of the JWL products: Rayleigh line from (V = 1, p = 0) tangent to the Hugoniot.

    The tangency is the minimum of the Rayleigh speed D(V) along the Hugoniot (located by a
    golden-section search on V in (0.5, 0.99)), polished by bisection on the equivalent sonic
    condition u + c = D. Returns that minimal D, not the case's programmed-burn D.
    """
    V_min = golden_minimum(lambda V: _rayleigh_speed(jwl, V), 0.5, 0.99, 1e-10)

    def sonic(V: float) -> float:
        s = _state_on_hugoniot(jwl, V)
        return (s.u + s.c - s.D) / s.D

    lo, hi = max(0.5, V_min - 0.01), min(0.99, V_min + 0.01)
    if sonic(lo) * sonic(hi) < 0.0:
        V_min = bisect_root(sonic, lo, hi)
    return _state_on_hugoniot(jwl, V_min)


# --------------------------------------------------------------------------- reflection at a wall


@dataclass(frozen=True)
class Reflected:
    """The state behind the shock a CJ detonation reflects from a rigid wall: pressure p [Pa],
    density rho [kg/m^3], specific energy e [J/kg] (products at rest), and the reflected
    shock's speed W [m/s] away from the wall (laboratory frame)."""

    p: float
    rho: float
    e: float
    W: float


def hugoniot_from(jwl: JWL, rho1: float, p1: float, e1: float, rho2: float) -> float:
    """Pressure [Pa] at density rho2 on the products' shock Hugoniot centred at state 1.

    Energy jump e2 - e1 = (p1 + p2)(v1 - v2)/2 put into the JWL, linear in e:
    p2 [1 - w rho2 (v1 - v2)/2] = p_ref(V2) + w rho2 [e1 + p1 (v1 - v2)/2].
    """
    dv = 1.0 / rho1 - 1.0 / rho2
    p_ref, _ = jwl.cold_terms(np.asarray(jwl.rho0 / rho2))
    w = jwl.omega
    return float((p_ref + w * rho2 * (e1 + 0.5 * p1 * dv)) / (1.0 - 0.5 * w * rho2 * dv))


def reflected_shock(jwl: JWL, cj: CJState | None = None) -> Reflected:
    """Exact reflection of the CJ state from a rigid wall (the wall at rest, the products
    behind the reflected shock at rest: u2 = 0).

    The products at the CJ state (p1, rho1, u1 towards the wall, e1 on the detonation
    Hugoniot) cross a shock running back at W. Mass rho1 (u1 + W) = rho2 W = m, momentum
    p2 - p1 = m u1, energy: the Hugoniot centred at state 1 (`hugoniot_from`). Eliminating m:
    u1^2 = (p2 - p1)(v1 - v2), solved for v2 by bisection between v1 (the CJ state) and the
    Hugoniot's limiting compression v2 = v1 w / (2 + w), where its denominator vanishes.
    """
    cj = cj or cj_jwl(jwl)
    rho1, p1, u1 = cj.rho, cj.p, cj.u
    e1 = jwl.e0 + 0.5 * p1 * (1.0 / jwl.rho0 - 1.0 / rho1)  # detonation Hugoniot energy
    v1 = 1.0 / rho1

    def mismatch(v2: float) -> float:
        p2 = hugoniot_from(jwl, rho1, p1, e1, 1.0 / v2)
        return (p2 - p1) * (v1 - v2) - u1 * u1

    v_lo = v1 * jwl.omega / (2.0 + jwl.omega) * (1.0 + 1e-9)
    v2 = bisect_root(mismatch, v_lo, v1 * (1.0 - 1e-12))
    p2 = hugoniot_from(jwl, rho1, p1, e1, 1.0 / v2)
    e2 = e1 + 0.5 * (p1 + p2) * (v1 - v2)
    m = u1 / (v1 - v2)
    return Reflected(p=p2, rho=1.0 / v2, e=e2, W=m * v2)


def reflected_pressure(mat: dict) -> float:
    """p [Pa] at a rigid wall a CJ detonation of this material hits head-on."""
    return reflected_shock(products(mat)).p


def gamma_law_reflection_ratio(gamma: float) -> float:
    """p_r / p_CJ for a gamma-law products gas (p = (gamma - 1) rho e, strong detonation).

    With the CJ state p1 v1 = gamma D^2/(gamma + 1)^2, u1 = D/(gamma + 1) and the gamma-law
    Hugoniot v2/v1 = ((g + 1) + (g - 1) y)/((g - 1) + (g + 1) y), y = p2/p1, the condition
    u1^2 = (p2 - p1)(v1 - v2) becomes 2 g y^2 - (5 g + 1) y + (g + 1) = 0, whose root > 1 is
    y = (5 g + 1 + sqrt(17 g^2 + 2 g + 1)) / (4 g) (2.39 for g = 3).
    """
    g = gamma
    return (5.0 * g + 1.0 + math.sqrt(17.0 * g * g + 2.0 * g + 1.0)) / (4.0 * g)
