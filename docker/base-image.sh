#!/usr/bin/env bash
# Builds a debian:bookworm-slim equivalent with debootstrap and imports it into the local Docker
# image store, for machines that reach Debian's package mirror but no container registry.
#
#   docker/base-image.sh [--force] [--tag NAME]     (default tag: debian:bookworm-slim)
#
# Environment: EVR_DEBIAN_MIRROR (default http://deb.debian.org/debian), EVR_DEBIAN_SECURITY
# (default http://deb.debian.org/debian-security). Needs root and the debootstrap package.
# Takes 1-3 minutes; the image is about 75 MB, like the registry's bookworm-slim.
set -euo pipefail

tag=debian:bookworm-slim
force=0
while (($#)); do
  case $1 in
    --force) force=1 ;;
    --tag) tag=$2; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "base-image: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

mirror=${EVR_DEBIAN_MIRROR:-http://deb.debian.org/debian}
security=${EVR_DEBIAN_SECURITY:-http://deb.debian.org/debian-security}

if [[ $force -eq 0 ]] && docker image inspect "$tag" >/dev/null 2>&1; then
  echo "base-image: $tag is already there (use --force to rebuild it)"
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "base-image: debootstrap needs root" >&2
  exit 1
fi
if ! command -v debootstrap >/dev/null; then
  echo "base-image: installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap
fi

root=$(mktemp -d /tmp/evr-bookworm.XXXXXX)
trap 'rm -rf "$root"' EXIT

echo "base-image: debootstrap bookworm (minbase) from $mirror into $root"
debootstrap --variant=minbase --arch=amd64 bookworm "$root" "$mirror" >"$root.log" 2>&1 || {
  tail -20 "$root.log" >&2
  echo "base-image: debootstrap failed (full log: $root.log)" >&2
  exit 1
}
rm -f "$root.log"

# What the registry's slim image does differently from a plain minbase: deb822 sources with
# updates and security, no docs/man/locales (dpkg excludes keep later installs slim too), apt
# lists and caches cleaned after each install, no daemons started inside the build.
rm -f "$root/etc/apt/sources.list"
cat >"$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cat >"$root/etc/dpkg/dpkg.cfg.d/docker-slim" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
EOF
cat >"$root/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
printf 'Acquire::Languages "none";\n' >"$root/etc/apt/apt.conf.d/docker-no-languages"
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
chmod +x "$root/usr/sbin/policy-rc.d"
find "$root/usr/share/doc" -mindepth 2 -not -name copyright -not -type d -delete 2>/dev/null || true
find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete 2>/dev/null || true
rm -rf "$root"/usr/share/{man,info,groff,lintian,linda}/* "$root"/usr/share/locale/*
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin "$root"/var/cache/apt/archives/*.deb
rm -rf "$root"/var/log/* "$root"/tmp/* "$root"/root/.cache
: >"$root/etc/machine-id"
printf 'localhost\n' >"$root/etc/hostname"

echo "base-image: importing as $tag"
tar -C "$root" --numeric-owner -c . | docker import \
  --change 'CMD ["bash"]' \
  --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
  --message "debootstrap bookworm minbase from $mirror (docker/base-image.sh)" - "$tag" >/dev/null
docker image ls "$tag"
