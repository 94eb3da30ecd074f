"""An independent reference implementation of method.md §1-3 in numpy.

Written from the text of method.md (kernels with support h, the density
summation and every gradient, Laplacian and divergence formula), not from
sphv's C++ sources, so that the two can check each other. Deliberately
simple: dense N x N pair arrays, no neighbour lists, no cleverness.

Kernel derivatives were derived by hand from the shapes of method.md §2
(and are checked against complex-step derivatives by self_test()).
"""
import math

import numpy as np

KERNELS = ["poly6", "spiky", "cubic", "quintic", "wendland-c2", "wendland-c4", "gaussian"]

# Brookshaw's regularisation, method.md §3: eta^2 = 0.01 h^2.
BROOKSHAW_ETA2 = 0.01


def sigma(name, d, h):
    """Normalisation constants of the table in method.md §2."""
    pi = math.pi
    e9 = math.exp(-9.0)
    table = {
        "poly6": (4.0 / (pi * h**8), 315.0 / (64.0 * pi * h**9)),
        "spiky": (10.0 / (pi * h**5), 15.0 / (pi * h**6)),
        "cubic": (40.0 / (7.0 * pi * h**2), 8.0 / (pi * h**3)),
        "quintic": (63.0 / (478.0 * pi * h**2), 9.0 / (40.0 * pi * h**3)),
        "wendland-c2": (7.0 / (pi * h**2), 21.0 / (2.0 * pi * h**3)),
        "wendland-c4": (9.0 / (pi * h**2), 495.0 / (32.0 * pi * h**3)),
        "gaussian": (9.0 / (pi * h**2 * (1.0 - e9)),
                     1.0 / (4.0 * pi * h**3 * (math.sqrt(pi) * math.erf(3.0) / 108.0 - e9 / 18.0))),
    }
    return table[name][0 if d == 2 else 1]


def _pos(a):
    return np.where(a > 0.0, a, 0.0)


def kernel(name, d, h, r):
    """W(r), W'(r), W''(r) for an array of distances r (zero for r >= h)."""
    r = np.asarray(r, dtype=float)
    s = sigma(name, d, h)
    q = r / h
    inside = r < h
    if name == "poly6":
        a = h * h - r * r
        W, dW, d2W = s * a**3, -6.0 * s * r * a**2, -6.0 * s * a * (h * h - 5.0 * r * r)
    elif name == "spiky":
        a = h - r
        W, dW, d2W = s * a**3, -3.0 * s * a**2, 6.0 * s * a
    elif name == "cubic":
        inner = q <= 0.5
        W = np.where(inner, s * (6 * q**3 - 6 * q**2 + 1), 2 * s * (1 - q)**3)
        dW = np.where(inner, s * (18 * q**2 - 12 * q) / h, -6 * s * (1 - q)**2 / h)
        d2W = np.where(inner, s * (36 * q - 12) / h**2, 12 * s * (1 - q) / h**2)
    elif name == "quintic":
        t = 3.0 * q
        a, b, c = _pos(3 - t), _pos(2 - t), _pos(1 - t)
        W = s * (a**5 - 6 * b**5 + 15 * c**5)
        dW = -15.0 * s / h * (a**4 - 6 * b**4 + 15 * c**4)   # d/dr = (3/h) d/dt, d/dt (3-t)^5 = -5 (3-t)^4
        d2W = 180.0 * s / h**2 * (a**3 - 6 * b**3 + 15 * c**3)
    elif name == "wendland-c2":
        a = 1 - q
        W = s * a**4 * (1 + 4 * q)
        dW = -20.0 * s * q * a**3 / h
        d2W = -20.0 * s * a**2 * (1 - 4 * q) / h**2
    elif name == "wendland-c4":
        a = 1 - q
        W = s * a**6 * (1 + 6 * q + 35.0 * q * q / 3.0)
        dW = -56.0 / 3.0 * s * q * a**5 * (1 + 5 * q) / h
        d2W = -56.0 / 3.0 * s * a**4 * (1 + 4 * q - 35 * q * q) / h**2
    elif name == "gaussian":
        g = np.exp(-9.0 * q * q)
        W, dW, d2W = s * g, -18.0 * s * q * g / h, s * (324.0 * q * q - 18.0) * g / h**2
    else:
        raise ValueError(name)
    z = np.zeros_like(r)
    return np.where(inside, W, z), np.where(inside, dW, z), np.where(inside, d2W, z)


def laplacian_of_kernel(name, d, h, r):
    """lap W = W'' + (d-1) W'/r (method.md §1); at r = 0 the limit d W''(0)
    for kernels with W'(0) = 0, and NaN for spiky (W'(0) != 0: infinite)."""
    W, dW, d2W = kernel(name, d, h, r)
    with np.errstate(divide="ignore", invalid="ignore"):
        lap = d2W + (d - 1) * dW / r
    at0 = r == 0.0
    lap0 = np.nan if name == "spiky" else d * kernel(name, d, h, np.zeros(1))[2][0]
    return np.where(at0, lap0, lap)


def self_test():
    """W' against complex-step derivatives of W (exact to rounding), W''
    against the complex step of W', integral of W = 1 by Gauss-Legendre."""
    x, w = np.polynomial.legendre.leggauss(40)
    for name in KERNELS:
        for d in (2, 3):
            h = 0.7
            r = np.linspace(0.013, 0.987, 57) * h
            r = r[np.min(np.abs(r[:, None] / h - np.array([1 / 3, 0.5, 2 / 3])[None, :]), axis=1) > 1e-3]
            eps = 1e-30
            Wc = _complex_W(name, d, h, r + 1j * eps)
            _, dW, d2W = kernel(name, d, h, r)
            assert np.allclose(Wc.imag / eps, dW, rtol=1e-12, atol=1e-12 * np.max(np.abs(dW))), name
            dWc = _complex_dW(name, d, h, r + 1j * eps)
            assert np.allclose(dWc.imag / eps, d2W, rtol=1e-12, atol=1e-12 * np.max(np.abs(d2W))), name
            total = 0.0
            edges = [0, 1 / 3, 0.5, 2 / 3, 1]
            for a, b in zip(edges[:-1], edges[1:]):
                rr = h * (0.5 * (a + b) + 0.5 * (b - a) * x)
                total += 0.5 * (b - a) * h * np.sum(w * kernel(name, d, h, rr)[0] * rr**(d - 1))
            total *= 2 * math.pi if d == 2 else 4 * math.pi
            assert abs(total - 1.0) < 1e-12, (name, d, total)


def _complex_W(name, d, h, r):
    # The same shapes as kernel(), for complex r inside the support.
    s = sigma(name, d, h)
    q = r / h
    if name == "poly6":
        return s * (h * h - r * r)**3
    if name == "spiky":
        return s * (h - r)**3
    if name == "cubic":
        return np.where(q.real <= 0.5, s * (6 * q**3 - 6 * q**2 + 1), 2 * s * (1 - q)**3)
    if name == "quintic":
        t = 3 * q
        f = lambda a: np.where(a.real > 0, a**5, 0)
        return s * (f(3 - t) - 6 * f(2 - t) + 15 * f(1 - t))
    if name == "wendland-c2":
        return s * (1 - q)**4 * (1 + 4 * q)
    if name == "wendland-c4":
        return s * (1 - q)**6 * (1 + 6 * q + 35 * q * q / 3)
    return s * np.exp(-9 * q * q)


def _complex_dW(name, d, h, r):
    # The closed forms of W' again, for complex r (W'' is checked against their complex step).
    s = sigma(name, d, h)
    q = r / h
    if name == "poly6":
        return -6 * s * r * (h * h - r * r)**2
    if name == "spiky":
        return -3 * s * (h - r)**2
    if name == "cubic":
        return np.where(q.real <= 0.5, s * (18 * q**2 - 12 * q) / h, -6 * s * (1 - q)**2 / h)
    if name == "quintic":
        t = 3 * q
        f = lambda a: np.where(a.real > 0, a**4, 0)
        return -15 * s / h * (f(3 - t) - 6 * f(2 - t) + 15 * f(1 - t))
    if name == "wendland-c2":
        return -20 * s * q * (1 - q)**3 / h
    if name == "wendland-c4":
        return -56 / 3 * s * q * (1 - q)**5 * (1 + 5 * q) / h
    return -18 * s * q * np.exp(-9 * q * q) / h


class Particles:
    """x (N, d), mass (N,), rho_given (N,; NaN where summed)."""

    def __init__(self, x, mass, rho_given):
        self.x = np.asarray(x, dtype=float)
        self.mass = np.asarray(mass, dtype=float)
        self.rho_given = np.asarray(rho_given, dtype=float)
        self.n, self.d = self.x.shape


class Reference:
    """Every quantity of `sphv eval` for one particle set, kernel and h."""

    def __init__(self, p, kernel_name, h):
        self.p, self.k, self.h, d = p, kernel_name, h, p.d
        rij = p.x[:, None, :] - p.x[None, :, :]          # r_i - r_j
        r = np.sqrt(np.sum(rij * rij, axis=2))
        self.nbr = r < h                                  # neighbours: r < h, self included
        W, dW, _ = kernel(kernel_name, d, h, r)
        self.W = np.where(self.nbr, W, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where((r > 0)[:, :, None], rij / r[:, :, None], 0.0)
        self.gradW = np.where(self.nbr[:, :, None], dW[:, :, None] * e, 0.0)  # grad_i W(r_i - r_j)
        self.lapW = np.where(self.nbr, laplacian_of_kernel(kernel_name, d, h, r), 0.0)
        self.rij, self.r = rij, r
        summed = self.W @ p.mass                          # rho_i = sum_j m_j W_ij
        self.rho = np.where(np.isnan(p.rho_given), summed, p.rho_given)
        self.V = p.mass / self.rho

    def gradients(self, f):
        m, rho, V, G = self.p.mass, self.rho, self.V, self.gradW
        out = {}
        out["basic"] = np.einsum("ijk,j->ik", G, V * f)
        df = f[None, :] - f[:, None]                      # f_j - f_i
        out["difference"] = np.einsum("ijk,ij,j->ik", G, df, m) / rho[:, None]
        coef = f[:, None] / rho[:, None]**2 + (f / rho**2)[None, :]
        out["symmetric"] = rho[:, None] * np.einsum("ijk,ij,j->ik", G, coef, m)
        s = np.einsum("ijk,ij,j->ik", G, df, V)
        rji = -self.rij                                   # r_j - r_i
        M = np.einsum("ija,ijb,j->iab", G, rji, V)        # sum_j V_j gradW_ij (x) (r_j - r_i)
        out["corrected"] = np.linalg.solve(M, s[:, :, None])[:, :, 0]
        return out

    def laplacians(self, f):
        m, rho, V, G = self.p.mass, self.rho, self.V, self.gradW
        out = {}
        if self.k == "spiky":
            out["basic"] = np.full(self.p.n, np.nan)     # needs lapW(0) = infinity
        else:
            out["basic"] = self.lapW @ (V * f)
        df = f[None, :] - f[:, None]
        grad_rho = np.einsum("ijk,j->ik", G, m)
        lap_off = np.where(np.eye(self.p.n, dtype=bool), 0.0, self.lapW)  # j = i: f_j - f_i = 0
        bracket = lap_off - 2.0 / rho[:, None] * np.einsum("ijk,ik->ij", G, grad_rho)
        out["difference"] = np.sum(m[None, :] * df * bracket, axis=1) / rho
        rdotg = np.einsum("ijk,ijk->ij", self.rij, G)
        out["brookshaw"] = 2.0 * np.sum(V[None, :] * (-df) * rdotg /
                                        (self.r**2 + BROOKSHAW_ETA2 * self.h**2), axis=1)
        return out

    def divergences(self, w):
        m, rho, V, G = self.p.mass, self.rho, self.V, self.gradW
        dw = w[None, :, :] - w[:, None, :]
        return {"basic": np.einsum("ijk,jk,j->i", G, w, V),
                "difference": np.einsum("ijk,ijk,j->i", G, dw, m) / rho}


if __name__ == "__main__":
    self_test()
    print("sph_reference self-test passed")
