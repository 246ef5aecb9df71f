"""The ci/bench-biot problem in dolfinx 0.5 (Debian python3-dolfinx, same PETSc 3.18): a 3D Biot
consolidation box read from the same .msh (tet10 nodes and cells as gmsh wrote them), Taylor-Hood
P2/P1, backward Euler, the same material, boundary conditions and PETSc options as porofrac's
preset `fieldsplit` (with the rigid-body near-null space composed on the u index set), and the
same preconditioning matrix: the Jacobian plus the lumped fixed-stress term b^2/(K_dr dt) on the
p diagonal.

Usage: mpirun -n N /usr/bin/python3 ci/bench_biot_dolfinx.py box.msh DT STEPS TIMINGS_OUT
Writes one line to TIMINGS_OUT (rank 0): dofs its_first its_last asm_s/step pcsetup_s/step
solve_s/step.

The .msh is read with meshio on rank 0 (dolfinx.io.gmshio needs the gmsh Python module, which
Debian does not package for this Python) and handed to dolfinx.mesh.create_mesh with gmshio's
node permutation, which is what gmshio.read_from_msh does.
"""

import sys
import time

import numpy as np
import petsc4py

petsc4py.init(sys.argv)  # single-dash arguments after the four positional ones go to PETSc

import ufl  # noqa: E402
from mpi4py import MPI  # noqa: E402
from petsc4py import PETSc  # noqa: E402

import dolfinx  # noqa: E402
import dolfinx.fem.petsc as fpetsc  # noqa: E402
from dolfinx.io import gmshio  # noqa: E402

# Options of porofrac's preset `fieldsplit` (app/src/solver.rs).
OPTIONS = {
    "ksp_type": "fgmres",
    "ksp_rtol": 1e-14,
    "ksp_max_it": 500,
    "ksp_diagonal_scale": None,
    "ksp_diagonal_scale_fix": None,
    "pc_type": "fieldsplit",
    "pc_fieldsplit_type": "schur",
    "pc_fieldsplit_schur_fact_type": "upper",
    "pc_fieldsplit_schur_precondition": "a11",
    "fieldsplit_u_ksp_type": "cg",
    "fieldsplit_u_ksp_rtol": 1e-1,
    "fieldsplit_u_pc_type": "gamg",
    "fieldsplit_p_ksp_type": "preonly",
    "fieldsplit_p_pc_type": "gamg",
    "fieldsplit_p_pc_use_amat": "false",
}


def read_mesh(path, comm):
    cell_type = ufl.Mesh(ufl.VectorElement("Lagrange", ufl.tetrahedron, 2))
    if comm.rank == 0:
        import meshio

        m = meshio.read(path)
        x = np.ascontiguousarray(m.points[:, :3])
        # meshio stores tetra10 in VTK order (gmsh's last two edge nodes swapped): back to gmsh's.
        cells = m.cells_dict["tetra10"].astype(np.int64)[:, [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]]
        cells = cells[:, gmshio.cell_perm_array(dolfinx.cpp.mesh.CellType.tetrahedron, 10)]
    else:
        x = np.zeros((0, 3))
        cells = np.zeros((0, 10), dtype=np.int64)
    return dolfinx.mesh.create_mesh(comm, cells, x, cell_type)


def owned_global(W, sub):
    """Owned global rows of sub-space `sub` of W, sorted, and the W-local dofs behind them."""
    V, dofs = W.sub(sub).collapse()
    dofs = np.asarray(dofs)
    im = W.dofmap.index_map
    n_owned = im.size_local * W.dofmap.index_map_bs
    mask = dofs < n_owned
    local = dofs[mask]
    order = np.argsort(local)
    offset = im.local_range[0] * W.dofmap.index_map_bs
    return V, np.nonzero(mask)[0][order], local[order] + offset


def rigid_body_null_space(V, collapsed_idx, nrows):
    """The 6 rigid-body modes on the u rows (in IS order), orthonormalised."""
    xyz = V.tabulate_dof_coordinates()
    node, comp = collapsed_idx // 3, collapsed_idx % 3
    x = xyz[node]
    modes = np.zeros((6, nrows))
    for c in range(3):
        modes[c][comp == c] = 1.0
    # Rotations: (-y, x, 0), (0, -z, y), (z, 0, -x).
    for k, (a, b) in enumerate([(0, 1), (1, 2), (2, 0)]):
        m = modes[3 + k]
        m[comp == a] = -x[comp == a, b]
        m[comp == b] = x[comp == b, a]
    vecs = []
    for m in modes:
        v = PETSc.Vec().createMPI((nrows, PETSc.DECIDE), comm=MPI.COMM_WORLD)
        v.setArray(m)
        for w in vecs:
            v.axpy(-v.dot(w), w)
        v.normalize()
        vecs.append(v)
    return PETSc.NullSpace().create(vectors=vecs, comm=MPI.COMM_WORLD)


def main():
    path, dt, steps, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    comm = MPI.COMM_WORLD
    mesh = read_mesh(path, comm)
    P2 = ufl.VectorElement("Lagrange", mesh.ufl_cell(), 2)
    P1 = ufl.FiniteElement("Lagrange", mesh.ufl_cell(), 1)
    W = dolfinx.fem.FunctionSpace(mesh, ufl.MixedElement([P2, P1]))

    E, nu, b, kw, n, kmu = 1e7, 0.25, 1.0, 2.2e9, 0.3, 1e-9
    G, lam = E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))
    inv_m = n / kw
    (u, p), (v, q) = ufl.TrialFunctions(W), ufl.TestFunctions(W)
    w_n = dolfinx.fem.Function(W)
    u_n, p_n = ufl.split(w_n)

    def eps(w):
        return ufl.sym(ufl.grad(w))

    def sigma(w):
        return 2 * G * eps(w) + lam * ufl.tr(eps(w)) * ufl.Identity(3)

    fdim = 2
    top = dolfinx.mesh.locate_entities_boundary(mesh, fdim, lambda x: np.isclose(x[2], 1.0))
    tags = dolfinx.mesh.meshtags(mesh, fdim, top, np.full(len(top), 1, dtype=np.int32))
    ds = ufl.Measure("ds", domain=mesh, subdomain_data=tags)
    traction = dolfinx.fem.Constant(mesh, PETSc.ScalarType((0.0, 0.0, -1e4)))
    idt = 1.0 / dt
    a = (
        ufl.inner(sigma(u), eps(v)) * ufl.dx
        - b * p * ufl.div(v) * ufl.dx
        + (inv_m * idt * p * q + b * idt * ufl.div(u) * q) * ufl.dx
        + kmu * ufl.inner(ufl.grad(p), ufl.grad(q)) * ufl.dx
    )
    # Lumped fixed-stress diagonal (row sums of the weighted p mass matrix), K_dr = lam + 2 G / 3.
    k_dr = lam + 2 * G / 3
    d_form = dolfinx.fem.form(b * b / (k_dr * dt) * q * ufl.dx)
    L = ufl.inner(traction, v) * ds(1) + (inv_m * idt * p_n + b * idt * ufl.div(u_n)) * q * ufl.dx
    a_form, L_form = dolfinx.fem.form(a), dolfinx.fem.form(L)

    bcs = []
    for comp, axis, where in [(0, 0, 0.0), (0, 0, 1.0), (1, 1, 0.0), (1, 1, 1.0), (2, 2, 0.0)]:
        Vc, _ = W.sub(0).sub(comp).collapse()
        facets = dolfinx.mesh.locate_entities_boundary(
            mesh, fdim, lambda x, a=axis, w=where: np.isclose(x[a], w)
        )
        dofs = dolfinx.fem.locate_dofs_topological((W.sub(0).sub(comp), Vc), fdim, facets)
        zero = dolfinx.fem.Function(Vc)
        bcs.append(dolfinx.fem.dirichletbc(zero, dofs, W.sub(0).sub(comp)))
    Q, _ = W.sub(1).collapse()
    dofs = dolfinx.fem.locate_dofs_topological((W.sub(1), Q), fdim, top)
    bcs.append(dolfinx.fem.dirichletbc(dolfinx.fem.Function(Q), dofs, W.sub(1)))

    Vu, u_idx, u_rows = owned_global(W, 0)
    _, _, p_rows = owned_global(W, 1)
    is_u = PETSc.IS().createGeneral(u_rows.astype(PETSc.IntType), comm=comm)
    is_p = PETSc.IS().createGeneral(p_rows.astype(PETSc.IntType), comm=comm)
    ns = rigid_body_null_space(Vu, u_idx, len(u_rows))
    is_u.compose("nearnullspace", ns)

    opts = PETSc.Options()
    for k, val in OPTIONS.items():
        if not opts.hasName(k):
            opts[k] = "" if val is None else val

    # PC setup happens inside KSPSolve (after the diagonal scaling): time it by PETSc's events,
    # as ci/bench-biot does from porofrac's -log_view.
    PETSc.Log.begin()
    ev_pc, ev_ksp = PETSc.Log.Event("PCSetUp"), PETSc.Log.Event("KSPSolve")
    w = dolfinx.fem.Function(W)
    ndofs = W.dofmap.index_map.size_global * W.dofmap.index_map_bs
    t_asm = t_pc = t_solve = 0.0
    its = []
    for _ in range(steps):
        comm.Barrier()
        t0 = time.perf_counter()
        A = fpetsc.assemble_matrix(a_form, bcs=bcs)
        A.assemble()
        P = A.duplicate(copy=True)
        d = fpetsc.assemble_vector(d_form)
        d.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fpetsc.set_bc(d, bcs)  # constrained rows keep their unit diagonal (the values are 0)
        P.setDiagonal(d, addv=PETSc.InsertMode.ADD)
        rhs = fpetsc.assemble_vector(L_form)
        fpetsc.apply_lifting(rhs, [a_form], bcs=[bcs])
        rhs.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fpetsc.set_bc(rhs, bcs)
        comm.Barrier()
        t1 = time.perf_counter()
        ksp = PETSc.KSP().create(comm)
        ksp.setOperators(A, P)
        ksp.setFromOptions()
        ksp.getPC().setFieldSplitIS(("u", is_u), ("p", is_p))
        ksp.setUp()
        comm.Barrier()
        t2 = time.perf_counter()
        ksp.solve(rhs, w.vector)
        w.x.scatter_forward()
        comm.Barrier()
        t3 = time.perf_counter()
        if ksp.getConvergedReason() < 0:
            raise RuntimeError(f"dolfinx KSP diverged: {ksp.getConvergedReason()}")
        its.append(ksp.getIterationNumber())
        w_n.x.array[:] = w.x.array
        t_asm += t1 - t0
        t_pc += t2 - t1
        t_solve += t3 - t2
        ksp.destroy()
        A.destroy()
        P.destroy()
        d.destroy()
        rhs.destroy()
    t_pc = comm.allreduce(ev_pc.getPerfInfo()["time"], op=MPI.MAX)
    t_solve = comm.allreduce(ev_ksp.getPerfInfo()["time"], op=MPI.MAX) - t_pc
    if comm.rank == 0:
        line = f"{ndofs} {its[0]} {its[-1]} {t_asm / steps:.3f} {t_pc / steps:.3f} {t_solve / steps:.3f}"
        with open(out, "w") as f:
            f.write(line + "\n")
        print("dolfinx:", line, "its", its)


if __name__ == "__main__":
    main()
