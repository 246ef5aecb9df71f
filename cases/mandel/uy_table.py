#!/usr/bin/python3
"""Print the [[bc]] function table of cases/mandel/case.toml: the top plate's displacement
u_y(b, t) of Mandel's series solution (Abousleiman et al. 1996; app/src/exact/mandel.rs has the
same series, and tests/tests/mandel.rs checks this table against it).

    /usr/bin/python3 uy_table.py > table.txt     # then paste into case.toml

Material and geometry as in case.toml: G = 1 GPa, nu = 0.2, nu_u = 0.4, F = 1 MN/m, a = b = 1 m,
c = 1 m^2/s. Points: (0, 0), a step to the undrained value at t = 1e-9 s, then 20 log-spaced
times from 1e-4 s to the time step 2.5e-3 s, every step up to 0.3 s, every 0.01 s up to 1 s
(t_end) and every 0.05 s up to 2 s: linear interpolation is then within 1e-5 of |u_y(b, 0+)|
of the series at every step.
"""
import math

G, NU, NU_U, F, A, B, C = 1e9, 0.2, 0.4, 1e6, 1.0, 1.0, 1.0
K = (1 - NU) / (NU_U - NU)


def roots(count):
    out = []
    for n in range(1, count + 1):
        lo, hi = ((n - 1) * math.pi, (n - 0.5) * math.pi)
        if n == 1:
            lo = 1e-6
        f = lambda a: math.sin(a) - K * a * math.cos(a)
        flo = f(lo)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            if (f(mid) > 0) == (flo > 0):
                lo = mid
            else:
                hi = mid
        out.append(0.5 * (lo + hi))
    return out


ROOTS = roots(4000)


def uy(t):
    tf = C * t / A**2
    s = 0.0
    for a in ROOTS:
        d = math.exp(-a * a * tf)
        s += math.sin(a) * math.cos(a) / (a - math.sin(a) * math.cos(a)) * d
        if d < 1e-17:
            break
    return (-F * (1 - NU) / (2 * G * A) + F * (1 - NU_U) / (G * A) * s) * B


def main():
    times = {1e-4 * 25 ** (i / 20) for i in range(20)}
    times |= {round(2.5e-3 * i, 12) for i in range(1, 121)}
    times |= {round(0.3 + 0.01 * i, 12) for i in range(71)}
    times |= {round(1.0 + 0.05 * i, 12) for i in range(21)}
    times = sorted(times)
    u0 = -F * (1 - NU_U) * B / (2 * G * A)
    pts = [(0.0, 0.0), (1e-9, u0)] + [(t, uy(t)) for t in times]
    print("points = [")
    for t, u in pts:
        print(f"  [{t:.6e}, {u:.9e}],")
    print("]")


if __name__ == "__main__":
    main()
