#!/usr/bin/env bash
# Builds the Debian package of a configured and built tree (cmake/GmaponetInstall.cmake), prints its
# control fields and file list, and checks them: package gmaponet at the version of project(), the
# runtime dependencies declared, the program and the shipped policy inside.
#
#   scripts/package.sh [BUILD_DIR] [OUT_DIR]      (defaults: build, BUILD_DIR)
#
# Prints the path of the .deb on its last line. Install it with `sudo apt install ./gmaponet_*.deb`.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(cd "${1:-${here}/build}" && pwd)"
out_dir="${2:-${build_dir}}"
mkdir -p "${out_dir}"
out_dir="$(cd "${out_dir}" && pwd)"

die() { echo "package: $*" >&2; exit 1; }
# Exit 77 (a skipped CTest) when the Debian tools are missing.
for tool in cpack dpkg-deb dpkg-shlibdeps; do
  command -v "${tool}" >/dev/null || { echo "package: ${tool} not found (dpkg-shlibdeps: Debian package dpkg-dev)" >&2; exit 77; }
done
[[ -f "${build_dir}/CPackConfig.cmake" ]] || die "${build_dir} is not a configured build tree (no CPackConfig.cmake)"
[[ -x "${build_dir}/cli/gmaponet" ]] || die "build the program first: cmake --build ${build_dir}"

version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "${build_dir}/CPackConfig.cmake")"
[[ -n "${version}" ]] || die "no CPACK_PACKAGE_VERSION in ${build_dir}/CPackConfig.cmake"
arch="$(dpkg --print-architecture)"
deb="${out_dir}/gmaponet_${version}_${arch}.deb"
rm -f "${deb}"

(cd "${build_dir}" && cpack -G DEB -B "${out_dir}" >"${out_dir}/cpack.log" 2>&1) ||
  { cat "${out_dir}/cpack.log" >&2; die "cpack failed (log above)"; }
[[ -f "${deb}" ]] || die "cpack wrote no ${deb}"
rm -rf "${out_dir}/_CPack_Packages"

dpkg-deb -I "${deb}"
files="$(dpkg-deb -c "${deb}")"
echo "${files}"

field() { dpkg-deb -f "${deb}" "$1"; }
[[ "$(field Package)" == gmaponet ]] || die "Package is '$(field Package)', expected gmaponet"
[[ "$(field Version)" == "${version}" ]] || die "Version is '$(field Version)', expected ${version}"
depends="$(field Depends)"
for lib in libtorch libompl libipopt libnlopt liboctomap; do
  grep -q "${lib}" <<<"${depends}" || die "Depends does not name ${lib}*: ${depends}"
done
for f in ./usr/bin/gmaponet ./usr/share/gmaponet/models/gmaponet-3d/policy.pt \
  ./usr/share/gmaponet/models/gmaponet-3d/config.json; do
  grep -q " ${f}\$" <<<"${files}" || die "the package holds no ${f}"
done
echo "${deb}"
