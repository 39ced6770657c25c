"""The walk-through of docs/python.md, cell by cell (python3 python/examples/tutorial.py, with the module on
PYTHONPATH: make python, then PYTHONPATH=build/python). The last cell draws docs/figures/python_profiles.png
with matplotlib when it is installed, else with gnuplot, else not at all."""
import os
import shutil
import subprocess
import sys
import tempfile

import vibrobed

# the figure beside the docs that show it (python/examples/ -> docs/figures/), wherever the script is run from
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                                                          "figures", "python_profiles.png")

# --- 1. one bed
r = vibrobed.solve(N=700, V=1.142)
print("zm = %.6f +- %.1e, Tm = %.6f, eta0 = %.6f, warnings %s" % (r.zm, r.err_zm, r.Tm, r.eta0, r.warnings))

# --- 2. physical inputs, with sensitivities
r = vibrobed.solve(d=0.005, Rdim=0.07, freq=50, amp=0.0011385, sensitivity="V,ew")
print("z_m = %.3f mm above a resting grain's centre, Gamma = %.2f" % (r.physical["zm_m"] * 1e3, r.physical["Gamma"]))
print("dz_m/dA0 = %.2f m/m, dz_m*/de_w = %.3f" % (r.physical_sensitivity["amp"]["zm_m"], r.sensitivity["ew"]["zm"]))

# --- 3. an invalid bed
try:
    vibrobed.solve(N=30000)
except vibrobed.Error as e:
    print("%s: %s (N_max %.6g, %s)" % (e.status, e, e.N_max, e.N_max_kind))

# --- 4. the inverse problem
t = vibrobed.target(zm=6.0, freq=50, d=0.005)
print("V* = %.6f, amplitude %.4f mm gives z_m* = %.6f" % (t.V, t.amp * 1e3, t.zm))

# --- 5. a grid, warm-started
s = vibrobed.sweep(N=[350, 700, 1000], V=[1.0, 1.2, 1.4, 1.6])
for n, row, st in zip(s.N, s.zm, s.status):
    print("N = %4g: zm %s" % (n, " ".join("%7.4f" % z if k == "ok" else "%7s" % k for z, k in zip(row, st))))

# --- 6. a fit: the grain-wall restitution a measured height means
f = vibrobed.fit(fit="ew", zm=4.9, zm_err=0.05)
print("e_w = %.4f +- %.4f (chi2 %.1e, %d iterations)" % (f.value["ew"], f.sigma["ew"], f.chi2, f.iterations))
# a measured profile (here a model's, at e 0.95, e_w 0.8) tells e from e_w, which z_m* and T_m* cannot
z = [0.5 * i for i in range(17)]
m = vibrobed.profile(e=0.95, ew=0.8, z=z)
f = vibrobed.fit(fit="e,ew", z=z, eta=list(m.eta), eta_err=0.002, T=list(m.T), T_err=0.05)
print("e = %.4f +- %.4f, e_w = %.4f +- %.4f (condition %.0f, %d measurements)" %
      (f.value["e"], f.sigma["e"], f.value["ew"], f.sigma["ew"], f.condition, f.measurements))

# --- 7. grains in the steady state, for a particle simulation
with tempfile.TemporaryDirectory() as tmp:
    g = vibrobed.init(d=0.005, rho=2500, seed=1, out=os.path.join(tmp, "bed.data"), lammps_in=os.path.join(tmp, "bed.in"))
    print("%d grains: sample z_m* %.3f, T_m* %.3f (model %.3f, %.3f); top grain at %.1f mm" %
          (g.M, g.zm_sample, g.Tm_sample, g.zm, g.Tm, max(g.z) * 1e3))

# --- 8. profiles, and a plot
beds = [1.142, 1.3, 1.544]
profiles = [vibrobed.profile(V=v, dz=0.1) for v in beds]
for v, p in zip(beds, profiles):
    print("V* = %.3f: %d rows, eta(0) = %.4f, T*(0) = %.4f, eta max %.4f" % (v, p.n_rows, p.eta[0], p.T[0], max(p.eta)))


def plot_matplotlib():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 4))
    for v, p in zip(beds, profiles):
        a.plot(p.z, p.eta, label="V* = %g" % v)
        b.plot(p.z, p.T, label="V* = %g" % v)
    a.set_xlabel("z*"), a.set_ylabel("eta"), b.set_xlabel("z*"), b.set_ylabel("T*"), a.legend()
    fig.tight_layout()
    fig.savefig(OUT, dpi=100)


def plot_gnuplot():
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for v, p in zip(beds, profiles):
            name = os.path.join(tmp, "v%g.dat" % v)
            with open(name, "w") as f:
                f.writelines("%g %g %g\n" % row for row in zip(p.z, p.eta, p.T))
            files.append((v, name))
        script = ["set terminal pngcairo size 900,400", "set output '%s'" % OUT, "set multiplot layout 1,2",
                  "set xlabel 'z*'", "set ylabel 'eta'",
                  "plot " + ", ".join("'%s' using 1:2 with lines title 'V* = %g'" % (n, v) for v, n in files),
                  "set ylabel 'T*'",
                  "plot " + ", ".join("'%s' using 1:3 with lines title 'V* = %g'" % (n, v) for v, n in files),
                  "unset multiplot"]
        subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)


try:
    import matplotlib  # noqa: F401
    plot_matplotlib()
    print("plot (matplotlib):", OUT)
except ImportError:
    if shutil.which("gnuplot"):
        plot_gnuplot()
        print("plot (gnuplot):", OUT)
    else:
        print("no plot: neither matplotlib nor gnuplot is installed")
