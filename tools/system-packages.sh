#!/usr/bin/env bash
# Make sure the Debian packages the handouts and the tests need are present.
# As root on a Debian-like system, install what is missing with apt-get; otherwise stop
# with one line saying exactly what to install.
set -u
packages="texlive-xetex texlive-fonts-recommended texlive-plain-generic pandoc texlive-latex-extra latexmk preview-latex-style dvisvgm fonts-cmu fonts-dejavu-core poppler-utils libreoffice-calc chromium chromium-driver"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "jerie: installing system packages:$missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null && apt-get install -y -q --no-install-recommends $missing >/dev/null || {
    echo "jerie: apt-get could not install:$missing" >&2; exit 1; }
  exit 0
fi
echo "jerie: missing system packages; install them with: sudo apt-get install -y --no-install-recommends$missing" >&2
exit 1
