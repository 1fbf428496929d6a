#!/usr/bin/env bash
# Installs what `make paper` and `make test` need and a fresh machine may lack: Debian packages
# (python3-venv; mingw-w64 for the win64 FMU binaries; wine for the Windows run; libclang for
# the fmi crate's bindgen) and the rustup pieces (rustfmt, clippy, the x86_64-pc-windows-gnu
# target). Idempotent and quick when everything is there. Without root (and no sudo) it says
# what is missing and carries on; the parts that need it then skip or fail with a message.
set -uo pipefail

need=()
python3 -c 'import venv, ensurepip' 2>/dev/null || need+=(python3-venv)
command -v x86_64-w64-mingw32-gcc >/dev/null || need+=(mingw-w64)
command -v wine >/dev/null || need+=(wine wine64)
compgen -G '/usr/lib/llvm-*/lib/libclang.so*' >/dev/null || need+=(libclang-dev)

if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo -n); else sudo=(none); fi
  if [ "${sudo[0]:-}" = none ]; then
    echo "install-deps: missing Debian packages ${need[*]} (not root, no sudo): install them to run every test"
  else
    echo "install-deps: installing ${need[*]}"
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -qq &&
      "${sudo[@]}" apt-get install -y -qq "${need[@]}" >/dev/null ||
      echo "install-deps: could not install ${need[*]}; the parts that need them will say so"
  fi
fi

if command -v rustup >/dev/null; then
  for c in rustfmt clippy; do
    rustup component list --installed 2>/dev/null | grep -q "^$c" ||
      rustup component add "$c" >/dev/null 2>&1 || echo "install-deps: could not add $c"
  done
  rustup target list --installed 2>/dev/null | grep -qx x86_64-pc-windows-gnu ||
    rustup target add x86_64-pc-windows-gnu >/dev/null 2>&1 ||
    echo "install-deps: no x86_64-pc-windows-gnu target; win64 binaries will be skipped"
fi
exit 0
