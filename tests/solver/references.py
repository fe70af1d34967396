"""Independent reference solutions for the solver tests (no solver code used).

Simply supported Euler–Bernoulli beam, span L (m), bending stiffness EI (N·m²),
mass per length μ (kg/m); modes φ_k(x) = sin(kπx/L), ω_k = (kπ/L)²·√(EI/μ),
modal mass μL/2. Deflection w positive up; loads positive down.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def ss_omega(k, L, EI, mu):
    """Natural circular frequencies (rad/s) of a simply supported beam."""
    k = np.asarray(k, dtype=float)
    return (k * np.pi / L) ** 2 * np.sqrt(EI / mu)


def fryba_moving_force(x, t, Q, v, L, EI, mu, n_modes=60):
    """Deflection w(x, t) (m, up) under a constant force Q (N, down) crossing at speed v.

    Frýba, *Vibration of Solids and Structures under Moving Loads* (1972), §1.2,
    undamped modal series: with Ω_k = kπv/L and modal load (2Q/μL) sin(Ω_k t)
    while 0 ≤ t ≤ L/v,

        q_k(t) = (2Q/μL)/(ω_k² − Ω_k²) · [sin Ω_k t − (Ω_k/ω_k) sin ω_k t],

    and free vibration from the state at t = L/v afterwards; w = −Σ q_k sin(kπx/L).
    t may be an array; times t < 0 give 0.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    k = np.arange(1, n_modes + 1)[:, None]
    w_k = ss_omega(k, L, EI, mu)
    W_k = k * np.pi * v / L
    f = 2.0 * Q / (mu * L)
    amp = f / (w_k**2 - W_k**2)
    tc = L / v
    tt = np.clip(t, 0.0, tc)[None, :]
    q = amp * (np.sin(W_k * tt) - (W_k / w_k) * np.sin(w_k * tt))
    qd = amp * (W_k * np.cos(W_k * tt) - W_k * np.cos(w_k * tt))
    after = t[None, :] > tc
    dt_free = np.maximum(t[None, :] - tc, 0.0)
    q_free = q * np.cos(w_k * dt_free) + qd / w_k * np.sin(w_k * dt_free)
    q = np.where(after, q_free, q)
    q = np.where(t[None, :] < 0.0, 0.0, q)
    return -(np.sin(k * np.pi * x / L) * q).sum(axis=0)


def sprung_mass_modal_ode(L, EI, mu, m_s, k_s, c_s, v, t_end, n_modes=8, x_out=None, g=9.80665, rtol=1e-8, atol=1e-9,
                          method="DOP853", position=None, rho=None):
    """A sprung mass crossing a simply supported beam: coupled modal ODE by solve_ivp.

    Body mass m_s (kg) on a spring k_s (N/m) and dashpot c_s (N·s/m) over a
    massless wheel that stays on the beam at x = v·t (entering at t = 0), or at x(t) given by
    ``position(t) → (x, ẋ)`` (m, m/s); ``rho(x) → (ρ, dρ/dx)`` an irregularity (m, up) under the
    wheel (default none). z is the body displacement from its static position (m, up); q_k the
    modal amplitudes with mass-normalised modes ψ_k = √(2/(μL))·sin(kπx/L).
    Contact force (N, down on the beam), with the wheel at w_c + ρ:

        λ = m_s g + k_s (w_c + ρ − z) + c_s (ẇ_c + ρ′ẋ − ż),  w_c = Σ ψ_k(x) q_k,
        m_s z̈ = k_s (w_c + ρ − z) + c_s (ẇ_c + ρ′ẋ − ż),      q̈_k + ω_k² q_k = −ψ_k(x) λ  (0 ≤ x ≤ L).

    Returns t, beam deflection at x_out (default midspan), body acceleration z̈
    and λ on the grid of solve_ivp's dense output.
    """
    x_out = L / 2 if x_out is None else x_out
    k = np.arange(1, n_modes + 1)
    w_k = ss_omega(k, L, EI, mu)
    norm = np.sqrt(2.0 / (mu * L))

    kpl = k * np.pi / L
    zero = np.zeros(n_modes)

    def shapes(x):
        if not 0.0 <= x <= L:
            return zero, zero
        return norm * np.sin(kpl * x), (norm * kpl) * np.cos(kpl * x)

    def contact(t, y):
        q, qd, z, zd = y[:n_modes], y[n_modes:2 * n_modes], y[-2], y[-1]
        x, xd = (v * t, v) if position is None else position(t)
        r, dr = (0.0, 0.0) if rho is None else rho(x)
        psi, dpsi = shapes(x)
        wc = psi @ q + r
        wcd = dpsi @ q * xd + psi @ qd + dr * xd
        spring = k_s * (wc - z) + c_s * (wcd - zd)
        return psi, m_s * g + spring, spring

    def rhs(t, y):
        q, qd = y[:n_modes], y[n_modes:2 * n_modes]
        psi, lam, spring = contact(t, y)
        qdd = -(w_k**2) * q - psi * lam
        zdd = spring / m_s
        return np.concatenate([qd, qdd, [y[-1], zdd]])

    y0 = np.zeros(2 * n_modes + 2)
    sol = solve_ivp(rhs, (0.0, t_end), y0, method=method, rtol=rtol, atol=atol, dense_output=True)
    t = np.linspace(0.0, t_end, 4001)
    Y = sol.sol(t)
    w_mid = norm * np.sin(k * np.pi * x_out / L) @ Y[:n_modes]
    zdd = np.array([rhs(ti, Y[:, i])[-1] for i, ti in enumerate(t)])
    lam = np.array([contact(ti, Y[:, i])[1] for i, ti in enumerate(t)])
    return t, w_mid, zdd, lam


def moving_force_modal_ode(L, EI, mu, Q, position, t_end, x_out, n_modes=30, t_eval=None, rtol=1e-10, atol=1e-13):
    """Deflection w(x_out, t) (m, up) under a force Q (N, down) at x(t) = ``position(t)`` (m; any
    motion, e.g. accelerating), by the undamped modal ODE q̈_k + ω_k² q_k = −(2Q/μL)·sin(kπx/L)
    for 0 ≤ x ≤ L (zero off the beam), solved by solve_ivp (DOP853, max step 1/(20·f_top));
    w = Σ q_k sin(kπ x_out/L). Returns w on ``t_eval`` (default 2001 points on [0, t_end])."""
    k = np.arange(1, n_modes + 1)
    w_k = ss_omega(k, L, EI, mu)
    f = 2.0 * Q / (mu * L)

    def rhs(t, y):
        x = position(t)
        load = f * np.sin(k * np.pi * x / L) if 0.0 <= x <= L else np.zeros(n_modes)
        return np.concatenate([y[n_modes:], -(w_k**2) * y[:n_modes] - load])

    t_eval = np.linspace(0.0, t_end, 2001) if t_eval is None else t_eval
    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * n_modes), method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol,
                    max_step=2 * np.pi / w_k[-1] / 20)
    return np.sin(k * np.pi * x_out / L) @ sol.y[:n_modes]
