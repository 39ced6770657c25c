"""A PEP 517 build backend for the vibrobed module, standard library only: it compiles vibrobed_module.c with
vibrobed.h (one level up, in the repository) and cli/lammps.c by the interpreter's own C compiler into a wheel. Used by
`pip install ./python`; nothing is fetched."""
import base64
import hashlib
import os
import shlex
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
NAME = "vibrobed"


def _header_dir():
    for d in (HERE, os.path.dirname(HERE)):
        if os.path.exists(os.path.join(d, "vibrobed.h")):
            return d
    raise RuntimeError("vibrobed.h not found next to python/ or one level up: build from the repository")


def _version():
    with open(os.path.join(_header_dir(), "vibrobed.h")) as f:
        for line in f:
            if line.startswith("#define VB_VERSION_STRING"):
                return line.split('"')[1]
    raise RuntimeError("no VB_VERSION_STRING in vibrobed.h")


def _tag():
    impl = "cp%d%d" % sys.version_info[:2]
    abi = "cp%d%d%s" % (sys.version_info[0], sys.version_info[1], getattr(sys, "abiflags", ""))
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (impl, abi, plat)


def _metadata():
    return ("Metadata-Version: 2.1\nName: %s\nVersion: %s\nSummary: Steady state of a vibrofluidized granular bed\n"
            "License: MIT\nRequires-Python: >=3.8\n" % (NAME, _version()))


CLI_UNITS = ("lammps.c", "suggest.c", "fitnote.c")  # the CLI's units the module shares: init's LAMMPS input,
# "did you mean", what a fit's warnings say


def _lammps_dir():
    """cli/lammps.c, cli/suggest.c and cli/fitnote.c (the LAMMPS input of init, the suggestions for a mistyped
    keyword, the fit's warnings): in the repository's cli/, or beside this file in an sdist"""
    for d in (HERE, os.path.join(os.path.dirname(HERE), "cli")):
        if all(os.path.exists(os.path.join(d, u)) for u in CLI_UNITS):
            return d
    raise RuntimeError("cli/lammps.c, cli/suggest.c, cli/fitnote.c not found: build from the repository")


def _compile(out_dir):
    include = sysconfig.get_paths()["include"]
    if not os.path.exists(os.path.join(include, "Python.h")):
        raise RuntimeError("no Python.h in %s: install the interpreter's headers (Debian: python3-dev)" % include)
    cc = shlex.split(os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc")
    so = os.path.join(out_dir, NAME + (sysconfig.get_config_var("EXT_SUFFIX") or ".so"))
    cmd = cc + ["-std=c99", "-O2", "-Wall", "-Wextra", "-fPIC", "-fvisibility=hidden", "-shared",
                "-I" + _header_dir(), "-I" + _lammps_dir(), "-isystem", include, "-o", so,
                os.path.join(HERE, "vibrobed_module.c")] + [os.path.join(_lammps_dir(), u) for u in CLI_UNITS] + ["-lm"]
    print(" ".join(cmd), file=sys.stderr)
    subprocess.check_call(cmd)
    return so


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (arcname, digest, len(data))


def _dist_info(directory):
    info = "%s-%s.dist-info" % (NAME, _version())
    files = {
        info + "/METADATA": _metadata().encode(),
        info + "/WHEEL": ("Wheel-Version: 1.0\nGenerator: vibrobed build_backend\nRoot-Is-Purelib: false\nTag: %s\n"
                          % _tag()).encode(),
    }
    if directory is not None:
        os.makedirs(os.path.join(directory, info), exist_ok=True)
        for arc, data in files.items():
            with open(os.path.join(directory, arc), "wb") as f:
                f.write(data)
    return info, files


# ---- PEP 517 hooks ----
def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _dist_info(metadata_directory)[0]


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    info, files = _dist_info(None)
    wheel = "%s-%s-%s.whl" % (NAME, _version(), _tag())
    with tempfile.TemporaryDirectory() as tmp:
        so = _compile(tmp)
        with open(so, "rb") as f:
            files = dict([(os.path.basename(so), f.read())] + list(files.items()))
    record = [_record_line(arc, data) for arc, data in files.items()] + [info + "/RECORD,,"]
    os.makedirs(wheel_directory, exist_ok=True)
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel), "w", zipfile.ZIP_DEFLATED) as z:
        for arc, data in files.items():
            z.writestr(arc, data)
        z.writestr(info + "/RECORD", "\n".join(record) + "\n")
    return wheel


def build_sdist(sdist_directory, config_settings=None):
    """The sources with a copy of vibrobed.h, so the sdist builds on its own."""
    import tarfile
    base = "%s-%s" % (NAME, _version())
    path = os.path.join(sdist_directory, base + ".tar.gz")
    with tarfile.open(path, "w:gz") as t:
        for name in ("pyproject.toml", "build_backend.py", "vibrobed_module.c"):
            t.add(os.path.join(HERE, name), base + "/" + name)
        t.add(os.path.join(_header_dir(), "vibrobed.h"), base + "/vibrobed.h")
        for name in ("lammps.c", "lammps.h", "suggest.c", "suggest.h", "fitnote.c", "fitnote.h"):
            t.add(os.path.join(_lammps_dir(), name), base + "/" + name)
        info = tarfile.TarInfo(base + "/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        import io
        t.addfile(info, io.BytesIO(data))
    return base + ".tar.gz"
