#!/usr/bin/env bash
# One command from a fresh Debian machine to a working Vision Workbench:
#   scripts/setup.sh demo    install dependencies, build (optimized), run the demo
#   scripts/setup.sh test    install dependencies, build with ASan+UBSan, run every test,
#                            run every test again in the optimized build users get
#                            (-O3 -march=native), then rerun the concurrency tests under
#                            ThreadSanitizer
#   scripts/setup.sh fuzz [seconds]   build the libFuzzer targets (clang) and run each one
#   scripts/setup.sh bench   build optimized and run every benchmark in bench/
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-demo}

# Debian packages, and what each provides (see README.md).
packages=(
  cmake ninja-build g++ pkg-config      # build
  libgtest-dev libgmock-dev             # GoogleTest (tests)
  libbenchmark-dev libeigen3-dev        # Google Benchmark, Eigen (benchmark peer only)
  liblapack-dev libopenblas-dev         # LAPACK on OpenBLAS (Math/LinearAlgebra)
  libfftw3-dev                          # FFTW3, float and double (Image/FFT)
  libhwy-dev                            # Google Highway: run-time SIMD dispatch of the row and matcher kernels
  libnanoflann-dev                      # nanoflann: the KD-tree of the interest point matcher
  libpng-dev libjpeg62-turbo-dev        # PNG and JPEG files (FileIO)
  libtiff-dev libopenexr-dev libgdal-dev  # TIFF, OpenEXR, GDAL files (FileIO)
  libdeflate-dev                        # libdeflate: the TIFF writer's parallel deflate
  gdal-bin                              # gdal_translate: peer the FileIO tests compare with
  libimage-exiftool-perl                # exiftool: peer the EXIF tests compare with
  libopencv-dev                         # OpenCV: peer the Test*OpenCV.cc comparisons run against
  libboost-program-options-dev          # command-line tools
  clang libclang-rt-14-dev              # libFuzzer and sanitizer runtimes
)
# Peers only the benchmarks compare against (never linked into the library).
bench_packages=(libvips-dev libvips-tools)

sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd=sudo

install_dependencies() {  # install_dependencies <package>...
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=$sudo_cmd
  echo "== installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Real images made by other software, for the tests and the demo: the data folders of
# Debian packages, downloaded with apt-get and unpacked (not installed) into testdata/debian.
fetch_test_data() {
  local dir=testdata/debian
  [ -f "$dir/.complete" ] && return 0
  echo "== fetching test images from Debian packages into $dir"
  rm -rf "$dir" && mkdir -p "$dir/deb"
  (cd "$dir/deb" && apt-get download -qq opencv-doc python3-skimage blender-data 2>/dev/null ||
     { $sudo_cmd apt-get update -qq && apt-get download -qq opencv-doc python3-skimage blender-data; })
  for deb in "$dir"/deb/*.deb; do dpkg -x "$deb" "$dir/unpacked"; done
  mv "$dir/unpacked/usr/share/doc/opencv-doc/examples/data" "$dir/opencv"
  mv "$(find "$dir/unpacked" -type d -path '*skimage/data' | head -1)" "$dir/skimage"
  mv "$dir/unpacked/usr/share/blender/datafiles/studiolights" "$dir/blender"   # float EXR
  rm -rf "$dir/deb" "$dir/unpacked"
  touch "$dir/.complete"
}

build() {  # build <preset>
  cmake --preset "$1" > "build-$1.configure.log" 2>&1 || { cat "build-$1.configure.log"; exit 1; }
  sed -n '/===== Vision Workbench/,/=====$/p' "build-$1.configure.log" | sed 's/^-- //'
  rm -f "build-$1.configure.log"
  cmake --build --preset "$1"
}

if [ "$mode" = bench ]; then
  install_dependencies "${packages[@]}" "${bench_packages[@]}"
else
  install_dependencies "${packages[@]}"
fi
[ "$mode" = fuzz ] || fetch_test_data
case "$mode" in
  demo)
    build release
    (cd build/release && ./examples/vw_demo)   # writes its PNGs into build/release/
    ;;
  test)
    build asan
    ctest --preset asan
    echo "== every test again in the optimized build (-O3 -march=native)"
    build release-tests
    ctest --preset release-tests
    echo "== concurrency tests under ThreadSanitizer"
    build tsan
    ctest --preset tsan
    ;;
  fuzz)
    seconds=${2:-60}
    build fuzz
    for fuzzer in build/fuzz/fuzz/fuzz_*; do
      name=$(basename "$fuzzer"); name=${name#fuzz_}
      work=$(mktemp -d); cp -r "fuzz/corpus/$name/." "$work/"
      echo "== $fuzzer for ${seconds}s"
      "$fuzzer" -max_total_time="$seconds" -print_final_stats=1 "$work"
      rm -rf "$work"
    done
    ;;
  bench)
    build release
    for b in build/release/bench/*/bench_*; do echo "== $b"; "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done
    ;;
  *)
    echo "usage: scripts/setup.sh demo|test|fuzz [seconds]|bench" >&2
    exit 2
    ;;
esac
