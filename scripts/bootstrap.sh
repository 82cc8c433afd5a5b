#!/usr/bin/env bash
# Prepare a machine that has only Python 3.11+, gcc and apt: Debian packages (when root), a virtualenv in
# .venv, and the project installed into it. Sourced by ./demo.sh and ./test.sh; safe to run again (it only
# installs what is missing).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${HILLCLIMB_VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3}"

say() { printf '[setup] %s\n' "$*" >&2; }

if ! command -v "$PYTHON" >/dev/null 2>&1; then
    say "error: $PYTHON not found; install Python 3.11 or newer"; exit 2
fi
if ! "$PYTHON" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)'; then
    say "error: Python 3.11 or newer is needed, $PYTHON is $("$PYTHON" -V 2>&1)"; exit 2
fi

# Debian packages: graphviz (diagrams), clang (second compiler, libFuzzer), mingw-w64 (Windows DLL),
# binutils for the DLL export check, libclang-rt for sanitizers, chromium + its driver for the replay
# page's browser test.
DEB_PACKAGES=(graphviz clang libclang-rt-dev gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 make chromium
              chromium-driver)
missing_tools() {
    local out=()
    command -v dot >/dev/null 2>&1 || out+=(graphviz)
    command -v clang >/dev/null 2>&1 || out+=(clang)
    # clang's sanitizer/libFuzzer runtime is a separate Debian package
    if ! printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; return (int)n * 0; }\n' \
        | clang -x c -fsanitize=fuzzer,address - -o /dev/null >/dev/null 2>&1; then
        out+=(libclang-rt-dev)
    fi
    command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || out+=(gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64)
    command -v make >/dev/null 2>&1 || out+=(make)
    command -v chromium >/dev/null 2>&1 || out+=(chromium)
    command -v chromedriver >/dev/null 2>&1 || out+=(chromium-driver)
    printf '%s\n' "${out[@]:-}"
}
need="$(missing_tools | xargs)"
if [ -n "$need" ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        say "installing Debian packages: $need"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq >/dev/null
        # shellcheck disable=SC2086
        apt-get install -y -qq $need >/dev/null
    else
        say "warning: missing tools ($need); install them with: sudo apt-get install ${DEB_PACKAGES[*]}"
        say "         (diagram rendering, clang and Windows DLL builds are unavailable until then)"
    fi
fi

if [ ! -x "$VENV/bin/python" ]; then
    say "creating virtualenv $VENV"
    if ! "$PYTHON" -m venv "$VENV" 2>/dev/null; then
        if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
            pyver="$("$PYTHON" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')"
            apt-get update -qq >/dev/null
            apt-get install -y -qq "python${pyver}-venv" >/dev/null || apt-get install -y -qq python3-venv >/dev/null
            rm -rf "$VENV"
            "$PYTHON" -m venv "$VENV"
        else
            say "error: '$PYTHON -m venv' failed; install the venv module (sudo apt-get install python3-venv)"
            exit 2
        fi
    fi
fi

# Reinstall only when pyproject.toml changed since the last install.
stamp="$VENV/.hillclimb-installed"
want="$(sha256sum "$ROOT/pyproject.toml" | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    say "installing hillclimb and its dependencies into $VENV"
    "$VENV/bin/python" -m pip install -q --upgrade pip >/dev/null
    "$VENV/bin/python" -m pip install -q -e "$ROOT[dev]"
    echo "$want" > "$stamp"
fi
export PATH="$VENV/bin:$PATH"
