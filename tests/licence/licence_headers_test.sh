#!/usr/bin/env bash
# The project's licence, GPL-3.0-or-later (LICENSE; README.md, "Licence"),
# fits the CGAL packages it links only while every CGAL header that the
# project includes is GPL-3.0-or-later or LGPL-3.0-or-later by its SPDX line.
# Fails when LICENSE is not the GNU GPL version 3, when a CGAL header that a
# source file includes cannot be found, and when one carries another licence.
#   licence_headers_test.sh SOURCE_DIR [CGAL_INCLUDE_DIR ...]
set -euo pipefail
src=$(cd "$1" && pwd)
shift
dirs=("$@" /usr/include)
fail() { echo "licence_headers: $*" >&2; exit 1; }

[ -f "$src/LICENSE" ] || fail "no LICENSE file in $src"
sed -n 1p "$src/LICENSE" | grep -q "GNU GENERAL PUBLIC LICENSE" || fail "LICENSE is not the GNU GPL"
sed -n 2p "$src/LICENSE" | grep -q "Version 3, 29 June 2007" || fail "LICENSE is not the GNU GPL version 3"

headers=$(grep -rhoE --include='*.cc' --include='*.h' '#include <CGAL/[^>]+>' "$src/lib" "$src/apps" "$src/tests" "$src/examples" |
          sed -E 's/#include <(.*)>/\1/' | sort -u)
[ -n "$headers" ] || fail "the project includes no CGAL header (has the certificate code moved?)"
for h in $headers; do
  found=""
  for d in "${dirs[@]}"; do
    if [ -f "$d/$h" ]; then found="$d/$h"; break; fi
  done
  [ -n "$found" ] || fail "$h not found in ${dirs[*]}"
  spdx=$(grep -m1 -o 'SPDX-License-Identifier: .*' "$found" | sed 's/SPDX-License-Identifier: //' || true)
  case "$spdx" in
    "GPL-3.0-or-later OR LicenseRef-Commercial" | "LGPL-3.0-or-later OR LicenseRef-Commercial") ;;
    *) fail "$h ($found) is '${spdx:-without an SPDX line}', which README.md's licence table does not cover" ;;
  esac
  echo "$h: $spdx"
done
echo "licence_headers: ok"
