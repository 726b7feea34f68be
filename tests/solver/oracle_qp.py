#!/usr/bin/python3
"""Independent oracle for mpcue QP dumps (docs/solver.md, "QP dump format").

For every dump file given on the command line (or every *.qp in a directory) this script
  1. parses the dump (its own parser, no code shared with the C++ reader),
  2. condenses the LQ problem into a dense QP in the inputs U = [u_0; ...; u_{N-1}]
     (x_k = A^k x0 + sum_j A^(k-1-j) (B u_j + c), states eliminated by plain matrix algebra),
  3. solves all of them in ONE GNU Octave process with its exact active-set `qp`,
  4. writes <dump>.oracle: status, objective (evaluated from the stage-wise formula), x_k, u_k.

Exit code 0 if Octave ran (individual problems may still report a non-zero Octave status),
2 if numpy/scipy/octave are unavailable (the C++ test then skips).
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import scipy.io as sio
except ImportError as exc:  # pragma: no cover
    print(f"oracle unavailable: {exc}", file=sys.stderr)
    sys.exit(2)


def parse_dump(path):
    toks = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0]
            toks.extend(line.split())
    pos = 0

    def nxt():
        nonlocal pos
        t = toks[pos]
        pos += 1
        return t

    def expect(key):
        t = nxt()
        if t != key:
            raise ValueError(f"{path}: expected {key}, found {t}")

    def number():
        return float(nxt())

    def row(key, n):
        expect(key)
        return np.array([number() for _ in range(n)])

    def matrix(key, r, c):
        expect(key)
        rr, cc = int(nxt()), int(nxt())
        assert (rr, cc) == (r, c), f"{key}: {rr}x{cc} != {r}x{c}"
        return np.array([number() for _ in range(r * c)]).reshape(r, c)

    expect("mpcue_qp")
    version = int(nxt())
    assert version in (1, 2), f"unsupported version {version}"
    d = {}
    for key in ("nx", "nu", "N", "nbx", "ng"):
        expect(key)
        d[key] = int(nxt())
    nx, nu, N, nbx, ng = d["nx"], d["nu"], d["N"], d["nbx"], d["ng"]
    d["A"] = matrix("A", nx, nx)
    d["B"] = matrix("B", nx, nu)
    d["c"] = row("c", nx)
    d["Q"] = matrix("Q", nx, nx)
    d["S"] = matrix("S", nx, nu)
    d["R"] = matrix("R", nu, nu)
    d["P"] = matrix("P", nx, nx)
    expect("idxbx")
    d["idxbx"] = [int(nxt()) for _ in range(nbx)]
    d["Cg"] = matrix("Cg", ng, nx)
    d["Dg"] = matrix("Dg", ng, nu)
    d["x0"] = row("x0", nx)
    st = {k: [] for k in ("q", "r", "lbu", "ubu", "lbx", "ubx", "lg", "ug")}
    sizes = {"q": nx, "r": nu, "lbu": nu, "ubu": nu, "lbx": nbx, "ubx": nbx, "lg": ng, "ug": ng}
    # Stage-wise dynamics and cost: version 2 carries them in every stage, version 1 shares them.
    for key in ("Ak", "Bk", "Qk", "Sk", "Rk"):
        st[key] = []
    for k in range(N):
        expect("stage")
        assert int(nxt()) == k
        for key in ("q", "r", "lbu", "ubu", "lbx", "ubx", "lg", "ug"):
            st[key].append(row(key, sizes[key]))
        for key, r, c in (("A", nx, nx), ("B", nx, nu), ("Q", nx, nx), ("S", nx, nu),
                          ("R", nu, nu)):
            st[key + "k"].append(matrix(key, r, c) if version == 2 else d[key])
    expect("terminal")
    d["p"] = row("p", nx)
    st["lbx"].append(row("lbx", nbx))
    st["ubx"].append(row("ubx", nbx))
    d.update(st)
    return d


def condense(d):
    nx, nu, N = d["nx"], d["nu"], d["N"]
    c, x0 = d["c"], d["x0"]
    n = N * nu
    # X_k = Gx[k] U + hx[k], k = 0..N
    Gx = [np.zeros((nx, n)) for _ in range(N + 1)]
    hx = [np.zeros(nx) for _ in range(N + 1)]
    hx[0] = x0.copy()
    for k in range(N):
        A, B = d["Ak"][k], d["Bk"][k]
        Gx[k + 1] = A @ Gx[k]
        Gx[k + 1][:, k * nu:(k + 1) * nu] += B
        hx[k + 1] = A @ hx[k] + c
    H = np.zeros((n, n))
    f = np.zeros(n)
    for k in range(N + 1):
        Qk = d["P"] if k == N else d["Qk"][k]
        qk = d["p"] if k == N else d["q"][k]
        G, hk = Gx[k], hx[k]
        H += G.T @ Qk @ G
        f += G.T @ (Qk @ hk + qk)
        if k < N:
            E = np.zeros((nu, n))
            E[:, k * nu:(k + 1) * nu] = np.eye(nu)
            SE = d["Sk"][k] @ E  # x_k' S u_k
            H += G.T @ SE + SE.T @ G
            f += SE.T @ hk
            H += E.T @ d["Rk"][k] @ E
            f += E.T @ d["r"][k]
    H = 0.5 * (H + H.T)
    rows, lo, hi = [], [], []
    for k in range(N):
        for i in range(nu):
            e = np.zeros(n)
            e[k * nu + i] = 1.0
            rows.append(e)
            lo.append(d["lbu"][k][i])
            hi.append(d["ubu"][k][i])
        for i in range(d["ng"]):
            e = d["Cg"][i] @ Gx[k]
            e[k * nu:(k + 1) * nu] += d["Dg"][i]
            const = d["Cg"][i] @ hx[k]
            rows.append(e)
            lo.append(d["lg"][k][i] - const)
            hi.append(d["ug"][k][i] - const)
    for k in range(1, N + 1):
        for j, idx in enumerate(d["idxbx"]):
            rows.append(Gx[k][idx].copy())
            lo.append(d["lbx"][k][j] - hx[k][idx])
            hi.append(d["ubx"][k][j] - hx[k][idx])
    keep = [i for i in range(len(rows)) if math.isfinite(lo[i]) or math.isfinite(hi[i])]
    Ain = np.array([rows[i] for i in keep]).reshape(len(keep), n)
    lo = np.array([lo[i] for i in keep])
    hi = np.array([hi[i] for i in keep])
    return H, f, Ain, lo, hi, Gx, hx


def objective(d, xs, us):
    N = d["N"]
    J = 0.0
    for k in range(N):
        x, u = xs[k], us[k]
        J += 0.5 * x @ d["Qk"][k] @ x + x @ d["Sk"][k] @ u + 0.5 * u @ d["Rk"][k] @ u
        J += d["q"][k] @ x + d["r"][k] @ u
    J += 0.5 * xs[N] @ d["P"] @ xs[N] + d["p"] @ xs[N]
    return J


OCTAVE_SCRIPT = r"""
files = strsplit(fileread('%s'), "\n");
opts = optimset('MaxIter', 100000);
for i = 1:numel(files)
  f = strtrim(files{i});
  if isempty(f), continue; end
  s = load(f);
  n = numel(s.f);
  if isempty(s.Ain)
    [U, obj, info] = qp(zeros(n,1), s.H, s.f(:), [], [], [], [], [], [], [], opts);
  else
    [U, obj, info] = qp(zeros(n,1), s.H, s.f(:), [], [], [], [], s.lo(:), s.Ain, s.hi(:), opts);
  end
  status = info.info; iters = info.solveiter;
  save('-v6', [f '.out'], 'U', 'obj', 'status', 'iters');
end
"""


def main(argv):
    octave = shutil.which("octave") or shutil.which("octave-cli")
    if octave is None:
        print("oracle unavailable: octave not found", file=sys.stderr)
        return 2
    paths = []
    for a in argv:
        if os.path.isdir(a):
            paths += sorted(os.path.join(a, p) for p in os.listdir(a) if p.endswith(".qp"))
        else:
            paths.append(a)
    if not paths:
        print("no dumps given", file=sys.stderr)
        return 1
    work = tempfile.mkdtemp(prefix="mpcue_oracle_")
    problems = []
    for i, p in enumerate(paths):
        d = parse_dump(p)
        H, f, Ain, lo, hi, Gx, hx = condense(d)
        mat = os.path.join(work, f"p{i}.mat")
        sio.savemat(mat, {"H": H, "f": f.reshape(-1, 1), "Ain": Ain,
                          "lo": lo.reshape(-1, 1), "hi": hi.reshape(-1, 1)})
        problems.append((p, d, Gx, hx, mat))
    listing = os.path.join(work, "list.txt")
    with open(listing, "w") as fh:
        fh.write("\n".join(m for *_, m in problems) + "\n")
    script = os.path.join(work, "run.m")
    with open(script, "w") as fh:
        fh.write(OCTAVE_SCRIPT % listing)
    res = subprocess.run([octave, "--no-gui", "--quiet", "--no-window-system", script],
                         capture_output=True, text=True, timeout=3000)
    if res.returncode != 0:
        print(res.stdout, res.stderr, file=sys.stderr)
        return 1
    for p, d, Gx, hx, mat in problems:
        out = sio.loadmat(mat + ".out")
        U = np.asarray(out["U"], dtype=float).reshape(-1)
        status = int(np.asarray(out["status"]).reshape(-1)[0])
        iters = int(np.asarray(out["iters"]).reshape(-1)[0])
        nu, N = d["nu"], d["N"]
        us = [U[k * nu:(k + 1) * nu] for k in range(N)]
        xs = [Gx[k] @ U + hx[k] for k in range(N + 1)]
        J = objective(d, xs, us)
        with open(p + ".oracle", "w") as fh:
            fh.write(f"status {status}\niterations {iters}\nobjective {J:.17g}\n")
            for k in range(N + 1):
                fh.write(f"x {k} " + " ".join(f"{v:.17g}" for v in xs[k]) + "\n")
            for k in range(N):
                fh.write(f"u {k} " + " ".join(f"{v:.17g}" for v in us[k]) + "\n")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
