"""Analytic reference solutions for the verification tests (physics-notes.md section 12).

Sod: exact Riemann solver for ideal gases (Toro's pressure function, Newton iteration).
Sedov: the similarity solution integrated from the shock inwards (physics-notes section 12).
Noh: closed form.
"""
import math

import numpy as np


def sod_exact(x, t, x0=0.5, gamma=1.4, left=(1.0, 0.0, 1.0), right=(0.125, 0.0, 0.1)):
    """Density, velocity, pressure of the exact Riemann solution at positions x (array)."""
    rl, ul, pl = left
    rr, ur, pr = right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    g = gamma

    def f(p, rk, pk, ck):
        if p > pk:
            a, b = 2 / ((g + 1) * rk), (g - 1) / (g + 1) * pk
            return (p - pk) * math.sqrt(a / (p + b)), math.sqrt(a / (b + p)) * (1 - (p - pk) / (2 * (b + p)))
        return (2 * ck / (g - 1)) * ((p / pk) ** ((g - 1) / (2 * g)) - 1), (1 / (rk * ck)) * (p / pk) ** (-(g + 1) / (2 * g))

    p = 0.5 * (pl + pr)
    for _ in range(100):
        fl, dl = f(p, rl, pl, cl)
        fr, dr = f(p, rr, pr, cr)
        dp = (fl + fr + ur - ul) / (dl + dr)
        p = max(p - dp, 1e-12)
        if abs(dp) < 1e-14 * p:
            break
    fl, _ = f(p, rl, pl, cl)
    fr, _ = f(p, rr, pr, cr)
    us = 0.5 * (ul + ur) + 0.5 * (fr - fl)
    out_r, out_u, out_p = (np.empty_like(x) for _ in range(3))
    for k, xx in enumerate(np.asarray(x, dtype=float)):
        s = (xx - x0) / t if t > 0 else (-1e30 if xx < x0 else 1e30)
        if s < us:  # left of contact
            if p > pl:
                sl = ul - cl * math.sqrt((g + 1) / (2 * g) * p / pl + (g - 1) / (2 * g))
                state = (rl * ((p / pl + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p / pl + 1)), us, p) if s > sl else left
            else:
                shl = ul - cl
                cml = cl * (p / pl) ** ((g - 1) / (2 * g))
                stl = us - cml
                if s < shl:
                    state = left
                elif s > stl:
                    state = (rl * (p / pl) ** (1 / g), us, p)
                else:
                    c = 2 / (g + 1) * (cl + (g - 1) / 2 * (ul - s))
                    uu = 2 / (g + 1) * (cl + (g - 1) / 2 * ul + s)
                    state = (rl * (c / cl) ** (2 / (g - 1)), uu, pl * (c / cl) ** (2 * g / (g - 1)))
        else:
            if p > pr:
                sr = ur + cr * math.sqrt((g + 1) / (2 * g) * p / pr + (g - 1) / (2 * g))
                state = (rr * ((p / pr + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p / pr + 1)), us, p) if s < sr else right
            else:
                shr = ur + cr
                cmr = cr * (p / pr) ** ((g - 1) / (2 * g))
                str_ = us + cmr
                if s > shr:
                    state = right
                elif s < str_:
                    state = (rr * (p / pr) ** (1 / g), us, p)
                else:
                    c = 2 / (g + 1) * (cr - (g - 1) / 2 * (ur - s))
                    uu = 2 / (g + 1) * (-cr + (g - 1) / 2 * ur + s)
                    state = (rr * (c / cr) ** (2 / (g - 1)), uu, pr * (c / cr) ** (2 * g / (g - 1)))
        out_r[k], out_u[k], out_p[k] = state
    return out_r, out_u, out_p, p, us


def sedov_alpha(gamma):
    """Energy constant alpha and xi0 = alpha^(-1/5) of the spherical Sedov-Taylor blast."""
    g = gamma

    def rhs(lam, y):
        U, Om, Pi = y
        w = U - lam
        den = w - g * Pi / (Om * w)
        dU = (1.5 * U - 3 * Pi / (Om * w) + 2 * g * Pi * U / (lam * Om * w)) / den
        # physics-notes: U' = [3U/2 - 3Pi/(Om w) + 2 g Pi U/(lam Om w)] / [w - g Pi/(Om w)]
        dOm = -Om * (dU + 2 * U / lam) / w
        dPi = Pi * (3 - g * (dU + 2 * U / lam)) / w
        return np.array([dU, dOm, dPi])

    # integrate in s = ln(lam) from 0 down to ln(1e-6); d/ds = lam d/dlam
    y = np.array([2 / (g + 1), (g + 1) / (g - 1), 2 / (g + 1)])
    s, s_end, n = 0.0, math.log(1e-6), 20000
    h = (s_end - s) / n
    integ = 0.0

    def integrand(lam, y):
        U, Om, Pi = y
        return lam ** 2 * (0.5 * Om * U * U + Pi / (g - 1))

    def F(s, y):
        lam = math.exp(s)
        return lam * rhs(lam, y)

    prev = integrand(1.0, y) * 1.0
    for _ in range(n):
        k1 = F(s, y)
        k2 = F(s + h / 2, y + h / 2 * k1)
        k3 = F(s + h / 2, y + h / 2 * k2)
        k4 = F(s + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        s += h
        cur = integrand(math.exp(s), y) * math.exp(s)
        integ += 0.5 * (prev + cur) * (-h)  # d lam = lam ds, integrating from small to 1
        prev = cur
    alpha = 16 * math.pi / 25 * integ
    return alpha, alpha ** -0.2


def noh_planar(gamma=5.0 / 3.0, u0=1.0, rho0=1.0):
    """Post-shock density, pressure and shock speed of the planar Noh problem."""
    rho2 = rho0 * (gamma + 1) / (gamma - 1)
    us = 0.5 * (gamma - 1) * u0
    p2 = 0.5 * (gamma + 1) * rho0 * u0 * u0
    return rho2, p2, us


def sedov_profile(gamma, n=4000, lam_min=1e-3):
    """Self-similar Sedov-Taylor profile behind the shock, from lambda = 1 down to lam_min.

    Same ODE as sedov_alpha (physics-notes section 12), integrated with RK4 in ln(lambda).
    Returns arrays lam = r/R, Om = rho/rho0, U = u/Rdot, Pi = p/(rho0 Rdot^2), ordered from the
    shock (lam = 1) inwards. With R(t) = xi0 (E t^2/rho0)^(1/5), Rdot = 2 R/(5 t).
    """
    g = gamma

    def F(s, y):
        lam = math.exp(s)
        U, Om, Pi = y
        w = U - lam
        dU = (1.5 * U - 3 * Pi / (Om * w) + 2 * g * Pi * U / (lam * Om * w)) / (w - g * Pi / (Om * w))
        dOm = -Om * (dU + 2 * U / lam) / w
        dPi = Pi * (3 - g * (dU + 2 * U / lam)) / w
        return lam * np.array([dU, dOm, dPi])

    y = np.array([2 / (g + 1), (g + 1) / (g - 1), 2 / (g + 1)])
    s, h = 0.0, math.log(lam_min) / n
    out = [(1.0, *y)]
    for _ in range(n):
        k1 = F(s, y)
        k2 = F(s + h / 2, y + h / 2 * k1)
        k3 = F(s + h / 2, y + h / 2 * k2)
        k4 = F(s + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        s += h
        out.append((math.exp(s), *y))
    a = np.array(out)
    return a[:, 0], a[:, 2], a[:, 1], a[:, 3]
