#!/usr/bin/python3
"""Continuum model of the traction coupling's steady state (issue 12; docs/validation.md,
"Stokes settling against Faxen's drag"): where its -2 % against Faxen comes from.

At a steady creeping state the step of the traction coupling (coupler/Scene.hpp) is a fixed
point: the viscous sub-step solves Stokes with the body's excess weight as a uniform traction
on its boundary and fluid inside it, (rho / dt)(u' - u*) - eta Lap u' + grad p = f_uniform,
and the rigidity step resets the fluid in the body to its rigid part u* = P_B u' (the L2
projection onto rigid motions over the body, which keeps momentum). At the fixed point the
reset is an interior penalisation of the non-rigid motion,

    - eta Lap u' + grad p + (rho / dt) chi_B (u' - P_B u') = f_uniform,   div u' = 0,

and the body's speed is U = P_B u'. This script solves that problem with Taylor-Hood P2-P1
elements (scripts/channel_cylinder_reference.py) on a mesh of the channel that includes the
disk and has its circle as edges, the pressure discontinuous across the circle, the rank-3
part of the penalisation by the Woodbury formula, the channel closed and at rest (the lab
frame). nu dt / a^2 sets the penalisation; nu dt / a^2 -> infinity is a uniform traction on a
disk of fluid, nu dt / a^2 -> 0 the rigid body (Faxen). It also finds the boundary traction
with the same net force whose viscous solution is rigid in the disk (the uniform one plus
Fourier modes cos(m theta), sin(m theta) e_x, e_y, m <= 3, without net force, torque or mean
normal part; Newton on the modes' non-rigid boundary velocity), for which the penalisation
does nothing and U is Faxen's: the uniform-traction assumption is the whole error.

usage: scripts/traction_coupling_model.py [N [a]]   (N points on the circle, default 96; the
       radius a = k, default 0.2; ~3 min)
"""
import importlib.util
import os
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import Delaunay

_spec = importlib.util.spec_from_file_location(
    "channel_cylinder_reference",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "channel_cylinder_reference.py"))
ref = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ref)


def mesh(a, n_theta, length):
    """The channel [-length, length] x [-1, 1] with the disk r < a meshed too, the circle r = a
    made of edges: rings graded about square outside and inside, a small grid at the centre."""
    dth = 2.0 * np.pi / n_theta
    outer, r = [], a
    while r < 0.8:
        outer.append(r)
        r *= 1.0 + dth
    inner, r = [], a / (1.0 + dth)
    while r > 0.15 * a:
        inner.append(r)
        r /= 1.0 + dth
    radii = inner[::-1] + outer
    pts = [np.column_stack([r * np.cos((np.arange(n_theta) + 0.5 * (i % 2)) * dth),
                            r * np.sin((np.arange(n_theta) + 0.5 * (i % 2)) * dth)])
           for i, r in enumerate(radii)]
    hc = inner[-1] * dth
    g = np.linspace(-inner[-1], inner[-1], 2 * int(np.ceil(inner[-1] / hc)) + 1)
    cx, cy = np.meshgrid(g, g)
    c = np.column_stack([cx.ravel(), cy.ravel()])
    pts.append(c[np.hypot(c[:, 0], c[:, 1]) < inner[-1] - 0.7 * hc])
    pts.append(ref.channel_points(outer[-1], outer[-1] * dth, length))
    p = np.vstack(pts)
    return p, Delaunay(p).simplices


class Model:
    def __init__(self, a, n_theta, length=6.0):
        self.a = a
        p, tri = mesh(a, n_theta, length)
        nv = len(p)
        on_circle = np.isclose(np.hypot(p[:, 0], p[:, 1]), a, rtol=1e-9)
        centroid = p[tri].mean(axis=1)
        self.inside = np.hypot(centroid[:, 0], centroid[:, 1]) < a
        # The pressure jumps across the circle: the disk's triangles use copies of its vertices.
        copy = -np.ones(nv, int)
        ids = np.where(on_circle)[0]
        copy[ids] = nv + np.arange(len(ids))
        ptri = tri.copy()
        for k in range(3):
            sel = self.inside & on_circle[tri[:, k]]
            ptri[sel, k] = copy[tri[sel, k]]
        self.big, nodes, conn, edges, area = ref.taylor_hood(p, tri, 1.0, ptri, nv + len(ids))
        n2 = len(nodes)
        self.n2, self.n = n2, self.big.shape[0]
        walls = (np.abs(np.abs(nodes[:, 1]) - 1.0) < 1e-12) | (np.abs(np.abs(nodes[:, 0]) - length) < 1e-12)
        fix = np.concatenate([walls, walls, np.zeros(self.n - 2 * n2, bool)])
        fix[2 * n2] = True  # the pressure's level
        self.free = ~fix
        # The disk's P2 mass matrix (degree-4 rule) and its rigid modes.
        qp = np.array([[0.816847572980459, 0.091576213509771, 0.091576213509771],
                       [0.091576213509771, 0.816847572980459, 0.091576213509771],
                       [0.091576213509771, 0.091576213509771, 0.816847572980459],
                       [0.108103018168070, 0.445948490915965, 0.445948490915965],
                       [0.445948490915965, 0.108103018168070, 0.445948490915965],
                       [0.445948490915965, 0.445948490915965, 0.108103018168070]])
        qw = np.array([0.109951743655322] * 3 + [0.223381589678011] * 3)
        m = np.zeros((len(tri), 6, 6))
        for lam, w in zip(qp, qw):
            v = ref.p2_values(lam)
            m += (w * area)[:, None, None] * v[None, :, None] * v[None, None, :]
        m[~self.inside] = 0.0
        mb = sp.coo_matrix((m.ravel(), (np.repeat(conn, 6, axis=1).ravel(),
                                         np.tile(conn, (1, 6)).ravel())), shape=(n2, n2)).tocsr()
        self.mb2 = sp.block_diag([mb, mb]).tocsr()
        r = np.zeros((2 * n2, 3))
        r[:n2, 0] = 1.0
        r[n2:, 1] = 1.0
        r[:n2, 2] = -nodes[:, 1]
        r[n2:, 2] = nodes[:, 0]
        self.mr = self.mb2 @ r
        self.gram = r.T @ self.mr
        # The circle's vertices in angular order and the P2 node of each of its edges.
        c = np.where(on_circle)[0]
        th = np.arctan2(p[c, 1], p[c, 0])
        order = np.argsort(th)
        self.circle, self.theta = c[order], th[order]
        edge_id = {tuple(e): i for i, e in enumerate(map(tuple, edges))}
        nc = len(self.circle)
        self.segments = []
        for i in range(nc):
            i0, i1 = self.circle[i], self.circle[(i + 1) % nc]
            self.segments.append((i, (i + 1) % nc, nv + edge_id[tuple(sorted((i0, i1)))],
                                  np.linalg.norm(p[i0] - p[i1])))
        self.lu = None

    def set_penalty(self, nu_dt_over_a2):
        """(rho / dt) chi_B (I - P_B) with eta = 1: rho / dt = 1 / (nu dt)."""
        n2 = self.n2
        self.pen = 1.0 / (nu_dt_over_a2 * self.a**2) if np.isfinite(nu_dt_over_a2) else 0.0
        k = sp.bmat([[self.big[:2 * n2, :2 * n2] + self.pen * self.mb2, self.big[:2 * n2, 2 * n2:]],
                     [self.big[2 * n2:, :2 * n2], None]], format="csc")
        self.lu = spla.splu(k[self.free][:, self.free].tocsc())
        if self.pen > 0.0:  # Woodbury for - pen M R G^-1 R^T M
            self.uw = np.zeros((self.n, 3))
            self.uw[:2 * n2] = self.mr
            self.y = np.column_stack([self._solve0(self.uw[:, j]) for j in range(3)])
            self.woodbury = np.linalg.inv(self.gram / self.pen - self.uw.T @ self.y)

    def _solve0(self, b):
        x = np.zeros(self.n)
        x[self.free] = self.lu.solve(b[self.free])
        return x

    def solve(self, tx, ty):
        """Velocity and pressure for the traction (tx, ty) at the circle's vertices (linear
        along its edges)."""
        b = np.zeros(self.n)
        for i, j, m, length in self.segments:
            for off, t in ((0, tx), (self.n2, ty)):
                b[off + self.circle[i]] += length * t[i] / 6.0  # int of P2 x linear
                b[off + self.circle[j]] += length * t[j] / 6.0
                b[off + m] += length * (t[i] + t[j]) / 3.0
        x = self._solve0(b)
        if self.pen > 0.0:
            x += self.y @ (self.woodbury @ (self.uw.T @ x))
        return x

    def body_motion(self, x):
        return np.linalg.solve(self.gram, self.mr.T @ x[:2 * self.n2])

    def boundary_velocity(self, x):
        return np.concatenate([x[:self.n2][self.circle], x[self.n2:2 * self.n2][self.circle]])


def shape_modes(theta, modes):
    """Boundary traction modes without net force, torque or mean normal part, orthonormal."""
    c, s = np.cos(theta), np.sin(theta)
    z = np.zeros_like(theta)
    q = np.column_stack([np.r_[c * 0 + 1, z], np.r_[z, c * 0 + 1], np.r_[-s, c], np.r_[c, s]])
    cols = []
    for m in range(1, modes + 1):
        for f in (np.cos(m * theta), np.sin(m * theta)):
            cols += [np.r_[f, z], np.r_[z, f]]
    phi = np.column_stack(cols)
    phi -= q @ np.linalg.lstsq(q, phi, rcond=None)[0]
    u, sv, _ = np.linalg.svd(phi, full_matrices=False)
    return u[:, sv > 1e-8 * sv[0]]


def main():
    n_theta = int(sys.argv[1]) if len(sys.argv) > 1 else 96
    a = float(sys.argv[2]) if len(sys.argv) > 2 else 0.2
    model = Model(a, n_theta)
    nc = len(model.circle)
    u_faxen = 1.0 / ref.faxen(a)  # unit net force, eta = 1
    tx, ty = np.full(nc, 1.0 / (2.0 * np.pi * a)), np.zeros(nc)
    print(f"a = {a} (k = {a}), N = {n_theta}; Faxen U = {u_faxen:.6f} (unit force, eta = 1)")
    print("| nu dt / a^2 | U, uniform traction | against Faxen |")
    print("|---|---|---|")
    for nu_dt in (0.01, 0.1, 1.0, 2.5, 10.0, np.inf):
        model.set_penalty(nu_dt)
        u = model.body_motion(model.solve(tx, ty))[0]
        print(f"| {nu_dt:g} | {u:.6f} | {(u / u_faxen - 1.0) * 100:+.3f} % |")
    # The rigid body's boundary traction, by Newton on the shape modes (no penalisation).
    model.set_penalty(np.inf)
    phi = shape_modes(model.theta, 3)
    x0 = model.solve(tx, ty)
    d0 = phi.T @ model.boundary_velocity(x0)
    jac = np.column_stack([phi.T @ model.boundary_velocity(model.solve(phi[:nc, j], phi[nc:, j]))
                           for j in range(phi.shape[1])])
    t = np.concatenate([tx, ty]) + phi @ np.linalg.solve(jac, -d0)
    for nu_dt in (np.inf, 2.5):
        model.set_penalty(nu_dt)
        x = model.solve(t[:nc], t[nc:])
        u = model.body_motion(x)[0]
        v = model.boundary_velocity(x)
        print(f"shaped traction ({phi.shape[1]} modes), nu dt / a^2 = {nu_dt:g}: U = {u:.6f} "
              f"({(u / u_faxen - 1.0) * 100:+.3f} %), boundary velocity spread "
              f"{np.ptp(v[:nc]) / u_faxen:.1e} of U")


if __name__ == "__main__":
    main()
