#!/usr/bin/env bash
# Fetches the Sweet Home 3D asset library (DESIGN §4.1) into a cache folder, without Java:
#   apt-get download sweethome3d sweethome3d-furniture; dpkg -x each .deb; unzip the default catalogue of
#   sweethome3d.jar and every *.sh3f (zip archives) into per-archive folders.
# Usage: scripts/fetch_assets.sh [CACHE_DIR]
#   CACHE_DIR defaults to $CYLHON_ASSET_CACHE or <repo>/cache/assets (git-ignored).
# Layout of the cache:
#   debs/*.deb                  the downloaded packages
#   root/                       the packages extracted by dpkg -x
#   archives/default/           sweethome3d.jar unzipped (DefaultFurnitureCatalog.properties + models)
#   archives/<name>/            each <name>.sh3f unzipped (PluginFurnitureCatalog.properties + models)
#   .fetch_assets.done          stamp: present when everything above is complete (the script then exits)
set -euo pipefail

repo_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache_dir="${1:-${CYLHON_ASSET_CACHE:-$repo_dir/cache/assets}}"
stamp="$cache_dir/.fetch_assets.done"
packages=(sweethome3d sweethome3d-furniture)

if [[ -f "$stamp" ]]; then
  echo "fetch_assets: $cache_dir is complete (remove $stamp to fetch again)"
  exit 0
fi
for tool in apt-get dpkg unzip; do
  command -v "$tool" >/dev/null || { echo "fetch_assets: $tool is required" >&2; exit 1; }
done

mkdir -p "$cache_dir/debs"
cache_dir="$(cd "$cache_dir" && pwd)"
stamp="$cache_dir/.fetch_assets.done"

# 1. Download the packages (apt-get update only when the first attempt fails).
missing=()
for package in "${packages[@]}"; do
  compgen -G "$cache_dir/debs/${package}_*.deb" >/dev/null || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "fetch_assets: downloading ${missing[*]}"
  if ! (cd "$cache_dir/debs" && apt-get download "${missing[@]}"); then
    echo "fetch_assets: apt-get download failed; running apt-get update and retrying"
    if [[ $(id -u) -eq 0 ]]; then apt-get update; else sudo apt-get update; fi
    (cd "$cache_dir/debs" && apt-get download "${missing[@]}")
  fi
fi

# 2. Extract the packages (into a temporary folder renamed when complete).
if [[ ! -d "$cache_dir/root" ]]; then
  rm -rf "$cache_dir/root.tmp"
  mkdir -p "$cache_dir/root.tmp"
  for deb in "$cache_dir"/debs/*.deb; do
    echo "fetch_assets: extracting $(basename "$deb")"
    dpkg -x "$deb" "$cache_dir/root.tmp"
  done
  mv "$cache_dir/root.tmp" "$cache_dir/root"
fi

# 3. Unzip the default catalogue and every plugin library into archives/<name>/.
unpack() {  # unpack ZIP NAME
  local zip="$1" name="$2" target="$cache_dir/archives/$2"
  [[ -d "$target" ]] && return 0
  echo "fetch_assets: unzipping $(basename "$zip") -> archives/$name"
  rm -rf "$target.tmp"
  mkdir -p "$target.tmp"
  unzip -q -o "$zip" -d "$target.tmp"
  mv "$target.tmp" "$target"
}
mkdir -p "$cache_dir/archives"
jar="$(find "$cache_dir/root" -name 'sweethome3d.jar' -print -quit)"
[[ -n "$jar" ]] || { echo "fetch_assets: sweethome3d.jar not found in $cache_dir/root" >&2; exit 1; }
unpack "$jar" default
count=0
while IFS= read -r -d '' sh3f; do
  unpack "$sh3f" "$(basename "$sh3f" .sh3f)"
  count=$((count + 1))
done < <(find "$cache_dir/root" -name '*.sh3f' -print0 | sort -z)
((count > 0)) || { echo "fetch_assets: no *.sh3f found in $cache_dir/root" >&2; exit 1; }

touch "$stamp"
echo "fetch_assets: done: $cache_dir (default catalogue + $count furniture libraries)"
