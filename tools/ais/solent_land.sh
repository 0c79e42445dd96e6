#!/usr/bin/env bash
# Makes scenarios/solent.json: the Solent AIS recording with the coastlines of the Solent and the
# Isle of Wight, from GSHHG's high-resolution shorelines through GMT (Debian: gmt, gmt-gshhg-high).
# Closed shorelines inside the region become land masses as they are; the mainland's shoreline,
# which enters and leaves the region at its edges, is closed through the region's northern corners
# (the mainland lies north of the Solent). Features under 0.5 km² are left out. At this resolution
# the narrow entrances of Portsmouth and Langstone harbours are closed: ships in those harbours and
# in the inner docks lie inside a land mass (no AIS ship runs aground: its track is the recording;
# it sees and is seen only across the coastline's gaps). Run from anywhere:
#   tools/ais/solent_land.sh [OUT.json]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$here/scenarios/solent.json}
region="-1.65/-0.65/50.45/50.95"
command -v gmt >/dev/null || { echo "solent_land.sh: needs GMT (Debian: apt-get install gmt gmt-gshhg-high)" >&2; exit 1; }
gmt coast -R"$region" -Dh -M -W -A0.5/1/1 > /tmp/solent_coast.$$ 2>/dev/null
python3 - "$region" /tmp/solent_coast.$$ "$out" <<'PY'
import json, sys
w, e, s, n = map(float, sys.argv[1].split("/"))
segments, current = [], None
for line in open(sys.argv[2]):
    if line.startswith(">"):
        current = []
        segments.append(current)
    elif line.strip():
        lon, lat = map(float, line.split()[:2])
        current.append([round(lon, 6), round(lat, 6)])
land = []
for seg in segments:
    if len(seg) < 4:
        continue
    if seg[0] == seg[-1]:
        outline = seg[:-1]
    else:
        # The mainland: from its end on one edge, through the northern corners, back to its start.
        start, end = seg[0], seg[-1]
        corners = [[e, n], [w, n]] if end[0] >= start[0] else [[w, n], [e, n]]
        outline = seg + corners
    # Drop consecutive duplicates the clipping leaves.
    clean = [p for i, p in enumerate(outline) if i == 0 or p != outline[i - 1]]
    land.append(clean)
land.sort(key=len, reverse=True)
names = {0: "Hampshire and West Sussex coast", 1: "Isle of Wight"}
scenario = {
    "navint_scenario": 1,
    "name": "solent",
    "description": "Real AIS traffic in the Solent, 2016-01-12 13:02-14:26 UTC (91 vessels; Stone Soup project, "
                   "MIT licence, (c) Crown Copyright Dstl: scenarios/ais/README.md). Coastlines: GSHHG high "
                   "resolution via GMT (tools/ais/solent_land.sh).",
    "physics_hz": 5.0,
    "duration_s": 5070,
    "ais": {"file": "ais/solent_2016-01-12.csv", "origin": {"lat_deg": 50.75, "lon_deg": -1.15},
            "region_deg": {"min": [w, s], "max": [e, n]}},
    "land": [{"name": names.get(i, f"island {i - 1}"), "outline_deg": p} for i, p in enumerate(land)],
    "agents": [],
}
with open(sys.argv[3], "w") as f:
    json.dump(scenario, f, indent=1)
    f.write("\n")
print(f"wrote {sys.argv[3]}: {len(land)} land masses, {sum(len(p) for p in land)} points")
PY
rm -f /tmp/solent_coast.$$
