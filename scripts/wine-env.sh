# Sourced by the scripts that run Windows (win64) programs under wine: a wine prefix of the
# project's own in target/wine-prefix (made on first use, ~15 s), with the test stand-in for
# bcryptprimitives.dll (scripts/wine/bcryptprimitives.c: Debian 12's wine 8.0 lacks it and every
# Rust program imports it), and the cargo runner for the x86_64-pc-windows-gnu target.
# Sets WINE (the wine binary) and exports WINEPREFIX, WINEDEBUG and the runner; returns non-zero
# with a message when wine or the MinGW compiler is missing.
wine_env() {
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  WINE=""
  for w in /usr/lib/wine/wine64 "$(command -v wine64 2>/dev/null || true)" "$(command -v wine 2>/dev/null || true)"; do
    if [ -n "$w" ] && [ -x "$w" ]; then WINE="$w"; break; fi
  done
  if [ -z "$WINE" ]; then
    echo "wine-env: wine is not installed (Debian package wine64; scripts/setup.sh installs it as root)" >&2
    return 1
  fi
  if ! command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1; then
    echo "wine-env: x86_64-w64-mingw32-gcc is missing (Debian package gcc-mingw-w64-x86-64)" >&2
    return 1
  fi
  export WINEPREFIX="${CARGO_TARGET_DIR:-$root/target}/wine-prefix"
  export WINEDEBUG=-all
  local sys32="$WINEPREFIX/drive_c/windows/system32"
  if [ ! -f "$sys32/bcryptprimitives.dll" ]; then
    mkdir -p "$WINEPREFIX"
    "$WINE" cmd /c exit >/dev/null 2>&1 || true
    x86_64-w64-mingw32-gcc -shared -O2 -o "$sys32/bcryptprimitives.dll" \
      "$root/scripts/wine/bcryptprimitives.c" -ladvapi32
  fi
  export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER="$WINE"
  BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-I$(x86_64-w64-mingw32-gcc -print-file-name=include)"
  export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu
}
