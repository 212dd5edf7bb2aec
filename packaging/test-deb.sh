#!/usr/bin/env bash
# Builds the .deb from an existing build tree, installs it with apt-get (as a user would) and
# runs both programs from the installed paths. Usage: packaging/test-deb.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  SUDO="sudo"
fi

(cd "$build" && cpack -G DEB >/dev/null)
deb=$(ls -t "$build"/pare-workbench_*.deb | head -n1)
echo "test-deb: built $deb ($(du -h "$deb" | cut -f1))"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get install -y -qq --no-install-recommends "./$deb" >/dev/null

for f in /usr/bin/pare /usr/bin/pare-workbench \
         /usr/share/pare-workbench/resources/sample/src.npy \
         /usr/share/applications/io.github.pareworkbench.Workbench.desktop \
         /usr/share/metainfo/io.github.pareworkbench.Workbench.metainfo.xml \
         /usr/share/icons/hicolor/scalable/apps/io.github.pareworkbench.Workbench.svg; do
  [[ -e $f ]] || { echo "test-deb: $f missing after install" >&2; exit 1; }
done

# Run from a folder without the source tree next to it: the installed resources must be used.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
/usr/bin/pare --help >help.txt
grep -q "register" help.txt || { echo "test-deb: pare --help printed no verbs" >&2; exit 1; }
xvfb-run -a /usr/bin/pare-workbench --screenshot "$work/shot.png" >/dev/null 2>err.txt || {
  echo "test-deb: pare-workbench --screenshot failed:" >&2; cat err.txt >&2; exit 1; }
size=$(stat -c %s "$work/shot.png")
(( size > 20000 )) || { echo "test-deb: screenshot only $size bytes" >&2; exit 1; }
echo "test-deb: installed pare and pare-workbench run (screenshot $size bytes)"
