#!/usr/bin/python3
"""Independent reference for the Stokes drag on a cylinder moving midway between two plane walls
(the settling disk of configs/stokes_settling.json and the fixed disk between moving walls of
tests/coupler): Taylor-Hood P2-P1 finite elements on a body-fitted mesh, solved directly.

In the frame of the cylinder (radius a, walls at y = +-1, half-width 1) the walls and the fluid
far up- and downstream move at -U (plug flow, the exact far field: the lab fluid at rest, no net
flux), the cylinder's surface is at rest. The viscous form is 2 eta D(u):D(v); the drag is the
reaction of the cylinder's velocity rows, F_x = -sum_i (A u - B^T p)_{x,i} over its surface
nodes (the weak form's boundary traction integrated against the unit test function). The mesh:
rings of N points on circles r = a ... 0.8 graded so that the cells are about square, and a
tensor grid outside, triangulated by Delaunay (scipy), triangles inside the cylinder dropped;
the curved surface is a polygon of N sides (its area error ~ (2 pi^2 / 3) / N^2 sets the
geometric error). Printed: F / (eta U) for N = 96, 192, 384 and Faxen's series (Faxen 1946, as
given by Happel & Brenner 1965, the formula coupler tests and docs/validation.md use),
F = 4 pi eta U / (ln(1/k) - 0.9157 + 1.7244 k^2 - 1.7302 k^4 + 2.4056 k^6 - 4.5913 k^8), k = a.

usage: scripts/channel_cylinder_reference.py [a ...]   (default a = 0.2 and 0.1)
       scripts/channel_cylinder_reference.py --couette [a ...]   (couette_free_rotation; 0.2)
"""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import Delaunay


def channel_points(r_out, h_out, length):
    """The tensor grid of the channel [-length, length] x [-1, 1] outside the rings (radius
    r_out): spacing h_out (the outer ring's) across and near the body, growing by 8 % a cell to
    at most 0.1 beyond |x| = 1.2."""
    ys = np.linspace(-1.0, 1.0, int(np.ceil(2.0 / h_out)) + 1)
    xs, hx = [0.0], h_out
    while xs[-1] < length:
        xs.append(xs[-1] + hx)
        if xs[-1] > 1.2:
            hx = min(hx * 1.08, 0.1)
    xs = np.array(xs) * (length / xs[-1])
    xs = np.concatenate([-xs[:0:-1], xs])
    gx, gy = np.meshgrid(xs, ys)
    g = np.column_stack([gx.ravel(), gy.ravel()])
    return g[np.hypot(g[:, 0], g[:, 1]) > r_out + 0.7 * h_out]


def mesh(a, n_theta, length):
    """Vertices and triangles of the channel [-length, length] x [-1, 1] minus the disk r < a."""
    dth = 2.0 * np.pi / n_theta
    pts = []
    r = a
    radii = []
    while r < 0.8:
        radii.append(r)
        r *= 1.0 + dth
    for i, r in enumerate(radii):
        th = (np.arange(n_theta) + 0.5 * (i % 2)) * dth
        pts.append(np.column_stack([r * np.cos(th), r * np.sin(th)]))
    pts.append(channel_points(radii[-1], radii[-1] * dth, length))
    p = np.vstack(pts)
    tri = Delaunay(p).simplices
    c = p[tri].mean(axis=1)
    tri = tri[np.hypot(c[:, 0], c[:, 1]) > a]
    return p, tri


def p2_values(lam):
    """The 6 P2 basis functions at barycentrics lam (vertices, then the midpoint opposite each)."""
    v = np.empty(6)
    for k in range(3):
        v[k] = lam[k] * (2.0 * lam[k] - 1.0)
    for k in range(3):
        i, j = [(1, 2), (2, 0), (0, 1)][k]
        v[3 + k] = 4.0 * lam[i] * lam[j]
    return v


def taylor_hood(p, tri, eta=1.0, pressure_tri=None, n_pressure=None):
    """P2-P1 Stokes saddle point [A, -B^T; -B, 0] on vertices p, triangles tri; unknowns
    (ux, uy, p). pressure_tri / n_pressure: another numbering of the P1 pressure (a pressure
    discontinuous across an interface has copies of its vertices); default the vertices.
    Returns the matrix, the P2 nodes, the 6-node connectivity, the edges and their P2 node ids,
    the triangle areas."""
    nv = len(p)
    if pressure_tri is None:
        pressure_tri, n_pressure = tri, nv
    # P2 nodes: vertices, then edge midpoints.
    e = np.sort(np.vstack([tri[:, [1, 2]], tri[:, [2, 0]], tri[:, [0, 1]]]), axis=1)
    edges, inv = np.unique(e, axis=0, return_inverse=True)
    nt = len(tri)
    mid = nv + inv.reshape(3, nt).T  # midpoint of the edge opposite vertex k
    nodes = np.vstack([p, 0.5 * (p[edges[:, 0]] + p[edges[:, 1]])])
    n2 = len(nodes)
    conn = np.hstack([tri, mid])  # 6 nodes per triangle
    # Affine map, barycentric gradients.
    x = p[tri]
    d1 = x[:, 1] - x[:, 0]
    d2 = x[:, 2] - x[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    area = 0.5 * np.abs(det)
    gl = np.empty((nt, 3, 2))  # grad lambda_k
    gl[:, 1] = np.column_stack([d2[:, 1], -d2[:, 0]]) / det[:, None]
    gl[:, 2] = np.column_stack([-d1[:, 1], d1[:, 0]]) / det[:, None]
    gl[:, 0] = -gl[:, 1] - gl[:, 2]
    # Quadrature: edge midpoints (exact for degree 2), barycentrics per point.
    qp = np.array([[0.0, 0.5, 0.5], [0.5, 0.0, 0.5], [0.5, 0.5, 0.0]])
    qw = np.full(3, 1.0 / 3.0)

    def p2_grads(lam):
        """Gradients of the 6 P2 basis functions at barycentrics lam: (nt, 6, 2)."""
        g = np.empty((nt, 6, 2))
        for k in range(3):
            g[:, k] = (4.0 * lam[k] - 1.0) * gl[:, k]
        for k in range(3):  # midpoint opposite vertex k: between vertices i, j
            i, j = [(1, 2), (2, 0), (0, 1)][k]
            g[:, 3 + k] = 4.0 * (lam[i] * gl[:, j] + lam[j] * gl[:, i])
        return g

    kxx = np.zeros((nt, 6, 6))
    kxy = np.zeros((nt, 6, 6))
    kyy = np.zeros((nt, 6, 6))
    bx = np.zeros((nt, 3, 6))
    by = np.zeros((nt, 3, 6))
    for lam, w in zip(qp, qw):
        g = p2_grads(lam)
        wa = (w * area)[:, None, None]
        gx, gy = g[:, :, 0], g[:, :, 1]
        # 2 D(u):D(v) = 2 ux_x vx_x + 2 uy_y vy_y + (ux_y + uy_x)(vx_y + vy_x)
        kxx += wa * (2.0 * gx[:, :, None] * gx[:, None, :] + gy[:, :, None] * gy[:, None, :])
        kyy += wa * (2.0 * gy[:, :, None] * gy[:, None, :] + gx[:, :, None] * gx[:, None, :])
        kxy += wa * (gy[:, :, None] * gx[:, None, :])  # row v_x, column u_y
        psi = np.asarray(lam)  # P1 pressure basis = barycentrics
        bx += wa * (psi[None, :, None] * gx[:, None, :])
        by += wa * (psi[None, :, None] * gy[:, None, :])
    kxx *= eta
    kxy *= eta
    kyy *= eta
    rows6 = np.repeat(conn, 6, axis=1).ravel()
    cols6 = np.tile(conn, (1, 6)).ravel()

    def assemble(block, rr, cc, shape):
        return sp.coo_matrix((block.ravel(), (rr, cc)), shape=shape).tocsr()

    a_xx = assemble(kxx, rows6, cols6, (n2, n2))
    a_yy = assemble(kyy, rows6, cols6, (n2, n2))
    a_xy = assemble(kxy, rows6, cols6, (n2, n2))  # x rows, y columns
    rows3 = np.repeat(pressure_tri, 6, axis=1).ravel()
    cols3 = np.tile(conn, (1, 3)).ravel()
    b_x = assemble(bx, rows3, cols3, (n_pressure, n2))  # int psi d/dx(phi)
    b_y = assemble(by, rows3, cols3, (n_pressure, n2))
    # Saddle point [A, -B^T; -B, 0] (div u = 0), unknowns (ux, uy, p).
    visc = sp.bmat([[a_xx, a_xy], [a_xy.T, a_yy]], format="csr")
    b = sp.hstack([b_x, b_y], format="csr")
    big = sp.bmat([[visc, -b.T], [-b, None]], format="csr")
    return big, nodes, conn, edges, area


def solve(a, n_theta, length=6.0, eta=1.0, u_far=1.0):
    p, tri = mesh(a, n_theta, length)
    nv = len(p)
    big, nodes, conn, edges, area = taylor_hood(p, tri, eta)
    n2 = len(nodes)
    # Dirichlet data: walls and ends at (-U, 0), the cylinder at rest.
    rr = np.hypot(nodes[:, 0], nodes[:, 1])
    on_cyl = rr < a * (1.0 + 1e-9) + 1e-12
    on_cyl |= np.isclose(rr, a * np.cos(np.pi / n_theta), rtol=1e-9)  # polygon midpoints
    on_out = (np.abs(np.abs(nodes[:, 1]) - 1.0) < 1e-12) | (np.abs(np.abs(nodes[:, 0]) - length) < 1e-12)
    fixed = np.concatenate([on_cyl | on_out, on_cyl | on_out])
    values = np.zeros(2 * n2)
    values[:n2][on_out] = -u_far
    n_all = 2 * n2 + nv
    fix = np.concatenate([fixed, np.zeros(nv, bool)])
    fix[2 * n2] = True  # the pressure's level: p = 0 at one vertex
    val = np.concatenate([values, np.zeros(nv)])
    free = ~fix
    rhs = -big[free][:, fix] @ val[fix]
    sol = val.copy()
    sol[free] = spla.spsolve(big[free][:, free].tocsc(), rhs)
    res = big @ sol  # reactions at the fixed rows
    fx = -res[:n2][on_cyl].sum()
    return fx, len(p), on_cyl.sum()


def couette_free_rotation(a, n_theta, length=6.0):
    """Rotation rate of a torque-free cylinder at mid-gap of plane Couette flow u = y (shear
    rate 1, walls at y = +-1 moving at +-1; in the frame of the cylinder, which moves with the
    mid-gap fluid by symmetry), in units of the unbounded -gamma / 2: omega = -T_0 / T_1, T_0
    the torque on the cylinder held at rest in the shear, T_1 that on the cylinder turning at
    omega = 1 between walls at rest (torques from the reactions of its velocity rows, x f_y -
    y f_x: exact for the weak form, a rigid rotation is in P2)."""
    p, tri = mesh(a, n_theta, length)
    nv = len(p)
    big, nodes, conn, edges, area = taylor_hood(p, tri, 1.0)
    n2 = len(nodes)
    rr = np.hypot(nodes[:, 0], nodes[:, 1])
    on_cyl = rr < a * (1.0 + 1e-9) + 1e-12
    on_cyl |= np.isclose(rr, a * np.cos(np.pi / n_theta), rtol=1e-9)
    on_out = (np.abs(np.abs(nodes[:, 1]) - 1.0) < 1e-12) | (np.abs(np.abs(nodes[:, 0]) - length) < 1e-12)
    fix = np.concatenate([on_cyl | on_out, on_cyl | on_out, np.zeros(nv, bool)])
    fix[2 * n2] = True
    free = ~fix
    lu = spla.splu(big[free][:, free].tocsc())
    torques = []
    for case in (0, 1):
        val = np.zeros(2 * n2 + nv)
        if case == 0:  # the shear u = y on the walls and ends, the cylinder at rest
            val[:n2][on_out] = nodes[on_out, 1]
        else:  # the cylinder turning at omega = 1, the walls and ends at rest
            val[:n2][on_cyl] = -nodes[on_cyl, 1]
            val[n2:2 * n2][on_cyl] = nodes[on_cyl, 0]
        sol = val.copy()
        sol[free] = lu.solve(-big[free][:, fix] @ val[fix])
        res = big @ sol
        fx, fy = res[:n2][on_cyl], res[n2:2 * n2][on_cyl]
        torques.append(-(nodes[on_cyl, 0] * fy - nodes[on_cyl, 1] * fx).sum())
    return -torques[0] / torques[1] / -0.5


def faxen(k):
    return 4.0 * np.pi / (np.log(1.0 / k) - 0.9157 + 1.7244 * k**2 - 1.7302 * k**4 +
                          2.4056 * k**6 - 4.5913 * k**8)


def main():
    if sys.argv[1:2] == ["--couette"]:
        for a in [float(s) for s in sys.argv[2:]] or [0.2]:
            for n in (96, 192):
                print(f"a = {a}: torque-free rotation in Couette flow, N = {n}: omega / (-gamma/2)"
                      f" = {couette_free_rotation(a, n):.6f}")
        return
    radii = [float(s) for s in sys.argv[1:]] or [0.2, 0.1]
    for a in radii:
        print(f"a = {a} (k = d / W = {a}), Faxen F / (eta U) = {faxen(a):.6f}")
        for n in (96, 192, 384):
            f, nvert, ncyl = solve(a, n)
            print(f"  N = {n:4d}: vertices {nvert:7d}, surface nodes {ncyl:4d}, "
                  f"F / (eta U) = {-f:.6f}, against Faxen {(-f / faxen(a) - 1) * 100:+.3f} %")


if __name__ == "__main__":
    main()
