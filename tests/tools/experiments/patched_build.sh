# patched_build.sh: sourced by the experiment runners next to it (an experiment
# is the product at some commit plus a patch that adds its knobs; the patch is
# never part of the product).
#
# patched_build <work-dir> <commit> <patch> <target>...: a detached worktree of
# <commit> in <work-dir>/src with <patch> applied (once), and a Release build
# of the targets in <work-dir>/build.
patched_build() {
  local work=$1 commit=$2 patch=$3 root
  shift 3
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
  if [ ! -d "$work/src" ]; then
    git -C "$root" worktree add --detach "$work/src" "$commit" >/dev/null
    git -C "$work/src" apply "$patch"
  fi
  cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKYRAY_TESTS=OFF -DSKYRAY_BENCH=OFF >/dev/null
  cmake --build "$work/build" --target "$@" >/dev/null
}
