#!/usr/bin/env python3
"""Windows checks of the packaged FMUs (`make test-wine`). Standard library only.

1. Every dist/<Id>.fmu carries binaries/win64/<Id>.dll that exports every FMI 2.0 common and
   Co-Simulation function and imports only Windows system DLLs (x86_64-w64-mingw32-objdump -p;
   the MinGW-runtime check of build/package.py is reused, then a strict allow-list).
2. fmu_vrs.h is generated from the FMUs' modelDescription.xml (GUIDs and value references);
   examples/wine/master.c, an FMI master in C, is built natively (gcc, dlopen) and run on the
   linux64 binaries, then cross-compiled (x86_64-w64-mingw32-gcc) and run under Wine on the
   win64 DLLs. Both runs' Tables 1-2 figures must match the native run to 1e-9 relative.
3. The Wine run again with QUADFMU_NO_AVX2=1: core::fastmath's portable path (a software
   `fma`, linked into each DLL), to the same tolerance.

A missing Wine, MinGW, dist/ or win64 binary is an error, never a skip (`make test` installs
the tools, build/install-deps.sh; `make fmus` builds the binaries).
"""
import argparse
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
OBJDUMP = "x86_64-w64-mingw32-objdump"
MINGW_CC = "x86_64-w64-mingw32-gcc"
CFLAGS = ["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"]

PLANT, REFERENCE_ID = "QuadrotorPlant", "HelixReference"
#: The closed loop of master.c runs the controllers in the paper's reading (direct
#: feedthrough), as the native run it is compared with; its metrics are labelled by LABELS.
CONTROLLERS = ("PPASMC_paper", "ASMC_paper", "APID_paper")
#: The sampled controllers, whose names label the metrics.
SAMPLED = LABELS = tuple(c.removesuffix("_paper") for c in CONTROLLERS)
#: Every product FMU: each DLL's exports and imports are checked.
MODELS = (PLANT, REFERENCE_ID, *SAMPLED, *CONTROLLERS)
STATES = ("x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi")
REFERENCE = ("x_d", "y_d", "z_d", "psi_d", "dx_d", "dy_d", "dz_d", "dpsi_d",
             "ddx_d", "ddy_d", "ddz_d", "ddpsi_d")
COMMANDS = ("U1", "U_phi", "U_theta", "U_psi")

# FMI 2.0 standard: the common functions (section 2.1) and the Co-Simulation ones (4.2).
FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()

# DLLs every 64-bit Windows (7 and later) has in System32; api-ms-win-* are API sets.
SYSTEM_DLLS = {
    "kernel32.dll", "ntdll.dll", "advapi32.dll", "ws2_32.dll", "userenv.dll", "bcrypt.dll",
    "bcryptprimitives.dll", "msvcrt.dll", "ucrtbase.dll", "user32.dll", "shell32.dll",
    "ole32.dll", "oleaut32.dll", "crypt32.dll", "secur32.dll", "ntoskrnl.exe",
}


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


def package_module():
    """build/package.py as a module, for its DLL import check."""
    spec = importlib.util.spec_from_file_location("package", ROOT / "build" / "package.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def extract(out):
    """Unzip each FMU's binaries and model description; returns {id: modelDescription root}."""
    missing = [m for m in MODELS if not (DIST / f"{m}.fmu").exists()]
    if missing:
        sys.exit(f"error: {', '.join(missing)} missing from {DIST}: run `make fmus` first")
    mds = {}
    for m in MODELS:
        with zipfile.ZipFile(DIST / f"{m}.fmu") as z:
            names = z.namelist()
            for platform, ext, sub in (("win64", "dll", "win64"), ("linux64", "so", "linux64")):
                member = f"binaries/{platform}/{m}.{ext}"
                if member not in names:
                    sys.exit(f"error: {m}.fmu has no {member} (make fmus needs the "
                             f"x86_64-pc-windows-gnu target and mingw-w64; see .ci/run)")
                (out / sub).mkdir(parents=True, exist_ok=True)
                (out / sub / f"{m}.{ext}").write_bytes(z.read(member))
            mds[m] = ET.fromstring(z.read("modelDescription.xml"))
    return mds


def check_dlls(out):
    if shutil.which(OBJDUMP) is None:
        sys.exit(f"error: {OBJDUMP} not found (apt-get install mingw-w64)")
    package = package_module()
    failures = []
    for m in MODELS:
        dll = out / "win64" / f"{m}.dll"
        package.check_dll_imports(dll)  # exits on MinGW runtime DLLs
        dump = subprocess.run([OBJDUMP, "-p", str(dll)], capture_output=True, text=True,
                              check=True).stdout
        imports = [l.split(":", 1)[1].strip() for l in dump.splitlines() if "DLL Name:" in l]
        table = dump.split("[Ordinal/Name Pointer] Table", 1)
        exports = set(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", table[1], re.M)) \
            if len(table) == 2 else set()
        missing = [f for f in FMI2_FUNCTIONS if f not in exports]
        foreign = [i for i in imports if i.lower() not in SYSTEM_DLLS
                   and not i.lower().startswith("api-ms-win-")]
        print(f"{m}.dll: exports {len(FMI2_FUNCTIONS) - len(missing)}/{len(FMI2_FUNCTIONS)} "
              f"FMI 2.0 functions; imports {', '.join(imports)}")
        if missing:
            failures.append(f"{m}.dll does not export {', '.join(missing)}")
        if foreign:
            failures.append(f"{m}.dll imports non-system DLLs {', '.join(foreign)}")
    if failures:
        sys.exit("error: " + "; ".join(failures))


def generate_header(mds, path):
    """fmu_vrs.h: GUIDs and the value references the master needs, from the XML."""
    def vrs(m, names):
        table = {v.get("name"): int(v.get("valueReference"))
                 for v in mds[m].find("ModelVariables")}
        return "{" + ", ".join(str(table[n]) for n in names) + "}"

    lines = ["/* Generated by tests/wine/run.py from the FMUs' modelDescription.xml. */",
             "#ifndef FMU_VRS_H", "#define FMU_VRS_H"]
    for m in MODELS:
        lines.append(f'#define GUID_{m} "{mds[m].get("guid")}"')
    lines += [
        f"static const unsigned int VR_PLANT_STATES[12] = {vrs(PLANT, STATES)};",
        f"static const unsigned int VR_PLANT_COMMANDS[4] = {vrs(PLANT, COMMANDS)};",
        f"static const unsigned int VR_REF_OUT[12] = {vrs(REFERENCE_ID, REFERENCE)};",
        f"#define N_CONTROLLERS {len(CONTROLLERS)}",
        "static const char *const CONTROLLER_IDS[N_CONTROLLERS] = {"
        + ", ".join(f'"{c}"' for c in CONTROLLERS) + "};",
        "static const char *const CONTROLLER_LABELS[N_CONTROLLERS] = {"
        + ", ".join(f'"{c}"' for c in LABELS) + "};",
        "static const char *const CONTROLLER_GUIDS[N_CONTROLLERS] = {"
        + ", ".join(f"GUID_{c}" for c in CONTROLLERS) + "};",
        "/* Controller inputs: the 12 states, then the 12 reference signals. */",
        "static const unsigned int CONTROLLER_VR_IN[N_CONTROLLERS][24] = {"
        + ", ".join(vrs(c, STATES + REFERENCE) for c in CONTROLLERS) + "};",
        "static const unsigned int CONTROLLER_VR_OUT[N_CONTROLLERS][4] = {"
        + ", ".join(vrs(c, COMMANDS) for c in CONTROLLERS) + "};",
        "#endif",
    ]
    path.write_text("\n".join(lines) + "\n")


def wine_has_dll(name):
    """Whether Wine's own 64-bit DLL directory provides `name`."""
    wine = shutil.which("wine") or shutil.which("wine64")
    roots = {Path(wine).resolve().parent.parent / "lib", Path("/usr/lib"), Path("/usr/lib64")}
    for root in roots:
        for d in root.glob("**/wine/x86_64-windows"):
            if (d / name).exists():
                return True
    return False


def compare(native, result, label):
    return subprocess.run([sys.executable, str(ROOT / "examples/c/compare_metrics.py"),
                           str(native), str(result), "--label", label]).returncode


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--native", required=True, help="metrics.json of the native run")
    ap.add_argument("--out", required=True, help="work directory")
    a = ap.parse_args()
    out = Path(a.out).resolve()
    shutil.rmtree(out / "win64", ignore_errors=True)
    out.mkdir(parents=True, exist_ok=True)
    mds = extract(out)
    check_dlls(out)
    generate_header(mds, out / "fmu_vrs.h")
    inc = ["-I", out, "-I", ROOT / "examples/c"]
    src = ROOT / "examples/wine/master.c"
    status = 0

    # The same master on Linux first: separates master bugs from Windows/Wine problems.
    run(["gcc", *CFLAGS, *inc, src, "-o", out / "master", "-ldl", "-lm"])
    with open(out / "linux.json", "w") as f:
        run([out / "master", out / "linux64"], stdout=f)
    status |= compare(a.native, out / "linux.json", "FMI master in C, linux64 .so")

    if shutil.which(MINGW_CC) is None:
        sys.exit(f"error: {MINGW_CC} not found (apt-get install mingw-w64)")
    run([MINGW_CC, *CFLAGS, *inc, src, "-static", "-o", out / "master.exe"])
    wine = shutil.which("wine") or shutil.which("wine64")
    if wine is None:
        # A test that cannot run is a failure, not a skip (`make test` installs Wine itself,
        # build/install-deps.sh).
        sys.exit("error: wine not found (apt-get install wine wine64): the win64 DLLs were "
                 "checked (exports, imports) but not run")
    prefix = out.parent / "wineprefix"
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(prefix),
               WINEDLLOVERRIDES="mscoree,mshtml=")
    # Wine < 9 lacks bcryptprimitives.dll (ProcessPrng, used by Rust's std); Windows 10+ has
    # it. Give this Wine a stand-in next to master.exe, where LoadLibrary looks first.
    shim = out / "bcryptprimitives.dll"
    shim.unlink(missing_ok=True)
    if not wine_has_dll("bcryptprimitives.dll"):
        print("NOTE: this Wine has no bcryptprimitives.dll (added in Wine 9); using the test "
              "shim tests/wine/bcryptprimitives.c (ProcessPrng -> BCryptGenRandom)")
        run([MINGW_CC, *CFLAGS, "-shared", ROOT / "tests/wine/bcryptprimitives.c", "-o", shim,
             "-lbcrypt"])
    # The first run initializes the prefix (tens of seconds); later runs reuse it.
    # Wine maps the Unix root to drive Z:; a bare /path would be taken as C:\\path.
    win_dir = "Z:" + str(out / "win64").replace("/", "\\")
    with open(out / "wine.json", "w") as f:
        run([wine, out / "master.exe", win_dir], stdout=f, env=env, timeout=1800)
    status |= compare(a.native, out / "wine.json", "FMI master in C under Wine, win64 DLLs")
    # The portable path of core::fastmath (a CPU without AVX2 and FMA), whose fused
    # multiply-adds call the software `fma` linked into the DLL. The setting must reach the
    # Windows process, or this run would repeat the one above and prove nothing.
    portable = dict(env, QUADFMU_NO_AVX2="1")
    seen = subprocess.run([wine, "cmd", "/c", "echo", "%QUADFMU_NO_AVX2%"], env=portable,
                          capture_output=True, text=True, timeout=300).stdout.strip()
    if seen != "1":
        sys.exit(f"error: QUADFMU_NO_AVX2=1 does not reach a Windows process under Wine "
                 f"(it sees {seen!r}): the portable path cannot be tested")
    with open(out / "wine-portable.json", "w") as f:
        run([wine, out / "master.exe", win_dir], stdout=f, env=portable, timeout=1800)
    status |= compare(a.native, out / "wine-portable.json",
                      "FMI master in C under Wine, win64 DLLs, QUADFMU_NO_AVX2=1")
    return status


if __name__ == "__main__":
    sys.exit(main())
