#!/usr/bin/env bash
# Wall time to a validation MSE: propsense train (SCG, LM) against scikit-learn's
# MLPRegressor(solver='lbfgs') on the same data, split and scaling (bench/peers/time_to_mse.py
# describes the method). Not part of the tests or CI.
#
#   scripts/bench_time_to_mse.sh [--build-dir DIR] [time_to_mse.py options, e.g. --seeds 1,2,3
#                                 --repeats 3 --rows 10000 --noise 0.02 --sk-ftol 1e-15]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$here/build"
if [[ ${1:-} == --build-dir ]]; then
  build_dir="$2"
  shift 2
fi
binary="$build_dir/apps/propsense"
if [[ ! -x $binary ]]; then
  echo "build $binary first: ninja -C $build_dir propsense" >&2
  exit 2
fi
# The Debian interpreter, where apt-get puts sklearn (a pyenv python3 may come first on PATH).
python=/usr/bin/python3
[[ -x $python ]] || python=python3
# One thread everywhere, and the malloc settings of scripts/bench_peers.sh for the python peer.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
cd "$here/bench/peers"
exec env MALLOC_TOP_PAD_=536870912 MALLOC_TRIM_THRESHOLD_=4294967296 \
  MALLOC_MMAP_THRESHOLD_=33554432 "$python" time_to_mse.py --propsense "$binary" "$@"
