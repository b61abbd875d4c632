#!/usr/bin/env bash
# Gradient-evaluation throughput of propsense against peers, measured in one run on one thread:
# FANN (libdoublefann, FANN_TRAIN_BATCH epochs), PyTorch (float64), scikit-learn MLPRegressor's
# gradient, and a vectorised numpy MLP. Not part of the tests or CI.
#
#   scripts/bench_peers.sh [--install] [--build-dir DIR] [--rows LIST] [--hidden LIST]
#                          [--seconds S] [--linear-growth]
#
# --install   apt-get install the peers (python3-numpy python3-scipy python3-sklearn
#             python3-torch libfann-dev libopenblas0-pthread, so numpy and sklearn get an optimised
#             BLAS); without it, missing peers are skipped.
# Prints every RESULT line and a table of samples x epochs per second with propsense's ratio to
# each peer and to the fastest peer.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$here/build"
rows="1000,10000,100000"
hidden="10,30"
seconds="1.0"
install=0
linear_growth=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --install) install=1 ;;
    --build-dir) build_dir="$2"; shift ;;
    --rows) rows="$2"; shift ;;
    --hidden) hidden="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    --linear-growth) linear_growth="--linear-growth" ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

if [[ $install == 1 ]]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    python3-numpy python3-scipy python3-sklearn python3-torch libfann-dev libopenblas0-pthread
fi

bench="$build_dir/bench/bench_gradient"
if [[ ! -x $bench ]]; then
  echo "build $bench first: ninja -C $build_dir bench_gradient" >&2
  exit 2
fi

# The Debian interpreter, where apt-get puts the peers (a pyenv python3 may come first on PATH).
python=/usr/bin/python3
[[ -x $python ]] || python=python3
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
# One thread everywhere; python peers get generous malloc settings so repeated large temporaries
# are recycled instead of being returned to the OS every epoch.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
py_env=(env MALLOC_TOP_PAD_=536870912 MALLOC_TRIM_THRESHOLD_=4294967296
        MALLOC_MMAP_THRESHOLD_=33554432)

"$bench" --rows "$rows" --hidden "$hidden" --seconds "$seconds" $linear_growth | tee "$out/propsense.txt"

if [[ -f /usr/include/doublefann.h ]]; then
  cc -O2 -o "$out/fann_batch" "$here/bench/peers/fann_batch.c" -ldoublefann -lm
  "$out/fann_batch" "$rows" "$hidden" "$seconds" | tee "$out/fann.txt"
else
  echo "# FANN skipped (libfann-dev not installed; use --install)"
fi
for peer in numpy_mlp torch_mlp sklearn_mlp; do
  module=${peer%_mlp}
  if "$python" -c "import ${module}" 2>/dev/null; then
    (cd "$here/bench/peers" &&
      "${py_env[@]}" "$python" "$peer.py" --rows "$rows" --hidden "$hidden" --seconds "$seconds") |
      tee "$out/$peer.txt"
  else
    echo "# $peer skipped (python3 module $module missing; use --install)"
  fi
done

cat "$out"/*.txt | "$python" "$here/bench/peers/summarize.py"
