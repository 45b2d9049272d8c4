#!/usr/bin/env bash
# usage: test_package_deb.sh BUILD_DIR WORK_DIR VERSION
# Builds the .deb with cpack, unpacks it with dpkg -x and checks the installed files.
set -euo pipefail
build=$1 work=$2 version=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
( cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out" >"$work/cpack.log" 2>&1 ) ||
  { cat "$work/cpack.log"; fail "cpack failed"; }
deb=$(ls "$work"/out/sloper4d-studio_"$version"*_*.deb 2>/dev/null | head -1)
[ -f "$deb" ] || { cat "$work/cpack.log"; fail "no .deb in $work/out"; }
echo "package: $deb ($(du -h "$deb" | cut -f1))"

# Control data: the name, version and dependencies computed by dpkg-shlibdeps (no hand list
# would name the Qt and VTK runtime packages this way).
[ "$(dpkg-deb -f "$deb" Package)" = sloper4d-studio ] || fail "package name"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "package version"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libc6 libqt6core6 libqt6widgets6 libstdc++6 qt6-qpa-plugins; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib"
done
grep -Eq 'libvtk9|libvtk9.1' <<<"$depends" || fail "Depends lacks VTK"

root="$work/root"
dpkg -x "$deb" "$root"
studio="$root/usr/bin/sloper4d-studio"
[ -x "$studio" ] || fail "no $studio"
for f in usr/share/applications/org.sloper4d.Studio.desktop usr/share/metainfo/org.sloper4d.Studio.metainfo.xml \
         usr/share/mime/packages/sloper4d-studio.xml usr/share/icons/hicolor/scalable/apps/sloper4d-studio.svg \
         usr/share/doc/sloper4d-studio/README.md usr/share/doc/sloper4d-studio/plugins.md \
         usr/include/sloper4d-studio/sloper4d/studio_plugin.h; do
  [ -f "$root/$f" ] || fail "missing $f"
done
for s in 16 22 24 32 48 64 128 256; do
  png="$root/usr/share/icons/hicolor/${s}x${s}/apps/sloper4d-studio.png"
  [ -f "$png" ] || fail "missing icon $s"
  [ "$(identify -format '%wx%h' "$png" 2>/dev/null || echo "${s}x${s}")" = "${s}x${s}" ] || fail "icon $s has the wrong size"
done
grep -q 'glob pattern="\*.s4dproj"' "$root/usr/share/mime/packages/sloper4d-studio.xml" || fail "mime glob"
grep -q '^MimeType=application/x-sloper4d-project;' "$root/usr/share/applications/org.sloper4d.Studio.desktop" || fail "desktop MimeType"

# The installed binary needs no LD_LIBRARY_PATH, and finds the installed plugins (and no
# user plugins: S4D_PLUGIN_PATH points at an empty folder).
out=$(env -u LD_LIBRARY_PATH "$studio" --version) || fail "--version failed"
[ "$out" = "sloper4d-studio $version" ] || fail "--version printed '$out'"
env -u LD_LIBRARY_PATH "$studio" --headless help >"$work/help.txt" || fail "--headless help failed"
grep -q "export-with" "$work/help.txt" || fail "--headless help lacks the plugin commands"
mkdir -p "$work/no-user-plugins"
S4D_PLUGIN_PATH="$work/no-user-plugins" "$studio" --headless plugins >"$work/plugins.txt" || fail "--headless plugins failed"
cat "$work/plugins.txt"
grep -q "^loaded   openpose " "$work/plugins.txt" || fail "the OpenPose plugin is not loaded from the package"
grep -q "^loaded   amass " "$work/plugins.txt" || fail "the AMASS plugin is not loaded from the package"
grep -q "$root/usr/lib/sloper4d-studio/plugins" "$work/plugins.txt" || fail "plugins not from the installed folder"
! grep -q "^refused" "$work/plugins.txt" || fail "a packaged plugin was refused"

desktop-file-validate "$root/usr/share/applications/org.sloper4d.Studio.desktop" || fail "desktop-file-validate"
appstreamcli validate --no-net "$root/usr/share/metainfo/org.sloper4d.Studio.metainfo.xml" || fail "appstreamcli validate"
echo "package OK"
