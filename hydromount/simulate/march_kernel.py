"""A sweep's continuation over frequencies in one compiled call, around the Newton iteration.

:func:`make_march` makes the loop that :mod:`.march` hands a run of frequencies to: for each,
the predicted start (:func:`predict_states`, the Lagrange extrapolation of the previous
periodic states, which the frequency-by-frequency path of :mod:`.sweep` runs too), one call of
the Newton iteration of :mod:`.periodic_kernel` for all the lanes, and the history brought up
to date.  Plain Python that numba compiles (``cache=True``), or runs interpreted with
``backend="python"``.
"""

from __future__ import annotations

import numpy as np

from ..components.kernelfn import kernel_function

__all__ = ["make_march", "predict_states"]

_periodic = None  # bound by jit.build to the combination's compiled Newton iteration


@kernel_function
def predict_states(hist_f, hist_y, n_hist, f_next, out):
    """The continuation's predictor: ``out`` (L, S) = Σ_k w_k ``hist_y[k]``, the Lagrange
    extrapolation to ``f_next`` [Hz] of the periodic states at the frequencies ``hist_f[:n_hist]``
    (w_k = Π_{m≠k} (f_next − f_m) / (f_k − f_m)); zeros when ``n_hist`` is 0."""
    L, S = out.shape
    for a in range(L):
        for b in range(S):
            out[a, b] = 0.0
    for k in range(n_hist):
        wk = 1.0
        for m in range(n_hist):
            if m != k:
                wk *= (f_next - hist_f[m]) / (hist_f[k] - hist_f[m])
        for a in range(L):
            for b in range(S):
                out[a, b] += wk * hist_y[k, a, b]


def make_march(key: tuple, ic_const: tuple | None = None):
    """The continuation over frequencies for a layout key, in one compiled call.

    Returns ``march(freqs, run, hist, lanes, tables, sens_rows, ic, out)``:

    Parameters
    ----------
    freqs : numpy.ndarray, shape (F,)
        The sweep's frequencies [Hz].
    run : tuple of int
        ``i0``, ``i1``, ``n_hist``: the frequencies ``i0 .. i1 − 1`` to solve, and how many of
        the history's entries hold states.
    hist : tuple of numpy.ndarray
        Brought up to date: ``hist_f`` (H,) the history's frequencies [Hz], oldest first,
        ``hist_y`` (H, L, S) their periodic states [their units], ``h`` (L,) the steps the last
        frequency proposed [rad].
    lanes : tuple of numpy.ndarray
        The same at every frequency: ``X`` (L,) the stroke amplitudes [m], ``B_in`` (L, S, S)
        Newton's matrix to start from (scaled [-], NaN: none).
    tables : tuple of numpy.ndarray
        Per frequency (the first axis, F): ``scale`` (F, L, S), ``atol_y`` (F, L, S) [the
        states' units], ``atol_f`` (F, L) [N rad], ``c`` (F, NC) the model's float tables,
        ``ctrl`` (F, N_NEWTON_CTRL) float64 and ``opts`` (F, N_NEWTON_OPTS) int64 the Newton
        iteration's settings (:func:`.periodic_kernel.make_periodic`).
    sens_rows, ic : numpy.ndarray
        The quadratures whose sensitivities are integrated; the model's integer table.
    out : tuple of numpy.ndarray
        The Newton iteration's outputs (:func:`.periodic_kernel.make_periodic`), each with the
        frequency as its first axis.
    """
    KEY = (key, ic_const)

    def march(freqs, run, hist, lanes, tables, sens_rows, ic, out):
        """Frequencies ``i0 .. i1 − 1`` of a sweep (their inputs and outputs indexed by the
        frequency first), each from the Lagrange extrapolation of the previous periodic
        states (the last ``n_hist`` of ``hist_f``, ``hist_y``, oldest first; zeros when there
        are none) and the steps ``h`` the previous frequency proposed; the history and ``h``
        are brought up to date.  Stops at the first frequency where a lane failed (its outputs
        written, the history not) and returns its index (``i1`` when none failed) and the
        history's length: the caller then handles that frequency as one call of
        :func:`.periodic.periodic_states` would be.  The predictor is :func:`predict_states`,
        which ``sweep._predict`` runs too, so the numbers are those of frequency by frequency."""
        _ = KEY  # part of the compiled function's cache key
        i0, i1, n_hist = run
        hist_f, hist_y, h = hist
        X_all, B_in = lanes
        scale_all, atol_y_all, atol_f_all, c_all, ctrl_all, opts_all = tables
        (y_out, quad_out, ext_out, cycles_out, delta_out, resid_out, conv_out, steps_out, h_out,
         B_out, evals_out, fail_out) = out  # fmt: skip
        L, S = hist_y.shape[1], hist_y.shape[2]
        H = hist_f.shape[0]
        guess = np.zeros((L, S))
        for i in range(i0, i1):
            predict_states(hist_f, hist_y, n_hist, freqs[i], guess)
            _periodic(
                (guess, X_all, h, scale_all[i], atol_y_all[i], atol_f_all[i], B_in),
                ctrl_all[i], opts_all[i], sens_rows, c_all[i], ic,
                (y_out[i], quad_out[i], ext_out[i], cycles_out[i], delta_out[i], resid_out[i],
                 conv_out[i], steps_out[i], h_out[i], B_out[i], evals_out[i], fail_out[i]),
            )  # fmt: skip
            for a in range(L):
                if fail_out[i, a, 0] != 0.0:
                    return i, n_hist
            if n_hist == H:  # keep the last H: drop the oldest
                for k in range(H - 1):
                    hist_f[k] = hist_f[k + 1]
                    for a in range(L):
                        for b in range(S):
                            hist_y[k, a, b] = hist_y[k + 1, a, b]
                n_hist -= 1
            hist_f[n_hist] = freqs[i]
            for a in range(L):
                for b in range(S):
                    hist_y[n_hist, a, b] = y_out[i, a, b]
                h[a] = h_out[i, a]
            n_hist += 1
        return i1, n_hist

    return march
