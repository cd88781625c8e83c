"""The paper's windows and parameter settings: what Fig. 3, 4 and 5 (and the regime maps)
show, in the paper's words where it gives them, else chosen to show what its text describes
(each choice is stated in the report's Choices)."""

import numpy as np

from ..model.params import Params

#: Fig. 4's three settings: (label, fixed params at the start, varied, window, axis label).
#: (c) starts at omega = 0.4, below the second pitchfork of the backward orbit (omega ~ 0.579,
#: where the stable interval of Fig. 4(c) begins), so that the window holds both pitchforks
FIG4 = (
    ("a", Params(0.5, 0.1, 2.0), "beta", (0.5, 2.0), r"$\beta$"),
    ("b", Params(1.0, 0.02, 10.0), "gamma", (0.02, 0.12), r"$\gamma$"),
    ("c", Params(1.0, 0.06, 0.4), "omega", (0.4, 20.0), r"$\omega$"),
)
#: Fig. 5 (the paper does not print its parameters; these show what its text describes):
#: (start, varied, end of the window, quantity).  (a) starts at omega = 0.4, below the
#: second pitchfork of the backward orbit (omega ~ 0.579), as Fig. 4(c) at the same beta, gamma
#: the Fig. 5 panels that draw the small-beta law R2 beside Eq. 27 (not (b): beta = 2), and
#: the largest beta it is drawn to in (c) (beyond, it grows as beta^2 and only stretches the axis)
SMALL_BETA_PANELS = ("a", "c")
SMALL_BETA_MAX = 2.0
#: Sec. 3.1's 'the optimum values can be tuned into stable region by setting gamma -> 0',
#: drawn in Fig. 5(a), (b): the backward branch at a larger gamma than the panel's, past the
#: transition at its optimum (Fig. 3(b): gamma_c ~ 0.117 at beta = 1; ~ 0.42 at beta = 2),
#: its optimum unstable, beside the panel's stable one
FIG5_LARGER_GAMMA = {"a": 0.2, "b": 0.6}
FIG5 = (
    ("a", Params(1.0, 0.06, 0.4), "omega", 30.0, "V"),
    ("b", Params(2.0, 0.3, 1.5), "omega", 30.0, "V"),  # larger beta and gamma
    ("c", Params(0.05, 0.1, 2.0), "beta", 6.0, "X"),
)

#: Fig. 3: (tag, start on the lower boundary at omega = 20, varied, window, zoom windows).
#: The windows hold the whole boundary of the backward orbit's stable region there: in
#: (a) the lower boundary, the nose (a turning point in omega at omega ~ 0.7275) and the
#: upper boundary up to beta = 6 (the atlas's range; it rises on, beta 30 at omega 1.69);
#: in (b) the curve, with its maximum in gamma at omega ~ 2.56, down to omega = 0.4 (no
#: nose there).  omega from 0.4, as Fig. 4(c) and 5(a); gamma >= 0 (the paper's c >= 0).
FIG3 = (
    (
        "a",
        Params(1.0, 0.1, 20.0),
        "beta",
        {"omega": (0.4, 20.0), "value": (0.5, 6.0)},
        {"omega": (0.4, 20.0), "value": (0.85, 1.9)},
    ),
    ("b", Params(1.0, 0.07, 20.0), "gamma", {"omega": (0.4, 20.0), "value": (0.0, 0.13)}, None),
)

#: the gammas of the regime maps that ``reproduce`` is to draw
PAPER_GAMMAS = (0.0, 0.06, 0.1, 1.0)


def fig3_windows():
    """The window of Fig. 3(a) (gamma = 0.1, beta against omega) with its zoom (``zoom``:
    the window of its second panel, None if none) and the cut of Fig. 3(b) (beta = 1, gamma
    against omega), as reproduce.FIG3 draws them."""
    (_, pa, _, wa, za), (_, pb, _, wb, _) = FIG3
    zoom = {"omega": za["omega"], "beta": za["value"]} if za else None
    return (
        {"gamma": pa.gamma, "omega": wa["omega"], "beta": wa["value"], "zoom": zoom},
        {"beta": pb.beta, "omega": wb["omega"], "gamma": wb["value"]},
    )


def fig3a_marks(fig3a, omega, beta):
    """What the atlas marks of Fig. 3(a) in a slice spanning ``omega``, ``beta`` (each
    (lo, hi)): the boxes that show something, each (omega range, beta range, label), clipped
    to the slice.  Fig. 3(a)'s whole window is left out where it holds the slice (from
    omega 0.4 and beta 0.5 to 20 and 6, it does the atlas's [0.5, 20] x [0.5, 6]): its box
    would be the frame; its zoom (beta 0.85 to 1.9, the lower boundary and the nose) is
    drawn."""

    def clip(rng, lim):
        return (max(rng[0], lim[0]), min(rng[1], lim[1]))

    marks = []
    for key, label in ((None, "Fig. 3(a) window"), ("zoom", "Fig. 3(a) zoom window")):
        box = fig3a if key is None else fig3a.get(key)
        if not box:
            continue
        w, b = clip(box["omega"], omega), clip(box["beta"], beta)
        if w[0] >= w[1] or b[0] >= b[1]:
            continue  # outside the slice
        if key is None and np.allclose([*w, *b], [*omega, *beta], rtol=1e-9, atol=0):
            continue  # the whole slice: the frame
        marks.append((w, b, label))
    return marks
