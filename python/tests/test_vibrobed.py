"""The Python module against the CLI (the reference for names and keys): the same numbers to 1e-12 relative,
the same errors, and sweeps. Run by `make python-test` (and `make test` when Python.h is present)."""
import json
import math
import os
import subprocess
import sys
import threading
import time
import types
import unittest

import vibrobed

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.environ.get("VB_CLI") or os.path.join(HERE, "..", "..", "build", "vibrobed")

# the CLI prints a few keys with fewer digits (cli/results.c): their tolerance follows the printed digits
LOOSE = {
    "err_zm": 1e-3, "err_Tm": 1e-3, "flux_residual": 1e-3, "number_residual": 1e-3, "rtol": 1e-2, "top_weight": 1e-3,
    "trunc_zm": 1e-3, "trunc_Tm": 1e-3, "err_N_max": 1e-3, "z_tail": 1e-5, "kn_v_base": 1e-5, "kn_r_base": 1e-5,
    "kn_v_zm": 1e-5, "kn_r_zm": 1e-5, "mfp_base": 1e-5, "mfp_base_R": 1e-5, "z_kn": 1e-5, "collisionless_share": 1e-5,
    "lid_loss": 1e-5, "jac": 1e-9, "err_zm_m": 1e-3, "err_Tm_m2_s2": 1e-3, "err_sens": 1e-3, "sens": 1e-9,
    "est_wall_s_one_core": 1e-3, "dump_bytes": 1e-3, "tc_pp": 1e-5,
    "value": 1e-9, "sigma": 1e-3, "value_physical": 1e-9, "sigma_physical": 1e-3, "correlation": 1e-5, "condition": 1e-3, "chi2": 1e-3,
    "kn_v": 1e-5, "kn_r": 1e-5, "mfp": 1e-5, "eta": 1e-9, "T": 1e-9, "z": 1e-5,
}
SKIP = {"time_us", "n_rhs", "n_rhs_last", "n_shots", "n_steps", "profile_nodes", "n_outer"}  # work, not results
TIGHT = 1e-12


def cli(*argv):
    """The CLI's JSON line (stdout, or stderr for an error) and its exit code."""
    p = subprocess.run([CLI] + [str(a) for a in argv], capture_output=True, text=True, timeout=120)
    line = p.stdout.strip() or p.stderr.strip()
    return json.loads(line.splitlines()[-1]), p.returncode


def options(**kw):
    """keywords as CLI options: wall_loss -> --wall-loss, lid=True -> --lid"""
    argv = []
    for k, v in kw.items():
        name = "--" + k.replace("_", "-")
        if v is True:
            argv.append(name)
        else:
            argv += [name, v]
    return argv


class Compare(unittest.TestCase):
    def same(self, py, ref, key="", tol=TIGHT):
        if isinstance(ref, dict):
            self.assertIsInstance(py, dict, key)
            self.assertEqual(set(py), set(ref), key)
            for k in ref:
                self.same(py[k], ref[k], key + "." + k, self.tol_of(k, tol))
        elif isinstance(ref, list):
            self.assertEqual(len(py), len(ref), key)
            for i, (a, b) in enumerate(zip(py, ref)):
                self.same(a, b, "%s[%d]" % (key, i), tol)
        elif isinstance(ref, bool) or ref is None or isinstance(ref, str):
            self.assertEqual(py, ref, key)
        else:
            self.assertTrue(abs(py - ref) <= tol * max(abs(ref), 1e-300) or (ref == 0 and abs(py) < 1e-300)
                            or abs(py - ref) <= tol * 1e-12, "%s: %r != %r (tol %g)" % (key, py, ref, tol))

    @staticmethod
    def tol_of(key, tol):
        if key in LOOSE:
            return LOOSE[key]
        if key.startswith("err_"):
            return 1e-3
        return tol

    def against_cli(self, fn, command, **kw):
        py = vars(fn(**kw))
        ref, code = cli(command, *options(**kw))
        self.assertEqual(code, 0, ref)
        for k in SKIP:
            ref.pop(k, None)
            py.pop(k, None)
        self.assertEqual(set(py), set(ref), "keys")
        for k in ref:
            tol = self.tol_of(k, TIGHT)
            if k in ("sensitivity", "physical_sensitivity"):
                for p in ref[k]:
                    for q in ref[k][p]:
                        self.same(py[k][p][q], ref[k][p][q], k + "." + p + "." + q,
                                  LOOSE["err_sens"] if q.startswith("err") else LOOSE["sens"])
                self.assertEqual(set(py[k]), set(ref[k]))
                continue
            self.same(py[k], ref[k], k, tol)
        return py


@unittest.skipUnless(os.access(CLI, os.X_OK), "no CLI at " + CLI)
class AgainstCLI(Compare):
    def test_default_bed(self):
        self.against_cli(vibrobed.solve, "solve")

    def test_beds(self):
        for kw in (dict(N=350, V=1.544, e=0.95, ew=0.8), dict(N=700, R=10, V=0.9, flux="jenkins", eos="ideal"),
                   dict(N=500, V=1.2, wall_loss="kinetic", top="knudsen-v"),
                   dict(N=700, V=1.142, ztop=30, lid=True, elid=0.9), dict(N=700, V=1.142, preset="paper"),
                   dict(N=900, V=1.0, flux="garzo-dufty", rtol=1e-10, second="never"),
                   dict(N=600, V=1.3, input="wh-table", eb=0.85, top="knudsen-r"), dict(N=700, V=1.142, integrator="dopri5")):
            with self.subTest(**kw):
                self.against_cli(vibrobed.solve, "solve", **kw)

    def test_physical_and_sensitivity(self):
        py = self.against_cli(vibrobed.solve, "solve", d=0.005, Rdim=0.07, freq=50, amp=0.0011385, sensitivity="V,ew")
        self.assertIn("zm_m", py["physical"])
        self.assertEqual(set(py["sensitivity"]), {"V", "ew"})

    def test_physical_lid(self):
        self.against_cli(vibrobed.solve, "solve", d=0.005, Rdim=0.07, freq=50, amp=0.0011385, Hdim=0.06, elid=0.68)

    def test_implausible(self):
        py = self.against_cli(vibrobed.solve, "solve", d=0.005, Rdim=0.07, freq=400, amp=0.0003)
        self.assertIn("implausible_input", py["warnings"])

    def test_profile(self):
        py = vars(vibrobed.profile(V=1.544, dz=0.5))
        ref, code = cli("profile", "--V", 1.544, "--dz", 0.5, "--format", "json")
        self.assertEqual(code, 0)
        for k in ("z", "eta", "T", "kn_v", "kn_r", "mfp"):
            self.same(list(py[k]), ref[k], k, LOOSE[k])
        for k in ("zm", "Tm", "eta0", "T0", "n_rows", "dz"):
            self.same(py[k], ref[k], k)

    def test_profile_si(self):
        # physical inputs: the SI columns beside the dimensionless ones, a step in metres, as the CLI's
        kw = dict(d=0.005, Rdim=0.07, freq=50, amp=0.0011385)
        py = vars(vibrobed.profile(dz_m=0.005, **kw))
        ref, code = cli("profile", "--d", 0.005, "--Rdim", 0.07, "--freq", 50, "--amp", 0.0011385, "--dz-m", 0.005,
                        "--format", "json")
        self.assertEqual(code, 0, ref)
        # the CLI prints z, height_m, mfp_m with 6 digits, eta, T, T_m2_s2 with 10
        for k, tol in (("z", 1e-5), ("eta", 1e-9), ("T", 1e-9), ("height_m", 1e-5), ("T_m2_s2", 1e-9), ("mfp_m", 1e-5)):
            self.same(list(py[k]), ref[k], k, tol)
        with self.assertRaises(vibrobed.Error):
            vibrobed.profile(dz=0.0005, **kw)  # a step in metres given as dz

    def test_target_si(self):
        py = self.against_cli(vibrobed.target, "target", zm_m=0.0237854, d=0.005, Rdim=0.07, freq=50)
        self.same(py["physical"]["zm_m"], 0.0237854, "zm_m", 1e-7)
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.target(zm=1.0, freq=50, d=0.005)
        self.assertEqual(c.exception.side, "below")
        self.assertGreater(c.exception.zm_nearest, 1.0)
        self.assertGreater(c.exception.amp_nearest, 0.0)
        # the reachable range, both ends, as the CLI's keys: the nearest end is the least z_m*, the same edge
        # found by a search of its own (the edge is resolved to 1e-3 in ln V*, z_m* there to a few 1e-4)
        e = c.exception
        self.same(e.zm_min, e.zm_nearest, "zm_min", 1e-3)
        self.same(e.V_min, e.V_nearest, "V_min", 2e-3)
        self.assertGreater(e.zm_max, e.zm_min)
        self.assertGreater(e.V_max, e.V_min)
        # in SI with d and freq, as the CLI's keys: heights in m from zm_m's origin, amplitudes in m
        self.same(e.zm_min_m, e.zm_min * 0.005, "zm_min_m", 1e-12)
        self.same(e.zm_nearest_m, e.zm_nearest * 0.005, "zm_nearest_m", 1e-12)
        self.assertGreater(e.amp_max, e.amp_min)

    def test_profile_at_heights(self):
        p = vibrobed.profile(V=1.544, z=[0.0, 1.5, 3.0])
        q = vibrobed.profile(V=1.544, dz=1.5)
        self.assertEqual(list(p.z), [0.0, 1.5, 3.0])
        self.same(list(p.eta), list(q.eta)[:3], "eta")

    def test_target(self):
        py = self.against_cli(vibrobed.target, "target", zm=4.75, freq=50, d=0.005)
        self.assertAlmostEqual(vibrobed.solve(V=py["V"]).zm, 4.75, places=6)
        self.against_cli(vibrobed.target, "target", Tm=3.0, N=500)

    def test_fit(self):
        self.against_cli(vibrobed.fit, "fit", fit="ew", zm=4.9, zm_err=0.05)
        self.against_cli(vibrobed.fit, "fit", fit="V,ew", zm=4.9, zm_err=0.05, Tm=3.8, Tm_err=0.05)
        # in SI: the fitted V* as the amplitude at the given frequency, the physical block at the fitted bed
        py = self.against_cli(vibrobed.fit, "fit", fit="V", d=0.005, Rdim=0.07, freq=50, amp=0.001, zm_m=0.02,
                              zm_m_err=0.0005)
        self.same(py["value_physical"]["amp_m"], py["physical"]["amp_m"], "amp_m", 1e-15)
        self.same(py["value_physical"]["amp_m"], py["value"]["V"] * 2 ** 0.5 * (9.81 * 0.005) ** 0.5 / (100 * math.pi),
                  "A0 = sqrt(2) V* sqrt(g d) / omega", 1e-12)

    def test_fit_profile(self):
        """a profile's arrays in Python, the same profile as a CSV for the CLI: the same fit"""
        import tempfile
        z = [0.5 * i for i in range(18)]
        p = vibrobed.profile(e=0.95, ew=0.8, rtol=1e-12, z=z)
        py = vars(vibrobed.fit(fit="e,ew", z=z, eta=list(p.eta), eta_err=0.002, T=list(p.T), T_err=[0.05] * len(z)))
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "measured.csv")
            with open(path, "w") as f:
                f.write("# a measured profile\nz,eta,T,eta_err,T_err\n")
                for row in zip(z, p.eta, p.T):
                    f.write("%r,%r,%r,0.002,0.05\n" % row)
            ref, code = cli("fit", "--fit", "e,ew", "--profile-data", path)
        self.assertEqual(code, 0, ref)
        for k in SKIP:
            ref.pop(k, None)
            py.pop(k, None)
        self.assertEqual(set(py), set(ref), "keys")
        self.same(py["value"]["e"], 0.95, "e", 1e-6)
        self.same(py["value"]["ew"], 0.8, "ew", 1e-6)
        self.assertEqual(py["measurements"], 36)
        for k in ref:  # the CLI prints value %.10g, sigma %.3e, condition %.4g: their tolerances
            self.same(py[k], ref[k], k, self.tol_of(k, 1e-9))
        with self.assertRaises(vibrobed.Error):  # a profile and bulk numbers at once
            vibrobed.fit(fit="ew", z=z, eta=list(p.eta), eta_err=0.002, zm=4.0, zm_err=0.1)
        with self.assertRaises(vibrobed.Error):  # values without their errors
            vibrobed.fit(fit="ew", z=z, eta=list(p.eta))

    def test_init(self):
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            ref, code = cli("init", "--out", os.path.join(tmp, "cli.data"), "--d", 0.004, "--rho", 2500, "--seed", 7,
                            "--N", 300, "--V", 1.3, "--lammps-in", os.path.join(tmp, "cli.in"), "--sample", 5)
            self.assertEqual(code, 0, ref)
            py = vars(vibrobed.init(out=os.path.join(tmp, "py.data"), d=0.004, rho=2500, seed=7, N=300, V=1.3, sample=5,
                                    lammps_in=os.path.join(tmp, "py.in")))
            self.assertEqual(py["lammps"]["input"], os.path.join(tmp, "py.in"))
            with open(os.path.join(tmp, "cli.data"), "rb") as a, open(os.path.join(tmp, "py.data"), "rb") as b:
                self.assertEqual(a.read(), b.read())
            with open(os.path.join(tmp, "cli.in")) as a, open(os.path.join(tmp, "py.in")) as b:
                self.assertEqual(a.read().replace("cli.data", "py.data"), b.read())
            for k in ("x", "y", "z", "vx", "vy", "vz"):
                self.assertEqual(len(py.pop(k)), 300)
            py["out"], py["lammps"]["input"] = ref["out"], ref["lammps"]["input"]
            self.same(py, ref, "init", 1e-5)  # zm_sample, Tm_sample are printed %.6g
            self.same(py["zm"], ref["zm"], "zm")
            with self.assertRaises(vibrobed.Error):  # the file is there now
                vibrobed.init(out=os.path.join(tmp, "py.data"), d=0.004, rho=2500)
            vibrobed.init(out=os.path.join(tmp, "py.data"), d=0.004, rho=2500, force=True)
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.init(rho=2500)
        self.assertIn("d", str(c.exception))

    def test_errors_like_cli(self):
        for kw in (dict(N=1e6), dict(e=1.5), dict(d=0.005, Rdim=0.07, freq=5, amp=0.001), dict(lid=True),
                   dict(N=700, V=1e-4)):
            with self.subTest(**kw):
                ref, code = cli("solve", *options(**kw))
                self.assertNotEqual(code, 0)
                with self.assertRaises(vibrobed.Error) as c:
                    vibrobed.solve(**kw)
                self.assertEqual(c.exception.status, ref["status"])
                if ref["status"] != "invalid_argument":  # the CLI's own messages name options as --name
                    self.assertEqual(str(c.exception), ref["error"])
                if "N_max" in ref:
                    self.same(c.exception.N_max, ref["N_max"], "N_max")
                    self.assertEqual(c.exception.N_max_kind, ref["N_max_kind"])


class Module(Compare):
    def test_error_type(self):
        self.assertTrue(issubclass(vibrobed.Error, ValueError))
        with self.assertRaises(ValueError) as c:
            vibrobed.solve(N=1e6)
        e = c.exception
        self.assertEqual(e.status, "too_dense")
        self.assertGreater(e.N_max, 1000)
        self.assertIn("grains", str(e))

    def test_invalid(self):
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.solve(e=0)
        self.assertEqual(c.exception.status, "invalid_argument")
        self.assertIsNone(c.exception.N_max)
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.solve(d=0.005, freq=50)
        self.assertIn("Rdim", str(c.exception))
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.solve(flux="brie")
        self.assertIn("brey", str(c.exception))

    def test_keywords(self):
        with self.assertRaises(TypeError) as c:
            vibrobed.solve(frq=50)
        self.assertIn("freq", str(c.exception))
        with self.assertRaises(TypeError):
            vibrobed.solve(700)
        with self.assertRaises(TypeError):
            vibrobed.solve(dz=0.5)  # profile's
        self.assertEqual(vibrobed.solve(N=None).N_max, None)  # None: not given
        # the CLI's suggestions (one rule, cli/suggest.c): a word two edits off, a longer spelling, the case
        for typed, meant in (("freqency", "'freq'"), ("frequency", "'freq'"), ("n", "'N'")):
            with self.assertRaises(TypeError) as c:
                vibrobed.solve(**{typed: 50})
            self.assertIn("did you mean " + meant, str(c.exception))
        # a keyword of another function says whose, and the density why it does not enter the model
        with self.assertRaises(TypeError) as c:
            vibrobed.solve(rho=2500)
        self.assertIn("argument of init()", str(c.exception))
        self.assertIn("does not depend on it", str(c.exception))

    def test_result(self):
        r = vibrobed.solve(V=1.5, sensitivity=["V", "e"])
        self.assertIsInstance(r, vibrobed.Result)
        self.assertEqual(vars(r)["zm"], r.zm)
        self.assertIsInstance(r.warnings, list)
        self.assertEqual(set(r.sensitivity), {"V", "e"})
        self.assertNotIn("physical", vars(r))
        self.assertIn("zm=", repr(r))

    def test_target_out_of_reach(self):
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.target(zm=0.01)
        self.assertEqual(c.exception.status, "target_out_of_reach")
        self.assertGreater(c.exception.V_nearest, 0)

    def test_sweep(self):
        N, V = [350, 700], [1.0, 1.142, 1.544]
        s = vibrobed.sweep(N=N, V=V, e=0.9)
        self.assertEqual(list(s.N), N)
        self.assertEqual(len(s.points), 2)
        for i, n in enumerate(N):
            for j, v in enumerate(V):
                one = vibrobed.solve(N=n, V=v, e=0.9)
                p = s.points[i][j]
                self.assertEqual(p.status, "ok")
                self.assertEqual(s.status[i][j], "ok")
                self.assertLess(abs(p.zm - one.zm), 10 * (one.err_zm + p.err_zm) + 1e-9)
                self.assertEqual(s.zm[i][j], p.zm)
        self.assertLess(s.points[1][2].n_shots, vibrobed.solve(N=700, V=1.544, e=0.9).n_shots + 1)

    def test_sweep_si(self):
        # a sinusoidal base, one of freq and amp a list, as the CLI's scaling: the grid's V* from the sinusoid and
        # each point the bed solve gives for the same physical inputs
        s = vibrobed.sweep(N=[350, 700], d=0.005, Rdim=0.07, freq=50, amp=[0.0008, 0.0015])
        self.same(list(s.amp_m), [0.0008, 0.0015], "amp_m", 1e-15)
        for i, n in enumerate((350, 700)):
            for j, amp in enumerate((0.0008, 0.0015)):
                r = vibrobed.solve(N=n, d=0.005, Rdim=0.07, freq=50, amp=amp)
                self.same(s.zm[i][j], r.zm, "zm", 1e-7)  # warm start against cold: the solve error
        with self.assertRaises(vibrobed.Error):
            vibrobed.sweep(N=[350], d=0.005, freq=[40, 50], amp=[0.001, 0.002])  # two lists
        with self.assertRaises(vibrobed.Error) as c:
            vibrobed.sweep(N=[350], d=0.005, freq=5, amp=0.0001)
        self.assertEqual(c.exception.status, "not_fluidized")

    def test_sweep_sensitivity(self):
        s = vibrobed.sweep(N=[700], V=[1.142], sensitivity="V")
        one = vibrobed.solve(V=1.142, sensitivity="V")
        self.assertAlmostEqual(s.points[0][0].sensitivity["V"]["zm"], one.sensitivity["V"]["zm"], places=4)

    def test_sweep_failed_point(self):
        s = vibrobed.sweep(N=[700, 1e6], V=[1.142])
        self.assertEqual(s.status, [["ok"], ["too_dense"]])
        self.assertTrue(math.isnan(s.zm[1][0]))
        self.assertGreater(s.points[1][0].N_max, 1000)

    def test_sweep_releases_the_gil(self):
        ticks = []
        done = threading.Event()

        def tick():
            while not done.is_set():
                ticks.append(time.perf_counter())
                time.sleep(0.001)

        t = threading.Thread(target=tick)
        t.start()
        try:
            t0 = time.perf_counter()
            vibrobed.sweep(N=[300, 500, 700, 900], V=[0.9, 1.0, 1.142, 1.3, 1.5, 1.8], rtol=1e-11)
            t1 = time.perf_counter()
        finally:
            done.set()
            t.join()
        during = [x for x in ticks if t0 < x < t1]
        if t1 - t0 > 0.05:  # long enough for the ticker to be seen
            self.assertGreater(len(during), 3)

    def test_numpy_when_importable(self):
        fake = types.ModuleType("numpy")
        fake.array = lambda x: ("array", x)
        saved = sys.modules.get("numpy")
        sys.modules["numpy"] = fake
        try:
            p = vibrobed.profile(V=1.2, dz=2)
            self.assertEqual(p.eta[0], "array")
            s = vibrobed.sweep(N=[700], V=[1.0, 1.2])
            self.assertEqual(s.zm[0], "array")
        finally:
            if saved is None:
                del sys.modules["numpy"]
            else:
                sys.modules["numpy"] = saved
        self.assertIsInstance(vibrobed.profile(V=1.2, dz=2).eta, list if saved is None else type(saved.array([1.0])))

    def test_names(self):
        self.assertIn("garzo-dufty", vibrobed.FLUX_LAWS)
        self.assertEqual(vibrobed.PARAMS, ("V", "N", "R", "e", "ew", "eb"))
        self.assertEqual(vibrobed.__version__, vibrobed.version)


if __name__ == "__main__":
    unittest.main()
