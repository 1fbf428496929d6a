#!/usr/bin/env python3
"""Package every registered model as dist/<Id>.fmu (FMI 2.0 Co-Simulation).

Run by `make fmus`. Standard library only. Steps:
1. cargo build --release --lib (and, if the x86_64-pc-windows-gnu target and the mingw-w64
   linker are available, the same for win64);
2. cargo run --release --bin gen_model_description, so modelDescription/ is current;
3. for every model the generator lists (`--list`, the registry in src/fmi/models/mod.rs),
   zip modelDescription.xml, binaries/<platform>/<Id>.<ext> (a copy of the one library) and
   documentation/index.html into dist/<Id>.fmu.

Respects CARGO_TARGET_DIR (default: ./target).
"""
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
if not TARGET.is_absolute():
    TARGET = ROOT / TARGET
WIN_TARGET = "x86_64-pc-windows-gnu"
WIN_LINKER = "x86_64-w64-mingw32-gcc"


def run(cmd, **kw):
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd, cwd=ROOT, check=True, **kw)


def windows_available():
    """(True, '') or (False, reason)."""
    if shutil.which("rustup") is None:
        return False, "rustup not found"
    installed = subprocess.run(
        ["rustup", "target", "list", "--installed"], capture_output=True, text=True
    ).stdout.split()
    if WIN_TARGET not in installed:
        return False, f"rust target {WIN_TARGET} not installed (rustup target add {WIN_TARGET})"
    if shutil.which(WIN_LINKER) is None:
        return False, f"{WIN_LINKER} not found (apt-get install mingw-w64)"
    return True, ""


def check_dll_imports(dll):
    """Fail if the DLL needs a MinGW runtime DLL that a Windows host would not have."""
    objdump = shutil.which("x86_64-w64-mingw32-objdump")
    if objdump is None:
        print("NOTE: x86_64-w64-mingw32-objdump not found, DLL imports not checked")
        return
    out = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True).stdout
    names = [l.split(":", 1)[1].strip() for l in out.splitlines() if "DLL Name:" in l]
    bad = [n for n in names if n.lower().startswith(("libgcc", "libwinpthread", "libstdc++"))]
    print(f"win64 DLL imports: {', '.join(names)}", flush=True)
    if bad:
        sys.exit(f"error: {dll} imports MinGW runtime DLLs {bad}")


def main():
    run(["cargo", "build", "--release", "--lib"])
    run(["cargo", "run", "--release", "--bin", "gen_model_description"])
    gen = TARGET / "release" / "gen_model_description"
    models = subprocess.run(
        [str(gen), "--list"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout.split()
    binaries = {"linux64": (TARGET / "release" / "libquadfmu.so", ".so")}

    ok, why = windows_available()
    if ok:
        # Rust's windows-gnu target links libgcc statically by default; the check below
        # makes sure the DLL imports Windows system DLLs only (no libgcc_s, libwinpthread).
        env = dict(os.environ)
        env.setdefault("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", WIN_LINKER)
        run(["cargo", "build", "--release", "--lib", "--target", WIN_TARGET], env=env)
        dll = TARGET / WIN_TARGET / "release" / "quadfmu.dll"
        check_dll_imports(dll)
        binaries["win64"] = (dll, ".dll")
    else:
        print(f"NOTE: Windows binaries (binaries/win64) are skipped: {why}", flush=True)

    dist = ROOT / "dist"
    dist.mkdir(exist_ok=True)
    for ident in models:
        md = ROOT / "modelDescription" / f"{ident}.xml"
        doc = ROOT / "modelDescription" / f"{ident}.html"
        fmu = dist / f"{ident}.fmu"
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            z.write(md, "modelDescription.xml")
            z.write(doc, "documentation/index.html")
            for platform, (lib, ext) in binaries.items():
                z.write(lib, f"binaries/{platform}/{ident}{ext}")
        print(f"wrote {fmu.relative_to(ROOT)} ({', '.join(binaries)})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
