"""What ``python -m derive`` writes into generated/ for the paper's analysis (Eq. 5-27)."""

import sympy as sp

from ..core.codegen import Function
from ..core.symbols import PARAMS, gamma, phi, t, theta, theta_dot
from . import asymptotic as As
from . import harmonic as H
from . import linear_response as LR
from . import speed_difference as SD
from .reduction import small_phi_system, theta_first_order_system
from .small_amplitude import small_amplitude_speed
from .symbols import harmonic_unknowns

#: the arguments of the paper's two-dimensional right-hand sides (those of generated/model.py)
STATE_ARGS = (t, theta, phi, *PARAMS)


def _small_phi():
    thd, thdd = theta_first_order_system()
    return [
        Function(
            "rhs_small_phi",
            STATE_ARGS,
            small_phi_system(),
            "(thetadot, phidot) of the small-phi system, Eq. 5.",
        ),
        Function(
            "rhs_theta_equation",
            (t, theta, theta_dot, *PARAMS),
            (thd, thdd),
            "(thetadot, thetaddot) of Eq. 8 as a first-order system.",
        ),
    ]


def _hb_functions(n):
    u, res = H.harmonic_balance(n, 2)
    res = sp.Matrix(res)
    names = ", ".join(str(s) for s in u)
    return [
        Function(
            f"hb{n}_residual",
            u + PARAMS,
            tuple(res),
            f"(M0, M1, N1{', M2, N2' if n > 1 else ''}) of the {n}-harmonic balance of "
            f"Eq. 9 about theta = pi (Eq. 12 for n = 1); unknowns ({names}); M_k is the "
            "cos part.",
        ),
        Function(
            f"hb{n}_jacobian",
            u + PARAMS,
            tuple(res.jacobian(list(u))) + tuple(res.jacobian(list(PARAMS))),
            f"d(residual)/d({names}) row-major, then d(residual)/d(beta, gamma, omega) row-major.",
        ),
    ]


def _harmonic_balance():
    _, a1, _ = harmonic_unknowns(1)
    M1 = H.bifurcation_M1()
    N1 = H.bifurcation_N1()
    pair = sp.Matrix([M1, N1])
    u1, (_M0, M1_full, N1_full) = H.harmonic_balance(1, 2)
    asym = sp.Matrix([H.symmetry_factor(), M1_full, N1_full])
    return (
        _hb_functions(1)
        + _hb_functions(2)
        + [
            Function(
                "hb1_asymmetric_residual",
                u1 + PARAMS,
                tuple(asym) + tuple(asym.jacobian(list(u1))) + tuple(asym.jacobian(list(PARAMS))),
                "(Q, M1, N1) with M0 = a0 Q (after Eq. 12): the asymmetric solutions (a0 != 0); "
                "then the Jacobians in (a0, a1, b1) and (beta, gamma, omega), row-major.",
            ),
            Function(
                "bifurcation_residual",
                (a1, *PARAMS),
                tuple(pair) + tuple(pair.jacobian([a1, *PARAMS])),
                "(M1, N1) at a0 = 0, b1 = -2 gamma / beta (Eq. 13-15), then their Jacobian with "
                "respect to (a1, beta, gamma, omega) row-major.",
            ),
            Function(
                "bifurcation_condition_eq15",
                PARAMS,
                (H.bifurcation_condition(), H.bifurcation_a1_roots()[2]),
                "Eq. 15 with Eq. 13 and the small root of Eq. 14 (zero at the first-harmonic "
                "pitchfork of the backward orbit), then the radicand of Eq. 14: where it is "
                "negative, M1 = 0 has no real a1 and Eq. 15 is not defined (the first output is "
                "nan).",
            ),
        ]
    )


def _asymptotic():
    cond = As.asymptotic_bifurcation_condition()
    grad = tuple(sp.diff(cond, p) for p in PARAMS)
    out = [
        Function(
            "bifurcation_condition_eq20",
            PARAMS,
            (cond, *grad, As.eq17_radicand()),
            "Eq. 20 (corrected root, see errata) and its gradient in (beta, gamma, omega), "
            "then the radicand S of Eq. 17: where S < 0 Eq. 16 has no real a1 and the "
            "condition is not defined (the first four outputs are nan).",
        )
    ]
    for name, center in (("backward", sp.pi), ("forward", sp.S.Zero)):
        a1s, b1s = As.asymptotic_symmetric_solution(center)
        c1s, d1s = As.phi_harmonic_coefficients(center)
        a1, b1, c1, d1 = (
            harmonic_unknowns(1)[1],
            harmonic_unknowns(1)[2],
            *sp.symbols("c1 d1", real=True),
        )
        sub = {a1: a1s, b1: b1s}
        c1v, d1v = c1s.subs(sub), d1s.subs(sub)
        V27 = As.eq27_speed(center).subs({c1: c1v, d1: d1v}).subs(sub)
        V = As.mean_speed(center).subs({c1: c1v, d1: d1v}).subs(sub)
        out.append(
            Function(
                f"asymptotic_speed_{name}",
                PARAMS,
                (a1s, b1s, c1v, d1v, V27, V),
                f"(a1, b1, c1, d1, V, V_full) of the asymptotic {name} solution: Eq. 21 "
                "(rationalised: no cancellation at small beta), Eq. 24, V of Eq. 27 "
                "and V_full, the whole mean of Eq. 26 (with the gamma terms that "
                "Eq. 27 drops as higher order).",
            )
        )
    out.append(
        Function(
            "small_amplitude_speed_forward",
            PARAMS,
            (small_amplitude_speed(),),
            "V = beta^2 V2(gamma, omega) + O(beta^4) of the forward orbit "
            "(derive/paper/small_amplitude.py).",
        )
    )
    out.append(
        Function(
            "small_amplitude_speed_backward",
            PARAMS,
            (LR.backward_speed(),),
            "V = -beta^2 V2(-gamma, omega) + O(beta^4) of the backward orbit (not in "
            "the paper; derive/paper/linear_response.py): the exact small-beta speed "
            "beside Eq. 27.",
        )
    )
    V0, V1 = SD.first_order_speed()
    out.append(
        Function(
            "speed_first_order_gamma",
            PARAMS,
            (V0, V1, V0 + gamma * V1, -V0 + gamma * V1, SD.speed_difference()),
            "(V0, V1, V_f, V_b, D) to first order in gamma (not in the paper; "
            "derive/paper/speed_difference.py): V_f = V0 + gamma V1 and V_b = -V0 + "
            f"gamma V1, V0 and V1 to beta^{2 * SD.ORDER} (the symmetric orbits "
            "expanded about the gamma = 0 ones), D = (|V_b| - |V_f|) / (2 V0) = "
            "-gamma V1 / V0, the headline effect.",
        )
    )
    out.append(
        Function(
            "transition_linear_response",
            PARAMS,
            (LR.linear_transition(), *LR.critical_values()),
            "F = gamma (omega^2 + 144) - 18 beta^2, zero at the linear-response "
            "transition of the backward orbit (not in the paper; the leading order "
            "of Eq. 20), then its roots beta_c(gamma, omega), gamma_c(beta, omega), "
            "omega_c(beta, gamma) (nan where there is none: gamma < 0, or "
            "18 beta^2 < 144 gamma for omega_c).",
        )
    )
    return out


#: module name -> (docstring, derive module it comes from, builder of its functions)
TARGETS = {
    "small_phi": (
        "The small-phi system (Eq. 5) and the theta equation (Eq. 8).",
        "derive/paper/reduction.py",
        _small_phi,
    ),
    "harmonic_balance": (
        "Harmonic-balance residuals and Jacobians (Eq. 12-15).",
        "derive/paper/harmonic.py",
        _harmonic_balance,
    ),
    "asymptotic": (
        "Asymptotic bifurcation condition and mean speed (Eq. 20-27); not in the "
        "paper: the exact small-beta speeds and the linear-response transition.",
        "derive/paper/asymptotic.py, derive/paper/small_amplitude.py, "
        "derive/paper/linear_response.py, derive/paper/speed_difference.py",
        _asymptotic,
    ),
}
