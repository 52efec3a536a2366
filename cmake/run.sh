#!/usr/bin/env bash
# The README's commands live here, so the README and CI (.ci/run) run the same thing.
#   bash cmake/run.sh demo          install the Debian packages if missing, run the main example
#   bash cmake/run.sh test          the format check; build and run every test (Release, GCC);
#                                   the tests again under the address + undefined sanitizers;
#                                   the tests that run thread_execution under the thread
#                                   sanitizer; the tests built with Clang 16
#   bash cmake/run.sh format        fail, listing them, if tracked sources are not formatted
#   bash cmake/run.sh format --fix  reformat those files in place
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake libeigen3-dev doctest-dev libbenchmark-dev clang-16 clang-format-16
          libstb-dev libpugixml-dev opencv-data
          libfreenect-dev libfreenect-bin libopenni2-dev)

# Pinned: another clang-format version formats some constructs differently.
clang_format=clang-format-16

# install_packages [package...]: the given Debian packages (default: all of the above)
# that are not installed yet.
install_packages() {
  local wanted=("${@:-${packages[@]}}") missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  echo "installing: ${missing[*]}"
  "${sudo[@]}" apt-get update
  # clang-16 recommends llvm-16-dev (300 MB) and python3, which nothing here uses; the
  # others keep their recommends (cmake's include make).
  local with=() without=()
  for p in "${missing[@]}"; do
    if [ "$p" = clang-16 ]; then without+=("$p"); else with+=("$p"); fi
  done
  [ ${#with[@]} -eq 0 ] ||
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y "${with[@]}"
  [ ${#without[@]} -eq 0 ] ||
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends \
      "${without[@]}"
}

# The C++ sources under format control, one per line: the tracked *.hpp / *.cpp of
# include/ tests/ examples/ bench/ (every such file when this folder is not a git checkout,
# e.g. an unpacked archive).
format_sources() {
  local dirs=(include tests examples bench)
  local top
  top=$(git rev-parse --show-toplevel 2>/dev/null || true)
  if [ -n "$top" ] && [ "$(cd "$top" && pwd -P)" = "$(pwd -P)" ]; then
    local d patterns=()
    for d in "${dirs[@]}"; do patterns+=("$d/*.hpp" "$d/*.cpp"); done
    git ls-files -- "${patterns[@]}" | while IFS= read -r f; do [ -f "$f" ] && echo "$f"; done
  else
    find "${dirs[@]}" -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort
  fi
}

format() {
  command -v "$clang_format" >/dev/null || {
    echo "format: $clang_format not found (Debian: apt-get install clang-format-16)" >&2
    exit 1
  }
  local files=()
  mapfile -t files < <(format_sources)
  if [ "${1:-}" = "--fix" ]; then
    "$clang_format" -i --style=file "${files[@]}"
    echo "format: ${#files[@]} files formatted with $clang_format"
    return 0
  fi
  # One clang-format run over every file; the files come back in its diagnostics.
  local report rc=0
  report=$("$clang_format" --style=file --dry-run --Werror "${files[@]}" 2>&1) || rc=$?
  if [ $rc -ne 0 ]; then
    local bad=()
    mapfile -t bad < <(printf '%s\n' "$report" |
      sed -nE 's/^(.*):[0-9]+:[0-9]+: error: code should be clang-formatted.*/\1/p' | sort -u)
    if [ ${#bad[@]} -eq 0 ]; then
      printf '%s\n' "$report" >&2
      echo "format: $clang_format failed (exit $rc)" >&2
      exit 1
    fi
    echo "format: ${#bad[@]} of ${#files[@]} files are not formatted ($clang_format):" >&2
    printf '  %s\n' "${bad[@]}" >&2
    echo "fix with: bash cmake/run.sh format --fix" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files formatted ($clang_format)"
}

# timed <command...>: runs the command, then prints how long it took (CI logs show where
# the time goes).
timed() {
  local start=$SECONDS
  "$@"
  echo "run.sh: '$*' took $((SECONDS - start)) s"
}

case "${1:-}" in
  demo)
    timed install_packages
    timed cmake --workflow --preset demo
    ;;
  test)
    timed install_packages
    format
    timed cmake --workflow --preset test
    timed cmake --workflow --preset asan
    timed cmake --workflow --preset tsan
    timed cmake --workflow --preset clang
    ;;
  format)
    case "${2:-}" in
      "" | --fix) ;;
      *) echo "usage: bash cmake/run.sh format [--fix]" >&2; exit 2 ;;
    esac
    install_packages clang-format-16
    format "${2:-}"
    ;;
  *)
    echo "usage: bash cmake/run.sh demo|test|format [--fix]" >&2
    exit 2
    ;;
esac
