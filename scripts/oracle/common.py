"""Exact helpers shared by the oracle's scripts (standard library only; no polyoracle code and
nothing of the case generator). Not an op: scripts/oracle/run runs no job for it."""


def convex_chain(points, nrm):
    """The corners of the convex hull of distinct points on one plane with normal nrm, in order:
    Andrew's monotone chain on the two coordinates other than k, the axis of the largest |nrm[k]|,
    counter-clockwise seen from the side where that coordinate grows (collinear points dropped).
    -> (corners, k)."""
    k = max(range(3), key=lambda t: abs(nrm[t]))
    i1, i2 = (k + 1) % 3, (k + 2) % 3
    P = sorted(points, key=lambda p: (p[i1], p[i2]))

    def cr(o, a, b):
        return (a[i1] - o[i1]) * (b[i2] - o[i2]) - (a[i2] - o[i2]) * (b[i1] - o[i1])

    def chain(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and cr(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    return chain(P)[:-1] + chain(P[::-1])[:-1], k


def char_coeffs(m):
    """(trace, sum of the principal 2x2 minors, determinant) of a 3x3 matrix: its characteristic
    polynomial is x^3 - t x^2 + s x - d (exact on exact entries)."""
    t = m[0][0] + m[1][1] + m[2][2]
    s = (m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0]
         + m[1][1] * m[2][2] - m[1][2] * m[2][1])
    d = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
         - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
         + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    return t, s, d
