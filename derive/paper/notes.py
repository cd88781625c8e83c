"""Numbers from the numerical library that docs/derivation.md quotes beside the formulas.

``python -m derive`` must not depend on swimcore (which is built on what derive
generates), so the numbers are written here, rounded, and
tests/test_errata.py::test_numbers_in_the_derivation_are_reproduced recomputes each one
with swimcore: if the derivation or the numerics change, that test fails until the
numbers here are updated.
"""

#: key -> (value, decimals it is quoted to)
NUMERIC_CHECKS = {
    # stability transition of the backward orbit in beta, gamma = 0.1 (Fig. 3(a), 4(a))
    "beta_c_w2_floquet": (0.92425, 5),
    "beta_c_w2_eq15": (0.92971, 5),
    "beta_c_w2_eq20": (0.91478, 5),
    "beta_c_w10_floquet": (1.16698, 5),
    "beta_c_w10_eq15": (1.17400, 5),
    "beta_c_w10_eq20": (1.16814, 5),
    # ... in omega at beta = 1, gamma = 0.06 (Fig. 4(c))
    "omega_c_floquet": (12.4251, 4),
    "omega_c_eq15": (12.3570, 4),
    "omega_c_eq20": (12.4388, 4),
    # mean speed at beta = 1, gamma = 0.06, omega = 2: numeric, Eq. 27, full mean of Eq. 26
    "V_back_numeric": (-0.040562, 6),
    "V_back_eq27": (-0.039119, 6),
    "V_back_full": (-0.034988, 6),
    "V_fwd_numeric": (0.038482, 6),
    "V_fwd_eq27": (0.031424, 6),
    "V_fwd_full": (0.035408, 6),
    # the beta^2 law of the forward speed, gamma = 0.06, omega = 2: V / beta^2
    "V_over_beta2_b001": (0.044278, 6),
    "V_over_beta2_b004": (0.044269, 6),
    "V2_small_amplitude": (0.044279, 6),
    # the linear-response transition gamma (omega^2 + 144) = 18 beta^2 at the three settings
    "beta_c_w2_linear": (0.90676, 5),
    "beta_c_w10_linear": (1.16428, 5),
    "omega_c_linear": (12.4900, 4),
    # the largest |phi| on the orbits: at the check point (1, 0.06, 2) and Fig. 2(b) (10, 1, 10)
    "phi_max_check_forward": (0.471, 3),
    "phi_max_check_backward": (0.485, 3),
    "phi_max_fig2b_forward": (1.686, 3),
    "phi_max_fig2b_backward": (1.883, 3),
    # the cubic normal-form coefficient c of the pitchfork at the three transitions above
    # (negative: subcritical); its error estimate is below 1e-4 at each
    "nf_c_w2": (-0.0746, 4),
    "nf_c_w10": (-0.0138, 4),
    "nf_c_omega": (-0.0063, 4),
}

#: (gamma, omega) of the small-beta checks (beta = SMALL_BETA): the check point, Fig. 4(a)'s
#: gamma at omega = 2 and 10, and the forward optimum's neighbourhood at gamma = 0.06
SMALL_BETA = 0.01
SMALL_BETA_POINTS = {
    "g006_w2": (0.06, 2.0),
    "g01_w2": (0.1, 2.0),
    "g01_w10": (0.1, 10.0),
    "g006_w05": (0.06, 0.5),
    "g006_wopt": (0.06, 3 * 0.06**0.5),
    "g006_w1": (0.06, 1.0),
}
#: V / beta^2 at beta = SMALL_BETA: Vb2_<orbit>_<form>_<point>, orbit 'back' or 'fwd', form
#: 'numeric' (shooting), 'exact' (the small-beta law, -V2(-gamma) or V2(gamma)) or 'eq27'
SMALL_BETA_SPEEDS = {
    "back_numeric_g006_w2": -0.0469384,
    "back_exact_g006_w2": -0.0469390,
    "back_eq27_g006_w2": -0.0501320,
    "fwd_numeric_g006_w2": 0.0442781,
    "fwd_exact_g006_w2": 0.0442787,
    "fwd_eq27_g006_w2": 0.0413865,
    "back_numeric_g01_w2": -0.0478231,
    "back_exact_g01_w2": -0.0478238,
    "back_eq27_g01_w2": -0.0533179,
    "fwd_numeric_g01_w2": 0.0433957,
    "fwd_exact_g01_w2": 0.0433963,
    "fwd_eq27_g01_w2": 0.0387420,
    "back_numeric_g01_w10": -0.0284870,
    "back_exact_g01_w10": -0.0284872,
    "back_eq27_g01_w10": -0.0310928,
    "fwd_numeric_g01_w10": 0.0268550,
    "fwd_exact_g01_w10": 0.0268551,
    "fwd_eq27_g01_w10": 0.0243695,
    "fwd_numeric_g006_w05": 0.0450598,
    "fwd_exact_g006_w05": 0.0450640,
    "fwd_numeric_g006_wopt": 0.0451632,
    "fwd_exact_g006_wopt": 0.0451654,
    "fwd_numeric_g006_w1": 0.0451002,
    "fwd_exact_g006_w1": 0.0451016,
}
NUMERIC_CHECKS.update({f"Vb2_{k}": (v, 7) for k, v in SMALL_BETA_SPEEDS.items()})

#: the headline effect D = (|V_b| - |V_f|) / (2 V_0) (docs/derivation.md, Section 15): tag ->
#: (where, (beta, gamma, omega)), as swimcore.approximations.speed_difference.POINTS
DIFFERENCE_POINTS = {
    "s04": ("scaling $\\gamma/\\beta = 1/2$", (0.4, 0.2, 10.0)),
    "s02": ("scaling $\\gamma/\\beta = 1/2$", (0.2, 0.1, 10.0)),
    "s01": ("scaling $\\gamma/\\beta = 1/2$", (0.1, 0.05, 10.0)),
    "p_w10": ("the paper's regime", (0.1, 0.001, 10.0)),
    "p_w20": ("the paper's regime", (0.1, 0.001, 20.0)),
    "a_w2": ("Fig. 5(a)", (1.0, 0.06, 2.0)),
    "a_w5": ("Fig. 5(a)", (1.0, 0.06, 5.0)),
    "a_w10": ("Fig. 5(a)", (1.0, 0.06, 10.0)),
    "a_w30": ("Fig. 5(a)", (1.0, 0.06, 30.0)),
    "b_w3": ("Fig. 5(b)", (2.0, 0.3, 3.0)),
    "b_w10": ("Fig. 5(b)", (2.0, 0.3, 10.0)),
    "b_w30": ("Fig. 5(b)", (2.0, 0.3, 30.0)),
    "c_b05": ("Fig. 5(c)", (0.5, 0.1, 2.0)),
    "c_b1": ("Fig. 5(c)", (1.0, 0.1, 2.0)),
    "c_b2": ("Fig. 5(c)", (2.0, 0.1, 2.0)),
}
#: D by shooting at those points (swimcore.approximations.speed_difference.numeric_difference)
DIFFERENCES = {
    "s04": 0.0583025089,
    "s02": 0.0294184278,
    "s01": 0.0147428606,
    "p_w10": 0.000294882936,
    "p_w20": 0.000132309320,
    "a_w2": 0.0263127989,
    "a_w5": 0.0234274401,
    "a_w10": 0.0165899357,
    "a_w30": 0.00406571356,
    "b_w3": 0.0937296430,
    "b_w10": 0.0695830620,
    "b_w30": 0.0192939980,
    "c_b05": 0.0473327595,
    "c_b1": 0.0437827316,
    "c_b2": 0.0300844062,
}
NUMERIC_CHECKS.update({f"D_{k}": (v, 8 if v > 1e-3 else 11) for k, v in DIFFERENCES.items()})


def recompute(key):
    """The number behind ``key``, computed now with swimcore."""
    import swimcore
    from generated.asymptotic import small_amplitude_speed_forward
    from swimcore.approximations.harmonic import (
        asymptotic_speed,
        transition_asymptotic,
        transition_eq15,
    )
    from swimcore.bifurcations.branches import transition_numeric
    from swimcore.model.params import Params

    def transition(method, p, vary, near):
        if method == "floquet":
            return transition_numeric(p, vary, near)["value"]
        r = (transition_eq15 if method == "eq15" else transition_asymptotic)(p, vary, near)
        if not r.converged:
            raise RuntimeError(r.message)
        return r.value

    def speed(branch, form, p):
        if form == "numeric":
            o = swimcore.find_orbit(p, branch, rtol=1e-13, atol=1e-15, tol=1e-12)
            if not o.converged:
                raise RuntimeError(f"no {branch} orbit at {p}")
            return o.V
        return asymptotic_speed(p, branch, form)

    _head, _, tail = key.rpartition("_")
    if key.startswith("nf_c_"):
        p, vary, near = {
            "w2": (Params(1.0, 0.1, 2.0), "beta", 0.92),
            "w10": (Params(1.0, 0.1, 10.0), "beta", 1.17),
            "omega": (Params(1.0, 0.06, 12.0), "omega", 12.4),
        }[tail]
        cross = transition_numeric(p, vary, near)["crossing"]
        if not abs(cross["criticality_coefficient_error"]) < 1e-4:
            raise RuntimeError(f"{key}: the coefficient is not converged")
        return cross["criticality_coefficient"]
    if key.endswith("_linear"):
        from generated.asymptotic import transition_linear_response

        if key.startswith("omega_c_"):
            return transition_linear_response(1.0, 0.06, 12.0)[3]
        w = float(key.split("_")[2][1:])
        return transition_linear_response(1.0, 0.1, w)[1]
    if key.startswith("phi_max_"):
        p = Params(1.0, 0.06, 2.0) if "_check_" in key else Params(10.0, 1.0, 10.0)
        o = swimcore.find_orbit(p, tail, rtol=1e-13, atol=1e-15, tol=1e-12)
        return float(abs(swimcore.simulate(p, o.z0, 1, 2000).phi).max())
    if key.startswith("Vb2_"):
        from generated.asymptotic import small_amplitude_speed_backward

        _, b_key, form, tag = key.split("_", 3)
        branch = {"back": "backward", "fwd": "forward"}[b_key]
        p = Params(SMALL_BETA, *SMALL_BETA_POINTS[tag])
        if form == "exact":
            fn = (
                small_amplitude_speed_backward
                if branch == "backward"
                else small_amplitude_speed_forward
            )
            return fn(*p.as_tuple())[0] / SMALL_BETA**2
        return speed(branch, form, p) / SMALL_BETA**2
    if key.startswith("D_"):
        from swimcore.approximations.speed_difference import numeric_difference

        return numeric_difference(Params(*DIFFERENCE_POINTS[key[2:]][1]))
    if key.startswith("beta_c_"):
        w = float(key.split("_")[2][1:])
        return transition(tail, Params(1.0, 0.1, w), "beta", 1.0)
    if key.startswith("omega_c_"):
        return transition(tail, Params(1.0, 0.06, 12.0), "omega", 12.0)
    if key.startswith("V_back_") or key.startswith("V_fwd_"):
        branch = "backward" if key.startswith("V_back") else "forward"
        return speed(branch, tail, Params(1.0, 0.06, 2.0))
    if key.startswith("V_over_beta2_"):
        b = {"b001": 0.01, "b004": 0.04}[tail]
        return speed("forward", "numeric", Params(b, 0.06, 2.0)) / b**2
    if key == "V2_small_amplitude":
        return small_amplitude_speed_forward(1.0, 0.06, 2.0)[0]
    raise KeyError(key)
